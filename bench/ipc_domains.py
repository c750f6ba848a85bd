"""The IPC domains written in ABPL (examples/abpl/ipc/) against the original IPC PDDL, side by
side in one run: PDDL schemas we emit against the IPC domain's actions, and the operators
Fast Downward's translator grounds for each (nothing is asserted; needs ../shared/ipc).

    .venv/bin/python bench/ipc_domains.py
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests" / "conformance"))
sys.path.insert(0, str(ROOT / "tests"))
SHARED = ROOT.parent / "shared"


def translate(domain: Path, problem: Path, cwd: Path) -> int:
    import up_fast_downward

    driver = Path(up_fast_downward.__file__).parent / "downward" / "fast-downward.py"
    out = subprocess.run(
        [sys.executable, str(driver), "--translate", str(domain), str(problem)],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=300,
    )
    found = re.search(r"Translator operators: (\d+)", out.stdout)
    return int(found.group(1)) if found else -1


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
            ours = translate(work / "domain.pddl", work / "problem.pddl", work)
            theirs = translate(ipc / "domain.pddl", ipc / problem, work)
            actions = (ipc / "domain.pddl").read_text().lower().count("(:action")
            print(
                f"{instance:34s} {len(schemas):7d} {actions:4d} {len(schemas) / actions:6.2f} "
                f"{ours:6d} {theirs:7d}"
            )


if __name__ == "__main__":
    main()
