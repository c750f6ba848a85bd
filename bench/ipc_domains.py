"""The IPC domains written in ABPL (examples/abpl/ipc/) against the original IPC PDDL, side by
side in one run: PDDL schemas we emit against the IPC domain's actions, and the operators
Fast Downward's translator grounds for each (nothing is asserted; needs ../shared/ipc).

    .venv/bin/python bench/ipc_domains.py
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests" / "conformance"))
sys.path.insert(0, str(ROOT / "tests"))
SHARED = ROOT.parent / "shared"


def translate(domain: Path, problem: Path) -> int:
    from abpl.solve.downward import translate as fd_translate

    found = fd_translate(domain, problem, timeout=300).operators
    return found if found is not None else -1


def main() -> None:
    from test_ipc import INSTANCES

    from abpl.api import check_file
    from abpl.diagnostics import DiagnosticSink
    from abpl.lower import lower_model
    from abpl.solve.pddl_text import task_pddl

    print(f"{'instance':34s} {'schemas':>7s} {'ipc':>4s} {'ratio':>6s} {'ops':>6s} {'ipc ops':>7s}")
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        for instance, folder, problem in INSTANCES:
            ipc = SHARED / "ipc" / folder
            if not ipc.exists():
                print(f"{instance:34s} skipped: {ipc} is absent")
                continue
            checked = check_file(ROOT / "examples" / "abpl" / "ipc" / instance)
            lowered = lower_model(checked.model, DiagnosticSink())
            schemas = [s for s in lowered.task.schemas if not s.bookkeeping]
            text = task_pddl(lowered.task)
            (work / "domain.pddl").write_text(text.domain)
            (work / "problem.pddl").write_text(text.problem)
            ours = translate(work / "domain.pddl", work / "problem.pddl")
            theirs = translate(ipc / "domain.pddl", ipc / problem)
            actions = (ipc / "domain.pddl").read_text().lower().count("(:action")
            print(
                f"{instance:34s} {len(schemas):7d} {actions:4d} {len(schemas) / actions:6.2f} "
                f"{ours:6d} {theirs:7d}"
            )


if __name__ == "__main__":
    main()
