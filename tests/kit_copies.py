"""A kit folder copied into a test's tmp_path with text edits to its YAML (bad or odd input
made from a good kit)."""

from __future__ import annotations

import shutil
from pathlib import Path

#: The Lack kit's folder (examples/kits/lack).
LACK_DIR = Path(__file__).resolve().parents[1] / "examples" / "kits" / "lack"


def copied_kit(
    tmp_path: Path, *edits: tuple[str, str], source: Path = LACK_DIR, count: int = -1
) -> Path:
    """`source` copied to tmp_path/<its name>, each (old, new) of `edits` replaced in its
    <name>.yaml (`count`: only the first so many of each; -1: all), each `old` asserted to be
    there; the copied YAML's path."""
    folder = tmp_path / source.name
    shutil.copytree(source, folder)
    kit = folder / f"{source.name}.yaml"
    text = kit.read_text()
    for old, new in edits:
        assert old in text, old
        text = text.replace(old, new, count)
    kit.write_text(text)
    return kit
