"""The thread model of a screw in its hole (used by Place to engage, by ScrewIn to turn).

Once Place has put the screw tip into the hole (within the capture tolerance), the screw
holds the bar on a helix about the hole axis: a fixed constraint whose relative pose is
``target @ S(phi)``, S = advance pitch*phi/2pi along the axis and turn phi about it. phi = 0
is the seated (blueprint) pose; `seat` replaces the thread by the final rigid attachment
(`ikeabot.sim.seat`: the thread is that model's screw variant).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pybullet as pb

from ikeabot.sim.seat import RESTING_FORCE, Seat, pose_in_base
from ikeabot.transforms import inv, rot4, trans

if TYPE_CHECKING:
    from ikeabot.sim.bar import BarGeometry
    from ikeabot.sim.world import World


@dataclass
class ThreadState(Seat):
    """A screw engaged in a hole: the constraint and the turns left until seated (the seat
    model's thread variant: ``x`` is the thread angle)."""

    part: str
    base_part: str
    target_in_base: np.ndarray
    axis_point: np.ndarray
    pitch: float
    phi: float
    cid: int
    seated: bool = False
    #: A jammed screw turns no further than this angle (a fault; None: it runs freely).
    jam_at: float | None = None

    def rel(self, x: float) -> np.ndarray:
        """Pose of the part in the base part's frame at thread angle `x` (0 = seated)."""
        turn = rot4((1.0, 0.0, 0.0), x, self.axis_point)
        return self.target_in_base @ trans(self.pitch * x / (2 * math.pi), 0, 0) @ turn

    @staticmethod
    def engage(
        world: World,
        part: str,
        base_part: str,
        target_in_base: np.ndarray,
        bar: BarGeometry,
        pitch: float = 0.001,
    ) -> ThreadState:
        E = inv(target_in_base) @ pose_in_base(world, base_part, part)
        h = float(E[0, 3])
        alpha = math.atan2(E[2, 1], E[1, 1])
        k = round((2 * math.pi * max(h, 0.0) / pitch - alpha) / (2 * math.pi))
        phi = alpha + 2 * math.pi * k
        a = np.array([0.0, bar.axis_offset[0], bar.axis_offset[1]])
        st = ThreadState(
            part, base_part, np.asarray(target_in_base, float), a, pitch, max(phi, 0.0), -1
        )
        st._hold(world, "thread", st.rel(st.phi), RESTING_FORCE)
        return st

    def turn(self, world: World, dphi: float) -> None:
        """Drive by dphi (backwards when negative); a jam stops the drive where it is."""
        stop = 0.0 if self.jam_at is None or dphi < 0 else self.jam_at
        self.phi = max(self.phi - dphi, stop)
        world.move_fixed(self.cid, self._com_rel(world, self.phi))

    def quasi_static(self, world: World) -> None:
        """Give the bar the base part's rigid motion: it turns by the thread, not by momentum
        (a spinning bar's momentum would otherwise drag the light top round)."""
        base, part = world.parts[self.base_part].body, world.parts[self.part].body
        c = world.client
        v, om = pb.getBaseVelocity(base, physicsClientId=c)
        cb = pb.getBasePositionAndOrientation(base, physicsClientId=c)[0]
        cp = pb.getBasePositionAndOrientation(part, physicsClientId=c)[0]
        # v + om x (cp - cb) in plain floats (np.cross costs ~30 us; this runs every substep)
        d = (cp[0] - cb[0], cp[1] - cb[1], cp[2] - cb[2])
        vp = [
            v[0] + (om[1] * d[2] - om[2] * d[1]),
            v[1] + (om[2] * d[0] - om[0] * d[2]),
            v[2] + (om[0] * d[1] - om[1] * d[0]),
        ]
        world.wake(part)
        pb.resetBaseVelocity(part, vp, list(om), physicsClientId=c)
