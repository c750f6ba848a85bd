"""Writing the lowered problem as PDDL through unified-planning's `PDDLWriter`."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from abpl.lower.problem import Lowered
from abpl.lower.to_up import UpProblem, to_up


@dataclass
class PddlText:
    domain: str
    problem: str
    names: dict[str, str]  # PDDL name -> ABPL path (objects) or ABPL action (actions)


def write_pddl(lowered: Lowered, optimal: bool = False) -> tuple[PddlText, UpProblem]:
    from unified_planning.io.pddl_writer import PDDLWriter

    up = to_up(lowered.task, optimal_metric=optimal)
    writer = _closed_world_writer(PDDLWriter)(up.problem)
    domain = _explicit_preconditions(_sorted_constants(writer.get_domain()))
    problem = writer.get_problem()
    names = {}
    for name, obj in up.objects.items():
        names[writer.get_pddl_name(obj)] = lowered.task.provenance[name]
    for name, act in up.actions.items():
        names[writer.get_pddl_name(act)] = lowered.schemas[name].source
    # not PDDL names (the colon keeps them apart): how each group was lowered, and why
    for g in lowered.counting.counted:
        names[f"group:{g.group}"] = f"counted ({len(g.states)} member states)"
    for g, why in lowered.counting.ruled_out.items():
        names[f"group:{g}"] = f"named, not counted: {why}"
    return PddlText(domain, problem, names), up


def _closed_world_writer(base: type) -> type:
    """A `PDDLWriter` that writes only the facts set true in the initial state.

    UP's writer asks the problem for `initial_values`, which grounds every fluent over every
    tuple of objects to find their defaults: for a binary predicate over n objects (the
    symmetry encoding's successor relation) that is n**2 expressions, minutes for n = 1,000.
    Every fluent of a lowered task is a bool that defaults to false, so the facts set
    explicitly are exactly the ones PDDL's closed world needs written.
    """

    class ClosedWorldWriter(base):
        def _get_mangled_name(self, item) -> str:
            # UP's version asserts `new_name not in self.otn_renamings.values()`, a scan of
            # every name so far on each call (quadratic: minutes for 100,000 objects). The
            # same invariant is `new_name not in self.nto_renamings`, a dict lookup; the rest
            # is UP 1.3's logic.
            if item in self.otn_renamings:
                return self.otn_renamings[item]
            from unified_planning.io.pddl_writer import _get_pddl_name
            from unified_planning.model import Type

            tmp_name = _get_pddl_name(item, self.pddl_keywords)
            if isinstance(item, Type):
                if self.problem_kind.has_hierarchical_typing() and tmp_name == "object":
                    tmp_name = f"{tmp_name}_"
            if tmp_name == item.name and tmp_name not in self.nto_renamings:
                new_name = tmp_name
            else:
                count, new_name = 0, tmp_name
                while self.problem.has_name(new_name) or new_name in self.nto_renamings:
                    new_name = f"{tmp_name}_{count}"
                    count += 1
            self.otn_renamings[item] = new_name
            self.nto_renamings[new_name] = item
            return new_name

        def _write_problem(self, out) -> None:
            problem = self.problem
            self.problem = _ExplicitInitialValues(problem)
            try:
                super()._write_problem(out)
            finally:
                self.problem = problem

    return ClosedWorldWriter


class _ExplicitInitialValues:
    """A read-only view of a UP problem whose `initial_values` are the explicit ones."""

    def __init__(self, problem) -> None:
        self._problem = problem

    @property
    def initial_values(self):
        return self._problem.explicit_initial_values

    def __getattr__(self, name: str):
        return getattr(self._problem, name)


def save_pddl(text: PddlText, out_dir: Path) -> list[Path]:
    import json

    out_dir.mkdir(parents=True, exist_ok=True)
    paths = [out_dir / "domain.pddl", out_dir / "problem.pddl", out_dir / "names.json"]
    paths[0].write_text(text.domain, encoding="utf-8")
    paths[1].write_text(text.problem, encoding="utf-8")
    paths[2].write_text(json.dumps(text.names, indent=2, sort_keys=True) + "\n", encoding="utf-8")
    return paths


def _sorted_constants(domain: str) -> str:
    """PDDLWriter lists constants from a set; sort them so the output is deterministic."""
    lines = domain.split("\n")
    out, inside = [], False
    for line in lines:
        stripped = line.strip()
        if stripped.startswith("(:constants"):
            inside = True
        elif inside and stripped == ")":
            inside = False
        elif inside and " - " in stripped:
            names, _, typ = stripped.rpartition(" - ")
            indent = line[: len(line) - len(line.lstrip())]
            line = f"{indent}{' '.join(sorted(names.split()))} - {typ}"
        out.append(line)
    return "\n".join(out)


def _explicit_preconditions(domain: str) -> str:
    """PDDLWriter leaves out an empty precondition; the `pddl` parser and pyperplan require
    the field, so write `:precondition (and )`."""
    lines = domain.split("\n")
    out = []
    for i, line in enumerate(lines):
        out.append(line)
        following = lines[i + 1].strip() if i + 1 < len(lines) else ""
        if line.strip().startswith(":parameters") and not following.startswith(":precondition"):
            indent = line[: len(line) - len(line.lstrip())]
            out.append(f"{indent}:precondition (and )")
    return "\n".join(out)
