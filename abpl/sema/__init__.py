"""ABPL semantic analysis: symbols, types, instances, groups, checks."""

from abpl.sema.check import check_items
from abpl.sema.loader import load_program

__all__ = ["check_items", "load_program"]
