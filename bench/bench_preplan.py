"""Geometric preplanner timings: the Lack kit, the example kits, and runtime against size.

Run: .venv/bin/python bench/bench_preplan.py [--max-parts N] [--seeds N] [--kits a,b]
     [--perturbed-only] [--families chair,tall_shelf | all] [--timeout S] [--budget N]

Then, per perturbation level of tests/unit/preplan/perturb.py (primitives grown, shrunk and
cut in pieces, holes jittered, congruent parts split under other names, frames turned; hole
axes a few degrees off, holes off along their axes and legs of a box and a cylinder), the
fraction of perturbed example kits (and generated families, tests/unit/preplan/families.py)
whose shape is recovered (every part within 5 mm of its true pose) and the preplan time,
median and worst (wall clock and CPU time: on a loaded machine the CPU time is what
the machine would take idle), in all and per kit and family. The search stops on its mating budget (PreplanParams.max_matings, the
same on any machine); --timeout (default 10 s) is only a safety net: a row that reaches it
depends on the machine's load.

Scaling kits are generated into a temporary folder: bookshelves with more and more
shelves (two side panels, dowels, a cycle through every shelf) and tables with more and
more legs under a long top. Times are wall clock for one preplan call after a warm-up,
so the one-off import costs (trimesh, coal) are left out; the paper reports "a few seconds".
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from ikeabot.kit import load_kit  # noqa: E402
from ikeabot.preplan import PreplanParams, preplan  # noqa: E402
from ikeabot.problems import ProblemSink  # noqa: E402
from tests.unit.preplan.families import FAMILIES, write  # noqa: E402
from tests.unit.preplan.perturb import LEVELS, perturb, recovered  # noqa: E402

LACK = ROOT / "examples" / "kits" / "lack" / "lack.yaml"
EXAMPLES = sorted((ROOT / "examples" / "kits").glob("*/*.yaml"))

BOX = """<KinBody name="{name}">
  <Body name="{name}" type="dynamic">
    <Geom type="box">
      <Extents>{hx} {hy} {hz}</Extents>
      <Translation>{hx} {hy} {hz}</Translation>
    </Geom>
  </Body>
</KinBody>
"""


def _box(folder: Path, name: str, x: float, y: float, z: float) -> None:
    (folder / f"{name}.xml").write_text(BOX.format(name=name, hx=x / 2, hy=y / 2, hz=z / 2))


def _hole(position: tuple[float, ...], direction: tuple[int, ...], diameter: str = "dowel") -> str:
    return (
        f"    {{ diameter: {diameter}, position: {list(position)}, direction: {list(direction)} }}"
    )


def bookshelf(folder: Path, shelves: int) -> Path:
    """Two side panels and `shelves` shelves, two dowels at each shelf end: shelves + 2 parts."""
    pitch, height = 0.3, 0.3 * shelves + 0.1
    _box(folder, "side_panel", 0.018, 0.28, height)
    _box(folder, "shelf", 0.564, 0.28, 0.018)
    side = [
        _hole((0.018, y, round(0.059 + pitch * k, 4)), (-1, 0, 0))
        for k in range(shelves)
        for y in (0.06, 0.22)
    ]
    shelf = [_hole((0.0, y, 0.009), (1, 0, 0)) for y in (0.06, 0.22)]
    shelf += [_hole((0.564, y, 0.009), (-1, 0, 0)) for y in (0.06, 0.22)]
    kit = folder / "bookshelf.yaml"
    kit.write_text(
        f"parts: {{side_panel: 2, shelf: {shelves}}}\n"
        f"attach_parts: {{dowel: {4 * shelves}}}\n"
        "attach_diameters: {dowel: 0.008}\n"
        f"side_panel: {{ file: side_panel.xml, center: [0.009, 0.14, {height / 2}], holes: [\n"
        + ",\n".join(side)
        + "\n]}\n"
        "shelf: { file: shelf.xml, center: [0.282, 0.14, 0.009], holes: [\n"
        + ",\n".join(shelf)
        + "\n]}\n"
    )
    return kit


def long_table(folder: Path, legs: int) -> Path:
    """A long top with `legs` legs in two rows (Lack legs): legs + 1 parts."""
    per_row = (legs + 1) // 2
    length = 0.5 * per_row + 0.05
    _box(folder, "top", length, 0.6, 0.05)
    _box(folder, "leg", 0.4, 0.05, 0.05)
    spots = [(round(0.026 + 0.5 * k, 4), y) for k in range(per_row) for y in (0.026, 0.574)][:legs]
    top = [_hole((x, y, 0.05), (0, 0, -1), "double_screw") for x, y in spots]
    kit = folder / "long_table.yaml"
    kit.write_text(
        f"parts: {{top: 1, leg: {legs}}}\n"
        f"attach_parts: {{double_screw: {legs}}}\n"
        "attach_diameters: {double_screw: 0.006}\n"
        f"top: {{ file: top.xml, center: [{length / 2}, 0.3, 0.025], holes: [\n"
        + ",\n".join(top)
        + "\n]}\n"
        "leg: { file: leg.xml, center: [0.2, 0.025, 0.025], holes: [\n"
        + _hole((0.0, 0.025, 0.025), (1, 0, 0), "double_screw")
        + "\n]}\n"
    )
    return kit


def measure(kit_path: Path, repeats: int) -> tuple[float, int, int, int, int]:
    """(median seconds of load + preplan, parts, holes, matings evaluated, search nodes)."""
    times = []
    result = None
    for _ in range(repeats):
        start = time.perf_counter()
        kit = load_kit(kit_path)
        result = preplan(kit)
        times.append(time.perf_counter() - start)
    assert result is not None and result.assembly is not None, (
        f"{kit_path}: {result and result.failure}"
    )
    parts = sum(p.count for p in kit.parts)
    holes = sum(p.count * len(p.holes) for p in kit.parts)
    return (
        statistics.median(times),
        parts,
        holes,
        result.stats.matings_evaluated,
        result.stats.nodes,
    )


def perturbed_rows(
    kits: list[Path], seeds: int, timeout: float, families: list[str], budget: int | None = None
) -> None:
    """Per level: recovered fraction, median and worst preplan time over kits x seeds.

    `families` (tests/unit/preplan/families.py) are judged against their design."""
    if seeds <= 0 or not (kits or families):
        return
    print(
        f"\n{'level':<8} {'recovered':>10} {'fraction':>9} {'median s':>9} {'max s':>7}"
        f" {'cpu med':>9} {'cpu max':>7}"
    )
    truths = {path: preplan(load_kit(path)).assembly for path in kits}
    default_budget = PreplanParams().max_matings
    with tempfile.TemporaryDirectory() as tmp:
        for family in families:
            path, truth = write(FAMILIES[family](), Path(tmp) / "designs" / family)
            kits = [*kits, path]
            truths[path] = truth
        per_kit: dict[tuple[str, str], tuple[int, list[float]]] = {}
        for level in LEVELS:
            good, times, cpus = 0, [], []
            failed: list[str] = []
            for path in kits:
                kit_good, kit_times, kit_cpu = 0, [], []
                for seed in range(seeds):
                    folder = Path(tmp) / level.name / f"{path.stem}{seed}"
                    case = perturb(load_kit(path), truths[path], level, seed, folder)
                    start, cpu = time.perf_counter(), time.process_time()
                    result = preplan(
                        load_kit(case.path, ProblemSink()),
                        PreplanParams(timeout=timeout, max_matings=budget or default_budget),
                    )
                    kit_times.append(time.perf_counter() - start)
                    kit_cpu.append(time.process_time() - cpu)
                    if recovered(case, result):
                        kit_good += 1
                    else:
                        failed.append(f"{path.stem}#{seed}")
                per_kit[(path.stem, level.name)] = (kit_good, kit_cpu)
                good += kit_good
                times += kit_times
                cpus += kit_cpu
            total = len(kits) * seeds
            print(
                f"{level.name:<8} {good:>4} of {total:<3} {good / total:>9.2f} "
                f"{statistics.median(times):>9.2f} {max(times):>7.2f}"
                f" {statistics.median(cpus):>9.2f} {max(cpus):>7.2f}"
                + (f"   not recovered: {', '.join(failed)}" if failed else ""),
                flush=True,
            )
    names = [level.name for level in LEVELS]
    print(f"\nper kit: recovered of {seeds}, median / worst CPU seconds")
    print(f"{'kit':<18}" + "".join(f"{n:>20}" for n in names))
    for path in kits:
        cells = []
        for name in names:
            kit_good, kit_times = per_kit[(path.stem, name)]
            cells.append(
                f"{kit_good}/{seeds} {statistics.median(kit_times):5.2f}/{max(kit_times):5.2f}"
            )
        print(f"{path.stem:<18}" + "".join(f"{c:>20}" for c in cells))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-parts", type=int, default=24)
    parser.add_argument("--seeds", type=int, default=3, help="perturbed copies per kit and level")
    parser.add_argument("--kits", default="", help="example kits to perturb (default: all)")
    parser.add_argument(
        "--timeout", type=float, default=10.0, help="seconds per perturbed kit (a safety net)"
    )
    parser.add_argument(
        "--budget",
        type=int,
        default=None,
        help="matings after the beam (PreplanParams.max_matings)",
    )
    parser.add_argument("--perturbed-only", action="store_true")
    parser.add_argument(
        "--families",
        default="",
        help=f"generated furniture to perturb too, comma-separated ({', '.join(FAMILIES)}; 'all')",
    )
    args = parser.parse_args()
    kits = [p for p in EXAMPLES if not args.kits or p.stem in args.kits.split(",")]
    families = (
        list(FAMILIES) if args.families == "all" else [f for f in args.families.split(",") if f]
    )
    if args.perturbed_only:
        perturbed_rows(kits, args.seeds, args.timeout, families, args.budget)
        return 0
    measure(LACK, 1)  # warm-up: imports and first-call costs
    rows: list[tuple[str, tuple[float, int, int, int, int]]] = [("lack", measure(LACK, 7))]
    rows += [(f"{path.parent.name} (example)", measure(path, 3)) for path in EXAMPLES]
    with tempfile.TemporaryDirectory() as tmp:
        for n in range(1, args.max_parts - 1):
            if (n + 2) % 2 and n + 2 != args.max_parts:
                continue
            folder = Path(tmp) / f"bookshelf{n}"
            folder.mkdir()
            rows.append((f"bookshelf, {n} shelves", measure(bookshelf(folder, n), 1)))
        for legs in range(3, args.max_parts, 4):
            folder = Path(tmp) / f"table{legs}"
            folder.mkdir()
            rows.append((f"long table, {legs} legs", measure(long_table(folder, legs), 1)))
    print(f"{'kit':<28} {'parts':>5} {'holes':>5} {'matings':>8} {'nodes':>6} {'seconds':>8}")
    for name, (seconds, parts, holes, matings, nodes) in rows:
        print(f"{name:<28} {parts:>5} {holes:>5} {matings:>8} {nodes:>6} {seconds:>8.3f}")
    lack = rows[0][1][0]
    print(f"\nLack kit: {lack:.3f} s, {0.5 / lack:.0f}x under the 0.5 s target")
    for name, (seconds, parts, *_rest) in rows:
        if parts == 20:
            print(f"{name}, 20 parts: {seconds:.3f} s, {10 / seconds:.1f}x under the 10 s target")
    perturbed_rows(kits, args.seeds, args.timeout, families, args.budget)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
