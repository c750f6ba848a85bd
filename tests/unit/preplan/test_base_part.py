"""The base part the assembly is built on (`ikeabot.preplan.base`): the kit's first type,
unless its parts have one hole each (a kit listing its legs first)."""

from __future__ import annotations

from pathlib import Path

import pytest
from kit_copies import copied_kit

from ikeabot.kit import load_kit
from ikeabot.preplan import preplan
from ikeabot.preplan.base import base_first, base_type

ROOT = Path(__file__).resolve().parents[3]
KITS = [*ROOT.glob("examples/kits/*/*.yaml"), *ROOT.glob("tests/unit/demo/kits/*/*.yaml")]


@pytest.mark.parametrize("kit", sorted(KITS), ids=lambda k: k.stem)
def test_every_kit_is_built_on_the_type_it_lists_first(kit: Path) -> None:
    """The shipped and test kits list their base first (the stool's table_top, not its
    lower_top of 8 holes); only legs_first_table does not."""
    loaded = load_kit(kit)
    base = base_type(loaded)
    if kit.stem == "legs_first_table":
        assert (loaded.parts[0].name, base.name) == ("leg", "top")
    else:
        assert base is loaded.parts[0]
        assert base_first(loaded) is loaded


def test_a_kit_listing_its_legs_first_is_built_on_its_top(tmp_path: Path) -> None:
    kit = load_kit(copied_kit(tmp_path, ("{table_top: 1, leg: 4}", "{leg: 4, table_top: 1}")))
    result = preplan(kit)
    assert result.assembly is not None
    assert result.assembly.kit.parts[0].name == "table_top"
    assert any("base part: built on `table_top`" in n.message for n in result.notes)
