"""The one error type of kit loading: which file, which field, what is wrong."""

from __future__ import annotations

from ikeabot.problems import EXIT_FAILED, BackendError, Problem, at


class KitError(BackendError):
    """A kit that cannot be used as written, rendered `error: <file>: <field>: <message>`."""

    def __init__(self, file: str, field: str, message: str, exit_code: int = EXIT_FAILED) -> None:
        super().__init__(Problem(message, at(file, field), exit_code=exit_code))
        self.file = file
        self.field = field
        self.message = message
