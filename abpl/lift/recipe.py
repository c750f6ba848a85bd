"""Recipes as Python objects: the steps of a plan in ABPL terms (Listing 3 of the paper).

A step names its action and one argument per parameter: an object path, or for a group
parameter the group its members come from. The `where` annotation records every choice
the step made that its arguments do not show: which member a symbolic index such as
`table_top.hole[0]` picked, and which member is `leg[i]` of a group parameter `leg(Leg)[4]`.
The left side of a binding is in the action's scope, the right side a global object path.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class RecipeStep:
    action: str
    args: tuple[str, ...]
    bindings: tuple[tuple[str, str], ...] = field(default=())  # (symbol, object path)

    def binding(self, symbol: str) -> str | None:
        return dict(self.bindings).get(symbol)

    def text(self) -> str:
        where = ""
        if self.bindings:
            where = " where " + ", ".join(f"{s} = {p}" for s, p in self.bindings)
        return f"step {self.action}({', '.join(self.args)}){where};"

    def as_json(self) -> dict:
        return {
            "action": self.action,
            "args": list(self.args),
            "bindings": dict(self.bindings),
            "text": self.text(),
        }


def recipe_text(steps: list[RecipeStep]) -> str:
    return "".join(s.text() + "\n" for s in steps)
