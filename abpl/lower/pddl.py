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
    writer = PDDLWriter(up.problem)
    domain = _explicit_preconditions(_sorted_constants(writer.get_domain()))
    writer.problem = _ExplicitInit(up.problem)
    try:
        problem = writer.get_problem()
    finally:
        writer.problem = up.problem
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


class _ExplicitInit:
    """The problem as PDDLWriter's problem writer sees it, with the initial values we set.

    `Problem.initial_values` also enumerates every grounding of every fluent to add the
    defaults (all False here, and the writer skips False values): on Lack-like N = 64 that is
    6.7 of the 7.3 s of a solve. `to_up` sets exactly the true atoms, so the text is the same.
    """

    def __init__(self, problem) -> None:
        self._problem = problem

    def __getattr__(self, name: str):
        return getattr(self._problem, name)

    @property
    def initial_values(self):
        return self._problem.explicit_initial_values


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
