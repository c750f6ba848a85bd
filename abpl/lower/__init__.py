"""Lowering the checked ABPL model to a STRIPS task, a unified-planning Problem and PDDL."""

from abpl.lower.problem import Lowered, LowerOptions, lower_model

__all__ = ["LowerOptions", "Lowered", "lower_model"]
