"""How high a youBot's hand reaches level.

Two robots carry a panel with their grippers level (`CarryPlace`); a panel whose blueprint
pose puts its hands above the highest point a level hand reaches cannot be set down on its
holes. `level_reach_height()` is that height, from the youBot model
(`ikeabot.sim.skills.reach.highest_level`: the skills' level-hand IK at its best reach); the
build orientation (`ikeabot.demo.orientation`) checks every held panel against it.
"""

from __future__ import annotations

from ikeabot.sim.skills.reach import highest_level_of


def level_reach_height() -> float:
    """The highest the youBot's TCP gets above the floor with the gripper's approach axis
    level (m), the base standing where it likes (`highest_level`; computed once)."""
    return highest_level_of()
