"""The dispatcher (section VI and VIII of the paper): a recipe in, robots running it out.

`DispatchPlan.build(model, steps)` derives the partial order, roles and episodes;
`Crew(plan, executor)` runs one agent per robot over an in-process bus;
`run_timed(plan, durations)` does the same with fixed step durations (no simulation);
`makespan_bound(plan, durations)` gives the critical-path / robot-work lower bound.
"""

from ikeabot.dispatch.agent import Crew, Executor, Outcome, RobotAgent, TimedExecutor, run_timed
from ikeabot.dispatch.board import Board, StepEvent, StepRun
from ikeabot.dispatch.bound import Bound, makespan_bound
from ikeabot.dispatch.bus import Abort, Bus, Claim, Done, Start, message_json
from ikeabot.dispatch.effects import BoundStep, DispatchError, bind_recipe
from ikeabot.dispatch.order import Edge, PartialOrder, deorder
from ikeabot.dispatch.plan import DispatchPlan, Episode, RobotInfo, Slot, robots_of, role_of

__all__ = [
    "Abort",
    "Board",
    "Bound",
    "BoundStep",
    "Bus",
    "Claim",
    "Crew",
    "DispatchError",
    "DispatchPlan",
    "Done",
    "Edge",
    "Episode",
    "Executor",
    "Outcome",
    "PartialOrder",
    "RobotAgent",
    "RobotInfo",
    "Slot",
    "Start",
    "StepEvent",
    "StepRun",
    "TimedExecutor",
    "bind_recipe",
    "deorder",
    "makespan_bound",
    "message_json",
    "robots_of",
    "role_of",
    "run_timed",
]
