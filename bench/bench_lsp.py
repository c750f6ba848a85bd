"""The language server as an editor sees it: time from a one-character change in Listing 2 to the
published diagnostics (target: median under 50 ms), and hover / go to definition (under 20 ms),
measured through a pygls client talking to `abpl lsp` in a subprocess over stdio.

Run: python bench/bench_lsp.py [--rounds N] [FILE]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from abpl.lsp.client import Editor  # noqa: E402

LISTING2 = ROOT.parent / "shared" / "paper" / "listing2-lack-blueprint.abpl"
TARGETS_MS = {"change -> diagnostics": 50.0, "hover": 20.0, "definition": 20.0}


def position(text: str, needle: str, offset: int) -> tuple[int, int]:
    at = text.index(needle) + offset
    line = text.count("\n", 0, at)
    return line, at - (text.rfind("\n", 0, at) + 1)


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("file", nargs="?", default=str(LISTING2))
    ap.add_argument("--rounds", type=int, default=100)
    args = ap.parse_args()
    path = Path(args.file)
    if not path.is_file():
        print(f"bench_lsp: {path} not found (Listing 2 is in ../shared/paper)", file=sys.stderr)
        return 1
    text = path.read_text(encoding="utf-8")
    needle = "robot.arm.holding = leg;"
    if needle not in text:
        print(f"bench_lsp: {path} has no `{needle}` to edit and hover", file=sys.stderr)
        return 1
    line, col = position(text, needle, len("robot.arm."))  # on `holding`
    timings: dict[str, list[float]] = {k: [] for k in TARGETS_MS}
    with Editor(deadline=30.0) as editor:
        uri = editor.open(path, text)
        editor.wait_diagnostics(uri)
        for i in range(args.rounds):
            # type one character into a name, then delete it: each change is re-checked
            if i % 2 == 0:
                edit = (line, col, line, col, "x")
            else:
                edit = (line, col, line, col + 1, "")
            start = time.perf_counter()
            editor.edit(uri, *edit)
            diags = editor.wait_diagnostics(uri)
            timings["change -> diagnostics"].append(time.perf_counter() - start)
            assert bool(diags) == (i % 2 == 0), "the edit did not change the diagnostics"
        for _ in range(args.rounds):
            start = time.perf_counter()
            assert editor.hover(uri, line, col + 2) is not None
            timings["hover"].append(time.perf_counter() - start)
            start = time.perf_counter()
            assert editor.definition(uri, line, col + 2) is not None
            timings["definition"].append(time.perf_counter() - start)
    print(f"abpl lsp on {path.name} ({len(text.splitlines())} lines), {args.rounds} rounds each")
    print(
        f"{'':24}{'median ms':>10}{'p90 ms':>9}{'max ms':>9}{'target ms':>11}{'median/target':>15}"
    )
    ok = True
    for name, values in timings.items():
        ms = sorted(v * 1000 for v in values)
        median = statistics.median(ms)
        p90 = ms[int(0.9 * (len(ms) - 1))]
        target = TARGETS_MS[name]
        ok &= median < target
        print(
            f"{name:24}{median:10.2f}{p90:9.2f}{ms[-1]:9.2f}{target:11.0f}{median / target:15.2f}"
        )
    print("all medians within target" if ok else "a median is over its target")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
