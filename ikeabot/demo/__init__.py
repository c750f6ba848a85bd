"""The end-to-end demo: kit -> preplanner -> ABPL -> dispatcher -> simulation -> report."""

from ikeabot.demo.blueprint import Blueprint, DemoError, load_or_make_blueprint, read_blueprint

__all__ = ["Blueprint", "DemoError", "load_or_make_blueprint", "read_blueprint"]
