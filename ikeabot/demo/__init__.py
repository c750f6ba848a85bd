"""The end-to-end demo: kit -> preplanner -> ABPL -> dispatcher -> simulation -> report."""

from ikeabot.demo.blueprint import Blueprint, make_blueprint

__all__ = ["Blueprint", "make_blueprint"]
