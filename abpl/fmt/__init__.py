"""The canonical formatter behind `abpl fmt`."""

from abpl.fmt.formatter import cond_text, format_program, format_recipe, step_text

__all__ = ["cond_text", "format_program", "format_recipe", "step_text"]
