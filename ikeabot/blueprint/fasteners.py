"""How a fastener joins two parts: turned in (`screw`) or pushed home (`press_fit`).

The kit says so in `attach_kinds:` when it can; otherwise the fastener's name does, as a
person reading the parts list would (a `wood_screw`, a `cam_bolt`, a `dowel`). A fastener
that neither names is `None`: no action or skill joins it, and the demo refuses the kit.
"""

from __future__ import annotations

from typing import Literal

from ikeabot.kit.model import Kit

FastenerKind = Literal["screw", "press_fit"]
#: Words in a fastener's name that say its kind, when the kit gives none.
KIND_WORDS: dict[FastenerKind, tuple[str, ...]] = {
    "screw": ("screw", "bolt"),
    "press_fit": ("dowel", "pin", "peg"),
}


def fastener_kind(kit: Kit, name: str) -> FastenerKind | None:
    """The kind of fastener `name` of `kit`: its `attach_kinds:` entry, else from its name."""
    declared = next((f.kind for f in kit.fasteners if f.name == name), None)
    if declared in KIND_WORDS:
        return declared  # type: ignore[return-value]
    lowered = name.lower()
    for kind, words in KIND_WORDS.items():
        if any(word in lowered for word in words):
            return kind
    return None
