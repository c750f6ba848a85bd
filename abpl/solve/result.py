"""What a planner run returns, in ABPL's terms (no planner library imported here)."""

from __future__ import annotations

from dataclasses import dataclass, field

# our statuses, as the CLI reports them
SOLVED, SOLVED_OPTIMALLY = "solved", "solved-optimally"
UNSOLVABLE, NO_ANSWER = "unsolvable", "no-answer"


@dataclass(frozen=True)
class PlanStep:
    action: str  # the lowered action (schema) name
    args: tuple[str, ...]  # object names, in the schema's parameter order


@dataclass
class SolveResult:
    status: str  # SOLVED, SOLVED_OPTIMALLY, UNSOLVABLE or NO_ANSWER
    planner: str
    time_s: float
    plan: list[PlanStep] = field(default_factory=list)
    expanded_states: int | None = None
    detail: str = ""  # the engine's own status, or why there is no answer
    log: str = ""
    via: str = "direct"  # "direct" (Fast Downward run by abpl) or "unified-planning"
    cost: int | None = None  # the plan's cost as the planner reports it (bookkeeping included)

    @property
    def solved(self) -> bool:
        return self.status in (SOLVED, SOLVED_OPTIMALLY)


class PlannerUnavailable(Exception):
    """The requested engine is not installed or cannot take this problem."""

    def __init__(self, message: str, features: frozenset[str] = frozenset()) -> None:
        super().__init__(message)
        self.features = features  # the problem's features, when the engine rejected them


class UnknownPlanner(PlannerUnavailable):
    """`--planner NAME` names no installed planner (a usage error)."""

    def __init__(self, message: str, available: list[str]) -> None:
        super().__init__(message)
        self.available = available
