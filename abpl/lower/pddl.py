"""The lowered problem as PDDL files: domain.pddl, problem.pddl and names.json.

The text comes from the one PDDL writer, `abpl.solve.pddl_text` (what `abpl solve` hands
to Fast Downward); this module adds the name table and writes the files. Other planners
read the same text, or get a unified-planning `Problem` built from the IR (`to_up`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from abpl.lower.problem import Lowered
from abpl.solve.pddl_text import task_pddl


@dataclass(frozen=True)
class PddlText:
    domain: str
    problem: str
    names: dict[str, str]  # PDDL name -> ABPL path (objects) or ABPL action (actions)


def pddl_name(text: str) -> str:
    """A PDDL name for a program's file stem (`lack-64.abpl` -> `lack-64`)."""
    out = re.sub(r"[^0-9a-z_-]", "_", text.lower()).strip("_-") or "abpl"
    return out if out[0].isalpha() else f"abpl_{out}"


def write_pddl(
    lowered: Lowered, domain_name: str | None = None, problem_name: str | None = None
) -> PddlText:
    """Domain and problem text (named after the program where the names are given) and
    the table from PDDL names back to ABPL."""
    task = lowered.task
    text = task_pddl(task, domain_name, problem_name)
    names = {name: task.provenance[name] for name in task.objects}
    names.update({s.name: s.source for s in task.schemas if s.source})
    # not PDDL names (the colon keeps them apart): how each group was lowered, and why
    for g in lowered.counting.counted:
        names[f"group:{g.group}"] = f"counted ({len(g.states)} member states)"
    for g, why in lowered.counting.ruled_out.items():
        names[f"group:{g}"] = f"named, not counted: {why}"
    return PddlText(text.domain, text.problem, names)


def save_pddl(
    text: PddlText,
    out_dir: Path,
    problem_file: str = "problem.pddl",
    names_file: str = "names.json",
) -> list[Path]:
    import json

    out_dir.mkdir(parents=True, exist_ok=True)
    paths = [out_dir / "domain.pddl", out_dir / problem_file, out_dir / names_file]
    paths[0].write_text(text.domain, encoding="utf-8")
    paths[1].write_text(text.problem, encoding="utf-8")
    paths[2].write_text(json.dumps(text.names, indent=2, sort_keys=True) + "\n", encoding="utf-8")
    return paths
