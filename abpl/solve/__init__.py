"""Solving lowered problems with unified-planning engines."""
