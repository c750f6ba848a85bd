"""Watching running steps: a divergence is named where it happens, not at the step's end."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from ikeabot.kinematics.model import finger_mean

if TYPE_CHECKING:
    from ikeabot.sim.robot import SimRobot
    from ikeabot.sim.world import World

#: A grasp that disappears while the fingers are not opened this far (m) within GRIP_WINDOW
#: seconds was not let go: it slipped.
GRIP_OPENING = 0.001
GRIP_WINDOW = 0.5
#: A screw being driven whose thread has not advanced in this long (s) is jammed.
JAM_WINDOW = 2.0


@dataclass(frozen=True)
class Divergence:
    """What the world shows that the recipe does not expect: kind, robot, part, message."""

    kind: str  # grip | jam | breakdown
    robot: str
    part: str
    t: float
    message: str


@dataclass
class _Lost:
    part: str
    t: float
    finger_cmd: float


@dataclass
class Watch:
    """Per control period checks over the robots and the running screw drives."""

    robots: dict[str, SimRobot]
    holding: dict[str, str | None] = field(default_factory=dict)
    lost: dict[str, _Lost] = field(default_factory=dict)
    spin: dict[str, tuple[float, float]] = field(default_factory=dict)  # part -> (phi, since)
    fingers: dict[str, float] = field(default_factory=dict)  # finger command at the last check

    def forget(self, robot: str) -> None:
        """The executor let go for `robot` itself (a recovery): no slip to look for."""
        self.holding.pop(robot, None)
        self.lost.pop(robot, None)

    def check(self, world: World, spinning: dict[str, str]) -> list[Divergence]:
        """`spinning`: part -> robot for the screw drives running now."""
        out = []
        for name, r in self.robots.items():
            now_holds = r.holding
            before = self.holding.get(name)
            if before is not None and now_holds is None and not r.tool_held:
                # against the finger command while it still held: a release opens them
                self.lost[name] = _Lost(before, world.time, self.fingers.get(name, _fingers(r)))
            self.holding[name] = now_holds
            self.fingers[name] = _fingers(r)
            lost = self.lost.get(name)
            if lost is None:
                continue
            if now_holds is not None or _fingers(r) - lost.finger_cmd > GRIP_OPENING:
                del self.lost[name]  # let go on purpose (the fingers open), or grasped again
            elif world.time - lost.t >= GRIP_WINDOW:
                del self.lost[name]
                out.append(
                    Divergence(
                        "grip",
                        name,
                        lost.part,
                        world.time,
                        f"{name} lost its grip on {lost.part} (fingers closed, nothing held)",
                    )
                )
        for part in list(self.spin):
            if part not in spinning:
                del self.spin[part]
        for part, robot in spinning.items():
            th = world.threads.get(part)
            phi = getattr(th, "phi", None)
            if phi is None:
                continue
            last = self.spin.get(part)
            if last is None or phi < last[0] - 1e-6:
                self.spin[part] = (phi, world.time)
            elif world.time - last[1] >= JAM_WINDOW:
                del self.spin[part]
                out.append(
                    Divergence(
                        "jam",
                        robot,
                        part,
                        world.time,
                        f"the screw of {part} stopped turning "
                        f"{phi / 6.283185307179586:.1f} turns short of seated",
                    )
                )
        return out


def _fingers(r: SimRobot) -> float:
    return finger_mean(r.q_cmd)
