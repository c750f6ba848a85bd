"""The demo's first phase: the kit through the geometric preplanner to a blueprint.

`load_or_make_blueprint` runs `ikeabot.blueprint` (the preplanner's command) into the output
directory and reads back poses.json and blueprint.abpl. Spots are joined by name: the join
at `table_top.hole[2]` says which pose a leg placed there must reach (legs are alike).
"""

from __future__ import annotations

import contextlib
import io
import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np


class DemoError(Exception):
    """A problem the demo reports to its user (bad input, a phase that found no answer)."""

    def __init__(self, message: str, code: int = 1) -> None:
        super().__init__(message)
        self.code = code


@dataclass(frozen=True)
class Blueprint:
    """What the preplanner wrote: the ABPL blueprint and every part's pose in the root frame."""

    directory: Path
    abpl_path: Path
    abpl_text: str
    root: str  # the frame part (`table_top`)
    parts: dict[str, tuple[str, np.ndarray]]  # name -> (kit part type, pose in root frame)
    spots: dict[str, str]  # root spot (`table_top.hole[0]`) -> part joined there (`leg[0]`)
    holes: dict[str, int]  # root spot -> the root part's hole index

    def target(self, spot: str) -> np.ndarray:
        """Pose (in the root's frame) of the part that a step puts at `spot`."""
        return self.parts[self.spots[spot]][1]


def load_or_make_blueprint(
    kit_path: str | Path, out_dir: str | Path, robots: Sequence[str] = ("deliverer", "assembler")
) -> Blueprint:
    """Run the preplanner on the kit into `out_dir`, then read its poses.json and blueprint."""
    kit_path, out_dir = Path(kit_path), Path(out_dir)
    try:
        from ikeabot.blueprint import cli_main
    except ImportError as err:
        raise DemoError(
            f"the geometric preplanner (ikeabot.blueprint) is not available: {err}; "
            "it writes the blueprint the demo needs",
            70,
        ) from None
    if not kit_path.is_file():
        raise DemoError(f"{kit_path}: no such kit file")
    argv = [str(kit_path), "-o", str(out_dir), "--robots", ",".join(robots)]
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = cli_main(argv)
    if status != 0:
        detail = err.getvalue().strip() or out.getvalue().strip()
        raise DemoError(
            f"the preplanner failed on {kit_path} (status {status}): {detail}",
            status if status in (1, 2, 3) else 70,
        )
    return read_blueprint(out_dir)


def read_blueprint(directory: str | Path) -> Blueprint:
    directory = Path(directory)
    poses_path, abpl_path = directory / "poses.json", directory / "blueprint.abpl"
    for p in (poses_path, abpl_path):
        if not p.is_file():
            raise DemoError(f"the preplanner wrote no {p.name} in {directory}")
    try:
        doc = json.loads(poses_path.read_text(encoding="utf-8"))
        root = doc["frame"]
        parts = {
            name: (v["type"], np.asarray(v["transform"], float)) for name, v in doc["parts"].items()
        }
        spots: dict[str, str] = {}
        holes: dict[str, int] = {}
        for j in doc["joins"]:
            a, b = j["a"], j["b"]
            if b["part"] == root:
                a, b = b, a
            if a["part"] != root:
                continue  # only joins to the root part are placed by the demo's robots
            spots[a["spot"]] = b["part"]
            holes[a["spot"]] = int(a["hole"])
    except (KeyError, TypeError, ValueError) as err:
        raise DemoError(f"{poses_path}: not a poses.json the demo understands ({err})") from None
    return Blueprint(
        directory, abpl_path, abpl_path.read_text(encoding="utf-8"), root, parts, spots, holes
    )
