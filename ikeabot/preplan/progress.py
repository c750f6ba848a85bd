"""A rich progress bar for long searches, on standard error, shown only after a second."""

from __future__ import annotations

import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from ikeabot.preplan.state import Progress as ProgressCallback

DELAY = 1.0  # seconds of searching before the bar appears


@contextmanager
def search_progress(
    enabled: bool | None = None, delay: float = DELAY
) -> Iterator[ProgressCallback]:
    """Yield a `preplan(..., progress=)` callback drawing the matings evaluated of the budget.

    Draws only on a terminal (or when `enabled`), transient: the bar is gone when it ends.
    """
    console = Console(stderr=True)
    show = console.is_terminal if enabled is None else enabled
    start = time.monotonic()
    bar = Progress(
        TextColumn("preplanning"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("{task.fields[found]}"),
        TimeElapsedColumn(),
        console=console,
        transient=True,
    )
    task = None

    def update(evaluated: int, budget: int, found: bool) -> None:
        nonlocal task
        if not show or time.monotonic() - start < delay:
            return
        if task is None:
            bar.start()
            task = bar.add_task("search", total=budget, found="")
        note = "(an assembly found)" if found else ""
        bar.update(task, completed=min(evaluated, budget), total=budget, found=note)

    try:
        yield update
    finally:
        if task is not None:
            bar.stop()
            sys.stderr.flush()
