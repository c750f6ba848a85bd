"""The ABPL interpreter: states, applicability and effects under bindings, replay."""

from abpl.interp.interpreter import Interpreter, ReplayResult, StepError
from abpl.interp.state import State

__all__ = ["Interpreter", "ReplayResult", "State", "StepError"]
