"""The emitted PDDL of every conformance case that checks clean (front-end `ok` cases and
solve cases) is read by independent PDDL readers, in both profiles `abpl compile` writes:

- the default profile (negative preconditions, equality, action costs where bookkeeping
  steps cost 0) by Fast Downward's translator, the `pddl` parser and UP's PDDLReader;
- the `--strips` profile (`LowerOptions(positive=True)`: no negative preconditions, no
  equality, no costs) by the same three and by pyperplan's parser and grounder. pyperplan
  reads only positive STRIPS with typing, which is why it gets only this profile.

Fast Downward's translator runs as a subprocess, two at a time (this machine has 2 cores).
"""

from __future__ import annotations

import functools
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from abpl.api import check_file
from abpl.conformance.case import Case, all_cases
from abpl.lower import LowerOptions, lower_model
from abpl.lower.pddl import save_pddl, write_pddl
from abpl.solve.downward import Translation, translate

CASES = [c for c in all_cases() if c.expect == "ok" and c.kind != "recipe"]
PROFILES = {"default": LowerOptions(), "strips": LowerOptions(positive=True)}
PAIRS = [(c, p) for c in CASES for p in PROFILES]


def _pair_id(case: Case, profile: str) -> str:
    return f"{case.name.removesuffix('.abpl')}-{profile}"


@pytest.fixture(scope="module")
def emitted(tmp_path_factory) -> dict[tuple[str, str], Path]:
    """Folder with domain.pddl and problem.pddl per (case, profile), written as `abpl
    compile` writes them; a case that fails to lower maps to its error message instead."""
    root = tmp_path_factory.mktemp("pddl")
    out: dict = {}
    for case, profile in PAIRS:
        checked = check_file(case.path)
        lowered = lower_model(checked.model, checked.sink, PROFILES[profile])
        if lowered is None or checked.sink.has_errors:
            out[case.name, profile] = [str(d) for d in checked.sink.sorted()]
            continue
        text = write_pddl(lowered)
        folder = root / _pair_id(case, profile).replace("/", "__")
        save_pddl(text, folder)
        out[case.name, profile] = folder
    return out


def _folder(emitted, case: Case, profile: str) -> Path:
    folder = emitted[case.name, profile]
    assert isinstance(folder, Path), f"lowering failed: {folder}"
    return folder


def _written_actions(folder: Path) -> int:
    return (folder / "domain.pddl").read_text(encoding="utf-8").count("(:action ")


@pytest.fixture(scope="module")
def translated(emitted) -> dict[tuple[str, str], Translation]:
    """Fast Downward's translator on every emitted pair, in a pool of two."""
    jobs = {key: folder for key, folder in emitted.items() if isinstance(folder, Path)}

    def run(folder: Path) -> Translation:
        return translate(folder / "domain.pddl", folder / "problem.pddl", timeout=300)

    with ThreadPoolExecutor(max_workers=2) as pool:
        done = dict(zip(jobs, pool.map(run, jobs.values())))
    return done


@pytest.mark.parametrize(("case", "profile"), PAIRS, ids=[_pair_id(*p) for p in PAIRS])
def test_fast_downward_translator(case: Case, profile: str, emitted, translated) -> None:
    _folder(emitted, case, profile)
    run = translated[case.name, profile]
    assert run.ok, run.output[-2000:]


@functools.cache
def _pddl_parsers():
    from pddl.parser.domain import DomainParser
    from pddl.parser.problem import ProblemParser

    return DomainParser(), ProblemParser()


def _pddl_parse(parser, path: Path):
    """`pddl.parse_domain` builds its Lark grammar on every call (a quarter of a second);
    build it once, and reset the transformer, which remembers the names of the last file."""
    parser._transformer.__init__()
    return parser(path.read_text(encoding="utf-8"))


@pytest.mark.parametrize(("case", "profile"), PAIRS, ids=[_pair_id(*p) for p in PAIRS])
def test_pddl_parser(case: Case, profile: str, emitted) -> None:
    from abpl.conformance.readers import numeric_costs

    folder = _folder(emitted, case, profile)
    if numeric_costs((folder / "domain.pddl").read_text(encoding="utf-8")):
        pytest.skip("the pddl package reads no cost function but total-cost (IPC style)")
    domain_parser, problem_parser = _pddl_parsers()
    domain = _pddl_parse(domain_parser, folder / "domain.pddl")
    problem = _pddl_parse(problem_parser, folder / "problem.pddl")
    assert problem.domain_name == domain.name
    assert len(domain.actions) == _written_actions(folder)


@pytest.mark.parametrize(("case", "profile"), PAIRS, ids=[_pair_id(*p) for p in PAIRS])
def test_up_pddl_reader(case: Case, profile: str, emitted) -> None:
    from abpl.conformance.readers import read_with_up

    folder = _folder(emitted, case, profile)
    problem = read_with_up(folder)
    assert len(problem.actions) == _written_actions(folder)
    if profile == "strips":
        features = {f.lower() for f in problem.kind.features}
        assert not features & {"negative_conditions", "equalities", "actions_cost"}, features


@pytest.mark.parametrize("case", CASES, ids=[c.name.removesuffix(".abpl") for c in CASES])
def test_pyperplan_parses_and_grounds_strips(case: Case, emitted) -> None:
    from pyperplan import grounding
    from pyperplan.pddl.parser import Parser

    folder = _folder(emitted, case, "strips")
    if "(:predicates" not in (folder / "domain.pddl").read_text(encoding="utf-8"):
        pytest.skip("pyperplan cannot read a domain without a :predicates section (valid PDDL)")
    parser = Parser(str(folder / "domain.pddl"), str(folder / "problem.pddl"))
    domain = parser.parse_domain()
    problem = parser.parse_problem(domain)
    task = grounding.ground(problem)
    assert task.goals <= task.facts
