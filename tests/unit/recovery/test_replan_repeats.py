"""A re-plan that would start from the same failure and the same world as the last one is
recognised (a verdict), not run again unchanged."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ikeabot.recovery import ReplanStart


@dataclass
class _World:
    poses: dict[str, np.ndarray]

    @property
    def parts(self) -> dict[str, object]:
        return dict.fromkeys(self.poses)

    def part_pose(self, name: str) -> np.ndarray:
        T = np.eye(4)
        T[:3, 3] = self.poses[name]
        return T


@dataclass
class _Robot:
    pose: tuple[float, float, float]

    def base_pose(self) -> tuple[float, float, float]:
        return self.pose


@dataclass
class _Cell:
    world: _World
    robots: dict[str, _Robot] = field(default_factory=dict)


def _cell(leg=(0.9, 0.5, 0.0), yaw=0.0) -> _Cell:
    w = _World({"table_top": np.array([0.0, -0.27, 0.18]), "leg[2]": np.array(leg)})
    return _Cell(w, {"deliverer": _Robot((2.2, -2.2, yaw)), "assembler_2": _Robot((0.8, 0.9, 1))})


WHY = "step 1 `step pick_up(deliverer, leg[2]);` failed 3 times: pick_up: no free side"
OBS = {("leg[2]", "held"): False, ("leg[2].end", "attached_to"): "table_top.hole[2]"}


def test_the_same_failure_from_the_same_world_repeats() -> None:
    a = ReplanStart.of(WHY, OBS, _cell())  # type: ignore[arg-type]
    b = ReplanStart.of(WHY, dict(OBS), _cell(leg=(0.901, 0.5, 0.0)))  # type: ignore[arg-type]
    assert b.repeats(a)
    assert not a.repeats(None)  # the first re-plan never does


def test_another_failure_a_moved_part_or_robot_or_another_state_does_not() -> None:
    a = ReplanStart.of(WHY, OBS, _cell())  # type: ignore[arg-type]
    assert not ReplanStart.of("assembler_2 broke down", OBS, _cell()).repeats(a)  # type: ignore[arg-type]
    assert not ReplanStart.of(WHY, OBS, _cell(leg=(0.95, 0.5, 0.0))).repeats(a)  # type: ignore[arg-type]
    assert not ReplanStart.of(WHY, OBS, _cell(yaw=0.3)).repeats(a)  # type: ignore[arg-type]
    held = {**OBS, ("leg[2]", "held"): True}
    assert not ReplanStart.of(WHY, held, _cell()).repeats(a)  # type: ignore[arg-type]
