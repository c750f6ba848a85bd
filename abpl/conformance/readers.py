"""Independent PDDL readers on our compiler's output (`abpl conformance --readers`).

The PDDL of every case that checks clean is written in both profiles `abpl compile` writes
(the default, and `--strips`: no negative preconditions, no equality, no costs) and read by
whichever readers are installed: Fast Downward's translator and unified-planning's reader
(base dependencies), the `pddl` parser and pyperplan (the test extra; pyperplan reads only
positive STRIPS, so it gets only that profile). A reader that is not installed is skipped
and the run says so.
"""

from __future__ import annotations

import importlib.util
import tempfile
from collections.abc import Callable
from pathlib import Path

READERS = ("fast-downward", "unified-planning", "pddl", "pyperplan")
_MODULES = {
    "fast-downward": "fast_downward",
    "unified-planning": "unified_planning",
    "pddl": "pddl",
    "pyperplan": "pyperplan",
}


class Unsupported(Exception):
    """The reader cannot read this (valid) PDDL: a known limitation, a skipped check."""


def installed(reader: str) -> bool:
    try:
        return importlib.util.find_spec(_MODULES[reader]) is not None
    except (ImportError, ValueError):
        return False


def emit(path: Path, folder: Path, positive: bool) -> bool:
    """Write domain.pddl and problem.pddl for the case into `folder`; False if it does not
    lower."""
    from abpl.api import check_file
    from abpl.lower import LowerOptions, lower_model
    from abpl.lower.pddl import save_pddl, write_pddl

    checked = check_file(path)
    if checked.model is None:
        return False
    lowered = lower_model(checked.model, checked.sink, LowerOptions(positive=positive))
    if lowered is None or checked.sink.has_errors:
        return False
    text = write_pddl(lowered)
    save_pddl(text, folder)
    return True


def read_all(path: Path, timeout: float) -> list[tuple[str, str, str]]:
    """(reader, status, detail) for each reader on the case's PDDL, in scratch folders that
    are removed afterwards."""
    out = []
    with tempfile.TemporaryDirectory(prefix="abpl-conformance-") as scratch:
        folders = {}
        for profile, positive in (("default", False), ("strips", True)):
            folder = Path(scratch) / profile
            if not emit(path, folder, positive):
                return [("readers", "fail", f"the case does not lower in the {profile} profile")]
            folders[profile] = folder
        for reader in READERS:
            if not installed(reader):
                out.append((f"reader {reader}", "skip", f"{_MODULES[reader]} is not installed"))
                continue
            problems, unsupported = [], []
            for profile, folder in folders.items():
                if reader == "pyperplan" and profile != "strips":
                    continue
                try:
                    problem = _READ[reader](folder, timeout)
                except Unsupported as why:
                    unsupported.append(str(why))
                    continue
                except Exception as err:  # noqa: BLE001 - a reader's own failure, reported
                    problem = f"{type(err).__name__}: {err}"
                if problem:
                    problems.append(f"{profile} profile: {problem}")
            if problems:
                out.append((f"reader {reader}", "fail", "; ".join(problems)))
            elif unsupported:
                out.append((f"reader {reader}", "skip", unsupported[0]))
            else:
                out.append((f"reader {reader}", "pass", ""))
    return out


def _actions(folder: Path) -> int:
    return (folder / "domain.pddl").read_text(encoding="utf-8").count("(:action ")


def _fast_downward(folder: Path, timeout: float) -> str:
    from abpl.solve.downward import translate

    run = translate(folder / "domain.pddl", folder / "problem.pddl", timeout=timeout)
    if run.returncode is None:
        return f"the translator ran out of time ({timeout:g} s)"
    if not run.ok:
        tail = run.output.strip().splitlines()[-1:]
        return f"the translator exits with {run.returncode}: {' '.join(tail)}"
    return ""


def _unified_planning(folder: Path, timeout: float) -> str:
    problem = read_with_up(folder)
    if len(problem.actions) != _actions(folder):
        return f"reads {len(problem.actions)} actions of {_actions(folder)}"
    return ""


def read_with_up(folder: Path):
    """UP's PDDLReader on domain.pddl and problem.pddl, letting a type and an object share
    a name as PDDL does (`hand - hand`): UP's `error_used_name` flag is off for the read and
    restored after. (A fresh `Environment` would do, but UP's metrics then mix it with the
    global one for action costs.)"""
    import warnings

    from unified_planning.environment import get_environment
    from unified_planning.io import PDDLReader

    env = get_environment()
    before = env.error_used_name
    env.error_used_name = False
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # UP warns about each shared name
            return PDDLReader().parse_problem(
                str(folder / "domain.pddl"), str(folder / "problem.pddl")
            )
    finally:
        env.error_used_name = before


def numeric_costs(domain_text: str) -> bool:
    """Whether a domain reads action costs from a function other than `total-cost` (IPC
    style, `:action-costs` only): the `pddl` package refuses these without
    `:numeric-fluents`, IPC's own elevators domain too."""
    start = domain_text.find("(:functions")
    if start < 0:
        return False
    end = domain_text.find("(:action", start)
    return domain_text[start:end].count(") - number") > 1


def _pddl(folder: Path, timeout: float) -> str:
    from pddl import parse_domain, parse_problem

    if numeric_costs((folder / "domain.pddl").read_text(encoding="utf-8")):
        raise Unsupported(
            "the pddl package reads no cost function but total-cost without :numeric-fluents"
        )
    domain = parse_domain(folder / "domain.pddl")
    problem = parse_problem(folder / "problem.pddl")
    if problem.domain_name != domain.name:
        return f"the problem names domain {problem.domain_name}, not {domain.name}"
    if len(domain.actions) != _actions(folder):
        return f"reads {len(domain.actions)} actions of {_actions(folder)}"
    return ""


def _pyperplan(folder: Path, timeout: float) -> str:
    from pyperplan import grounding
    from pyperplan.pddl.parser import Parser

    if "(:predicates" not in (folder / "domain.pddl").read_text(encoding="utf-8"):
        raise Unsupported("pyperplan cannot read a domain without a :predicates section")
    parser = Parser(str(folder / "domain.pddl"), str(folder / "problem.pddl"))
    domain = parser.parse_domain()
    task = grounding.ground(parser.parse_problem(domain))
    if not task.goals <= task.facts:
        return "grounding loses goal facts"
    return ""


_READ: dict[str, Callable[[Path, float], str]] = {
    "fast-downward": _fast_downward,
    "unified-planning": _unified_planning,
    "pddl": _pddl,
    "pyperplan": _pyperplan,
}
