"""Relations lowered directly to PDDL predicates: `relation road(City, City)` is
`(road ?a - city ?b - city)`, its `init` facts are initial atoms, and a relation no action
changes is static (its facts are then known to every analysis as `vocab.static_facts`)."""

from __future__ import annotations

from abpl.lower.ir import Atom
from abpl.lower.vocabulary import Vocabulary
from abpl.sema.model import Model, RelationInfo


def declare_relations(model: Model, vocab: Vocabulary) -> set[Atom]:
    """Declare one predicate per relation; returns the initial facts of the changing ones
    (static relations' facts go to `vocab.static_facts`)."""
    static = {id(r) for r in model.static_relations()}
    by_id: dict[int, RelationInfo] = {}
    for rel in model.relations.values():
        by_id[id(rel)] = rel
        pred = vocab._new(rel.name, tuple(vocab.tname(t) for t in rel.arg_types))
        vocab.relations[id(rel)] = pred
    paths = {inst.path: inst for inst in model.all_instances()}
    init: set[Atom] = set()
    for rel_id, args in model.facts:
        atom = Atom(vocab.relations[rel_id], tuple(vocab.obj(paths[p]) for p in args))
        (vocab.static_facts if rel_id in static else init).add(atom)
    return init


def relation_atom(vocab: Vocabulary, rel: RelationInfo, args: tuple[str, ...]) -> Atom:
    return Atom(vocab.relations[id(rel)], args)
