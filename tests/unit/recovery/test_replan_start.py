"""A re-plan starts from what the world shows and, for the fluents it cannot see, from what
the steps done so far made them (`start_state`): the stool's carried lower top is joined to
the upper legs by spots the world does not read; read from the first initial state they were
free again, and the re-plan after the carry found no recipe (seed 6 of the default faults)."""

from __future__ import annotations

from dataclasses import dataclass

import ikeabot.monitor as monitor
from ikeabot.recovery.replan import start_state


@dataclass(frozen=True)
class _Obj:
    path: str


class _Model:
    paths = {"upper_leg[2].hole", "lower_top.hole_1"}

    def lookup(self, path: str) -> object | None:
        return _Obj(path) if path in self.paths else None


def test_unseen_fluents_keep_what_the_steps_made_them_and_seen_ones_are_read(
    monkeypatch,
) -> None:
    seen = {("lower_top.lower_leg_hole[0]", "attached_to"): "lower_leg[0].end"}
    seen[("assembler.arm", "holding")] = None
    monkeypatch.setattr(monitor, "world_state", lambda cell, model: dict(seen))
    belief = {
        ("upper_leg[2].hole", "attached_to"): _Obj("lower_top.hole_1"),  # unseen: kept
        ("lower_top.hole_1", "attached_to"): _Obj("upper_leg[2].hole"),
        ("assembler.arm", "holding"): _Obj("lower_top"),  # seen: the world wins
        ("table_top", "upside_down"): True,
        ("odd", "name"): "not an object",  # neither a value nor a path: left out
    }
    start = start_state(object(), _Model(), belief)  # type: ignore[arg-type]
    assert start == {
        ("upper_leg[2].hole", "attached_to"): "lower_top.hole_1",
        ("lower_top.hole_1", "attached_to"): "upper_leg[2].hole",
        ("assembler.arm", "holding"): None,
        ("table_top", "upside_down"): True,
        ("lower_top.lower_leg_hole[0]", "attached_to"): "lower_leg[0].end",
    }
    assert start_state(object(), _Model()) == seen  # type: ignore[arg-type]
