"""The one error type of kit loading: which file, which field, what is wrong."""

from __future__ import annotations


class KitError(Exception):
    """A kit that cannot be used as written, rendered `error: <file>: <field>: <message>`."""

    def __init__(self, file: str, field: str, message: str) -> None:
        super().__init__(file, field, message)
        self.file = file
        self.field = field
        self.message = message

    def render(self) -> str:
        return f"error: {self.file}: {self.field}: {self.message}"

    def __str__(self) -> str:
        return self.render()
