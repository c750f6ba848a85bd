"""Recovery without a human: the skill's own local recovery first, else a re-plan.

`local.recover` undoes what a failed step attempt left so the dispatcher's retry can work
(back a jammed screw out before driving it again, let go of a part whose flip failed, grasp
a dropped part again, re-seat a part placed off its hole). `replan.replan` makes the observed
world the initial state of a new ABPL problem with the same goals for the robots still
working, solved by the compiler's pipeline like the first plan. `CrewCannotFinish` (exit
`EXIT_CREW_CANNOT_FINISH`) is the verdict when no recipe exists for what is left.
"""

from __future__ import annotations

from ikeabot.recovery.local import LocalRecovery, recover
from ikeabot.recovery.replan import (
    EXIT_CREW_CANNOT_FINISH,
    CrewCannotFinish,
    Replan,
    ReplanStart,
    replan,
    replan_freeing_hands,
)

__all__ = [
    "EXIT_CREW_CANNOT_FINISH",
    "CrewCannotFinish",
    "LocalRecovery",
    "Replan",
    "ReplanStart",
    "recover",
    "replan",
    "replan_freeing_hands",
]
