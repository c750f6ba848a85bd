"""Execution monitoring: the simulated world read back as ABPL fluents, and what diverges.

`observe` is the one mapping from the simulation to fluents (who holds what, which screw is
in which hole and seated, whether the base part is upside down); `world_state` applies it to
every fluent of a model, the state re-planning starts from. `Watch` looks at running steps
every control period and names a divergence where it happens (a grip lost, a screw that
stopped turning, a robot that no longer answers).
"""

from __future__ import annotations

from ikeabot.monitor.mapping import differences, observe, world_state
from ikeabot.monitor.watch import Divergence, Watch

__all__ = ["Divergence", "Watch", "differences", "observe", "world_state"]
