"""What an implementation answers for a case, in the form of the command-line contract.

`check` answers are an exit status and the diagnostics as `abpl check --format json` prints
them; `solve` answers are a status, a plan length and a recipe. The in-process compiler and
an external command both produce these values, so one judge compares them with the case.
"""

from __future__ import annotations

import json
from dataclasses import dataclass


class ContractError(Exception):
    """The implementation's output does not follow the contract (docs/conformance.md)."""


@dataclass(frozen=True)
class Diag:
    code: str
    severity: str
    file: str | None
    line: int | None


@dataclass(frozen=True)
class CheckAnswer:
    exit_status: int
    diagnostics: tuple[Diag, ...]


@dataclass(frozen=True)
class SolveAnswer:
    status: str  # solved-optimally / solved / unsolvable / anything else is no answer
    plan_length: int | None
    recipe: str


SOLVE_STATUSES = ("solved-optimally", "solved", "unsolvable")


def diagnostics_from_json(text: str) -> tuple[Diag, ...]:
    """The diagnostics of `abpl check --format json`: a JSON array of objects with `code`,
    `severity` and `span` (`{"file", "line", ...}` or null)."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as err:
        raise ContractError(f"stdout is not JSON ({err.msg} at line {err.lineno})") from None
    if not isinstance(data, list):
        raise ContractError("stdout must be a JSON array of diagnostics")
    out = []
    for n, item in enumerate(data):
        if not isinstance(item, dict) or not isinstance(item.get("code"), str):
            raise ContractError(f"diagnostic {n} has no string `code`")
        severity = item.get("severity")
        if severity not in ("error", "warning"):
            raise ContractError(f"diagnostic {n} ({item['code']}) has severity {severity!r}")
        span = item.get("span")
        if span is not None and not (
            isinstance(span, dict) and isinstance(span.get("line"), int) and "file" in span
        ):
            raise ContractError(f"diagnostic {n} ({item['code']}): `span` needs `file` and `line`")
        out.append(
            Diag(
                item["code"],
                severity,
                None if span is None else str(span["file"]),
                None if span is None else span["line"],
            )
        )
    return tuple(out)


def solve_from_json(text: str) -> SolveAnswer:
    """The answer of `abpl solve --optimal --json`: an object with `status`, `plan_length`
    and the plan as `recipe` (text) or `steps` (objects with `text`)."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as err:
        raise ContractError(f"stdout is not JSON ({err.msg} at line {err.lineno})") from None
    if not isinstance(data, dict) or not isinstance(data.get("status"), str):
        raise ContractError("stdout must be a JSON object with a string `status`")
    length = data.get("plan_length")
    if length is not None and (not isinstance(length, int) or isinstance(length, bool)):
        raise ContractError(f"`plan_length` must be an integer, not {length!r}")
    if isinstance(data.get("recipe"), str):
        recipe = data["recipe"]
    else:
        steps = data.get("steps", [])
        if not isinstance(steps, list) or not all(
            isinstance(s, dict) and isinstance(s.get("text"), str) for s in steps
        ):
            raise ContractError("`steps` must be a list of objects with a `text` string")
        recipe = "".join(s["text"] + "\n" for s in steps)
    return SolveAnswer(data["status"], length, recipe)
