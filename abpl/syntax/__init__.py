"""ABPL syntax: grammar loading, parse tree to AST, formatting."""

from abpl.syntax.parser import parse_program, parse_recipe

__all__ = ["parse_program", "parse_recipe"]
