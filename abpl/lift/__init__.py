"""Lifting plans back to ABPL recipes, and reading recipes."""
