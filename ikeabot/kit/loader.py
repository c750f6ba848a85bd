"""Read a kit file (Listing 1 of the IkeaBot paper) into a checked `Kit`.

The file is YAML, read with a safe loader that also refuses duplicate keys. Every problem is
reported as a `KitError` naming the file and the field (`table_top.holes[2].direction`).
"""

from __future__ import annotations

import difflib
import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from abpl.keywords import RESERVED
from ikeabot.kit.errors import KitError
from ikeabot.kit.geometry import load_geometry, resolve_inside
from ikeabot.kit.model import Fastener, Hole, Kit, PartType, Shape
from ikeabot.problems import ProblemSink, at

TOP_FIELDS = ("parts", "attach_parts", "hole_diameters", "attach_diameters", "attach_kinds")
#: How a fastener joins (`attach_kinds:`, optional): turned in, or pushed home.
FASTENER_KINDS = ("screw", "press_fit")
PART_FIELDS = ("file", "center", "holes")
HOLE_FIELDS = ("diameter", "position", "direction", "pass_through")
# Names the blueprint itself declares, and ABPL keywords.
RESERVED_NAMES = frozenset({"robot", "arm", "hole", "attachment_spot", *RESERVED, *TOP_FIELDS})
NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
# Resource limits (docs/limits.md): each is checked before what it protects is built.
MAX_KIT_BYTES = 1_048_576  # the kit file, read no further
MAX_YAML_DEPTH = 64  # mappings and lists inside one another
MAX_PARTS = 1_000  # part instances: the sum of the `parts:` counts
MAX_FASTENERS = 10_000  # the sum of the `attach_parts:` counts
MAX_NUMBER_CHARS = 30  # an integer or float literal; Python refuses ints past 4,300 digits
MAX_SHOWN = 60  # characters of a value echoed in a message
DIAMETER_TOLERANCE = 1e-4  # meters: two diameters closer than this are the same size
BOUNDS_SLACK = 0.005  # meters: holes and centres may sit this far outside the part's bounds
MAX_PART_SIZE = 10.0  # meters: a part larger than this across is a kit drawn in millimetres
# A hole farther outside than the slack is a warning (real models place holes on the visual
# mesh, off the collision primitives), unless it is this fraction of the part's diagonal away.
HOLE_ABSURD_FRACTION = 0.5
#: meters: how far along (and against) a hole's direction the direction check looks.
DIRECTION_PROBE = 0.005
#: meters: no furniture fastener is wider (a cam housing's hole is 15-25 mm); a larger
#: diameter is a number written in millimetres.
MAX_DIAMETER = 0.05


class _UniqueKeyLoader(yaml.SafeLoader):
    """The safe loader, refusing a key given twice in one mapping, aliases (`*name`: a kit
    has no use for them, and a 1 KB alias bomb expands to gigabytes), nesting deeper than
    MAX_YAML_DEPTH (PyYAML composes recursively) and overlong numbers. Also reads `1e-3` as
    a number (YAML 1.1 wants `1.0e-3`)."""

    def __init__(self, stream) -> None:
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            raise yaml.composer.ComposerError(
                None,
                None,
                f"aliases (*{_clip(event.anchor or '')}) are not allowed in a kit",
                event.start_mark,
            )
        self._depth += 1
        try:
            if self._depth > MAX_YAML_DEPTH:
                event = self.peek_event()
                raise yaml.composer.ComposerError(
                    None,
                    None,
                    f"nested more than {MAX_YAML_DEPTH} levels deep",
                    event.start_mark,
                )
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def construct_yaml_int(self, node):
        self._check_length(node)
        return super().construct_yaml_int(node)

    def construct_yaml_float(self, node):
        self._check_length(node)
        return super().construct_yaml_float(node)

    def _check_length(self, node) -> None:
        if len(node.value) > MAX_NUMBER_CHARS:
            raise yaml.constructor.ConstructorError(
                None,
                None,
                f"a number of {len(node.value):,} characters (at most {MAX_NUMBER_CHARS})",
                node.start_mark,
            )

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: set[object] = set()
        for key_node, _value in node.value:
            key = self.construct_object(key_node, deep=deep)
            if not isinstance(key, (str, int, float, bool)):
                continue
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key '{key}'", key_node.start_mark
                )
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


_UniqueKeyLoader.add_constructor("tag:yaml.org,2002:int", _UniqueKeyLoader.construct_yaml_int)
_UniqueKeyLoader.add_constructor("tag:yaml.org,2002:float", _UniqueKeyLoader.construct_yaml_float)
_UniqueKeyLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$"),
    list("-+0123456789."),
)


def _clip(text: str) -> str:
    return text if len(text) <= MAX_SHOWN else text[: MAX_SHOWN - 3] + "..."


def load_kit(path: str | Path, problems: ProblemSink | None = None) -> Kit:
    """Load and check the kit file at `path`; raise `KitError` on the first problem.

    Warnings (a hole off the part's geometry) go to `problems` when given.
    """
    path = Path(path)
    file = str(path)
    try:
        with path.open("rb") as f:
            data = f.read(MAX_KIT_BYTES + 1)
        if len(data) > MAX_KIT_BYTES:
            raise KitError(file, "<file>", f"larger than {MAX_KIT_BYTES:,} bytes, the limit")
        text = data.decode("utf-8")
    except FileNotFoundError:
        raise KitError(file, "<file>", "no such file") from None
    except UnicodeDecodeError as err:
        raise KitError(
            file, "<file>", f"not UTF-8 text ({err.reason} at byte {err.start})"
        ) from None
    except OSError as err:
        raise KitError(file, "<file>", f"cannot read: {err.strerror or err}") from None
    try:
        data = yaml.load(text, Loader=_UniqueKeyLoader)  # noqa: S506 - a SafeLoader subclass
    except yaml.MarkedYAMLError as err:
        mark = err.problem_mark or err.context_mark
        where = f"line {mark.line + 1}" if mark is not None else "<yaml>"
        raise KitError(file, where, f"invalid YAML: {err.problem or err.context}") from None
    except yaml.YAMLError as err:
        raise KitError(file, "<yaml>", f"invalid YAML: {_clip(str(err))}") from None
    except (ValueError, RecursionError) as err:  # e.g. a date PyYAML cannot construct
        raise KitError(file, "<yaml>", f"invalid YAML: {_clip(str(err))}") from None
    return _KitReader(path, file, problems or ProblemSink()).read(data)


def _suggest(word: str, choices: list[str]) -> str:
    close = difflib.get_close_matches(word, choices, n=1)
    return f" (did you mean '{close[0]}'?)" if close else ""


def _kind(value: object) -> str:
    if value is None:
        return "nothing"
    if isinstance(value, bool):
        return f"{value!s} (a boolean)"
    if isinstance(value, str):
        return f"'{_clip(value)}'"
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    return _clip(repr(value))


class _KitReader:
    """Checks one kit file's data; `file` names it in every error."""

    def __init__(self, path: Path, file: str, problems: ProblemSink) -> None:
        self.problems = problems
        self.path = path
        self.folder = path.parent
        self.file = file

    def fail(self, field: str, message: str) -> KitError:
        return KitError(self.file, field, message)

    # ---- scalars and vectors ----

    def number(self, value: object, field: str) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.fail(field, f"expected a number, got {_kind(value)}")
        if not math.isfinite(value):
            raise self.fail(field, f"must be a finite number, got {value}")
        return float(value)

    def positive(self, value: object, field: str) -> float:
        number = self.number(value, field)
        if number <= 0:
            raise self.fail(field, f"must be positive, got {number:g}")
        return number

    def diameter(self, value: object, field: str) -> float:
        """A hole's or fastener's diameter in meters; refuses one written in millimetres."""
        number = self.positive(value, field)
        if number > MAX_DIAMETER:
            raise self.fail(
                field,
                f"a diameter of {number:g} m is wider than any furniture fastener "
                f"(at most {MAX_DIAMETER * 1000:g} mm): lengths are meters; if this is "
                f"millimetres, write {number / 1000:g}",
            )
        return number

    def count(self, value: object, field: str, minimum: int) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.fail(field, f"expected a whole number, got {_kind(value)}")
        if value < minimum:
            raise self.fail(field, f"must be at least {minimum}, got {value}")
        return value

    def vector(self, value: object, field: str) -> tuple[float, float, float]:
        if not isinstance(value, list) or len(value) != 3:
            raise self.fail(field, f"expected a list of 3 numbers, got {_kind(value)}")
        x, y, z = (self.number(v, f"{field}[{i}]") for i, v in enumerate(value))
        return (x, y, z)

    def mapping(self, value: object, field: str) -> dict[Any, Any]:
        if not isinstance(value, dict):
            raise self.fail(field, f"expected a mapping, got {_kind(value)}")
        for key in value:
            if not isinstance(key, str):
                raise self.fail(field, f"keys must be names, got {_kind(key)}")
        return value

    def require(self, block: dict[str, Any], key: str, field: str) -> Any:
        if key not in block:
            raise self.fail(f"{field}.{key}" if field else key, "missing field")
        return block[key]

    def only(self, block: dict[str, Any], allowed: tuple[str, ...], field: str) -> None:
        for key in block:
            if key not in allowed:
                where = f"{field}.{key}" if field else key
                raise self.fail(where, f"unknown field{_suggest(key, list(allowed))}")

    # ---- the file ----

    def read(self, data: object) -> Kit:
        if data is None:
            raise self.fail("<file>", "the kit file is empty")
        top = self.mapping(data, "<file>")
        if "parts" not in top:
            misspelt = difflib.get_close_matches("parts", list(top), n=1)
            if misspelt:
                raise self.fail(misspelt[0], "unknown field (did you mean 'parts'?)")
            raise self.fail(
                "parts", "missing field: the kit lists its part types and counts under parts:"
            )
        # A misspelt key is the likelier cause of a missing field: report it first.
        listed = top.get("parts")
        names = [k for k in listed if isinstance(k, str)] if isinstance(listed, dict) else []
        for key in top:
            if key not in TOP_FIELDS and key not in names:
                raise self.fail(key, f"unknown field{_suggest(key, [*TOP_FIELDS, *names])}")
        counts = self.part_counts(self.require(top, "parts", ""))
        fastener_counts = self.fastener_counts(self.require(top, "attach_parts", ""))
        fasteners = self.fasteners(self.require(top, "attach_diameters", ""), fastener_counts)
        if top.get("attach_kinds") is not None:
            fasteners = self.fastener_kinds(top["attach_kinds"], fasteners)
        hole_diameters = self.hole_diameters(top.get("hole_diameters"))
        parts = tuple(
            self.part(name, count, top, fasteners, hole_diameters) for name, count in counts.items()
        )
        kit = Kit(self.path, parts, fasteners, hole_diameters)
        self.check_capacity(kit)
        return kit

    def part_counts(self, value: object) -> dict[str, int]:
        block = self.mapping(value, "parts")
        if not block:
            raise self.fail("parts", "the kit has no parts")
        counts: dict[str, int] = {}
        for name, count in block.items():
            if not NAME.match(name):
                raise self.fail(
                    f"parts.{name}",
                    "a part name must be a letter or _ followed by letters, digits or _",
                )
            if name in RESERVED_NAMES:
                raise self.fail(f"parts.{name}", f"'{name}' is reserved; choose another part name")
            counts[name] = self.count(count, f"parts.{name}", 1)
            if sum(counts.values()) > MAX_PARTS:
                raise self.fail(
                    f"parts.{name}",
                    f"the kit would have {sum(counts.values()):,} parts; the limit is {MAX_PARTS:,}",
                )
        return counts

    def fastener_counts(self, value: object) -> dict[str, int]:
        block = self.mapping(value, "attach_parts")
        counts: dict[str, int] = {}
        for name, n in block.items():
            counts[name] = self.count(n, f"attach_parts.{name}", 0)
            if sum(counts.values()) > MAX_FASTENERS:
                raise self.fail(
                    f"attach_parts.{name}",
                    f"the kit would have {sum(counts.values()):,} fasteners; "
                    f"the limit is {MAX_FASTENERS:,}",
                )
        return counts

    def fasteners(self, value: object, counts: dict[str, int]) -> tuple[Fastener, ...]:
        block = self.mapping(value, "attach_diameters")
        for name in block:
            if name not in counts:
                raise self.fail(
                    f"attach_diameters.{name}",
                    f"fastener '{name}' is not listed in attach_parts{_suggest(name, list(counts))}",
                )
        fasteners = []
        for name, count in counts.items():
            if name not in block:
                raise self.fail(
                    f"attach_diameters.{name}", f"no diameter given for fastener '{name}'"
                )
            fasteners.append(
                Fastener(name, count, self.diameter(block[name], f"attach_diameters.{name}"))
            )
        return tuple(fasteners)

    def fastener_kinds(
        self, value: object, fasteners: tuple[Fastener, ...]
    ) -> tuple[Fastener, ...]:
        """`attach_kinds: {dowel: press_fit, cam_bolt: screw}`: each fastener's kind."""
        block = self.mapping(value, "attach_kinds")
        names = [f.name for f in fasteners]
        for name, kind in block.items():
            if name not in names:
                raise self.fail(
                    f"attach_kinds.{name}",
                    f"fastener '{name}' is not listed in attach_parts{_suggest(name, names)}",
                )
            if kind not in FASTENER_KINDS:
                raise self.fail(
                    f"attach_kinds.{name}",
                    f"expected one of {', '.join(FASTENER_KINDS)}, got {str(kind)[:MAX_SHOWN]!r}",
                )
        return tuple(
            Fastener(f.name, f.count, f.diameter, block.get(f.name, f.kind)) for f in fasteners
        )

    def hole_diameters(self, value: object) -> tuple[float, ...]:
        if value is None:
            return ()
        if not isinstance(value, list):
            raise self.fail("hole_diameters", f"expected a list of numbers, got {_kind(value)}")
        return tuple(self.diameter(v, f"hole_diameters[{i}]") for i, v in enumerate(value))

    def part(
        self,
        name: str,
        count: int,
        top: dict[str, Any],
        fasteners: tuple[Fastener, ...],
        hole_diameters: tuple[float, ...],
    ) -> PartType:
        if name not in top:
            raise self.fail(
                name, "part type listed in parts has no description (file, center, holes)"
            )
        block = self.mapping(top[name], name)
        self.only(block, PART_FIELDS, name)
        file_field = f"{name}.file"
        geometry_path = resolve_inside(
            self.folder, self.require(block, "file", name), self.folder, self.file, file_field
        )
        display = str(self.folder / block["file"].strip())
        shapes = load_geometry(geometry_path, display, self.folder, self.file, file_field)
        self.check_scale(shapes, file_field, geometry_path.suffix.lower() != ".xml")
        center = self.vector(self.require(block, "center", name), f"{name}.center")
        holes_value = self.require(block, "holes", name)
        if not isinstance(holes_value, list):
            raise self.fail(f"{name}.holes", f"expected a list of holes, got {_kind(holes_value)}")
        holes = tuple(
            self.hole(i, h, f"{name}.holes[{i}]", fasteners, hole_diameters)
            for i, h in enumerate(holes_value)
        )
        part = PartType(name, count, geometry_path, center, holes, shapes)
        self.check_inside(part)
        return part

    def check_scale(self, shapes: tuple[Shape, ...], field: str, mesh_file: bool) -> None:
        """Refuse geometry too large to be furniture in meters: a model in millimetres."""
        boxes = np.array([shape.bounds() for shape in shapes])
        size = float(np.max(boxes[:, 1].max(axis=0) - boxes[:, 0].min(axis=0)))
        if size > MAX_PART_SIZE:
            fix = (
                "name it from a KinBody .xml that scales it: <Data>mesh.stl 0.001</Data>"
                if mesh_file
                else "divide every length by 1000"
            )
            raise self.fail(
                field,
                f"the part's geometry is {size:g} m across: lengths are meters, and this "
                f"looks like a model in millimetres ({fix})",
            )

    def hole(
        self,
        index: int,
        value: object,
        field: str,
        fasteners: tuple[Fastener, ...],
        hole_diameters: tuple[float, ...],
    ) -> Hole:
        block = self.mapping(value, field)
        self.only(block, HOLE_FIELDS, field)
        diameter_value = self.require(block, "diameter", field)
        names = [f.name for f in fasteners]
        fastener: str | None = None
        if isinstance(diameter_value, str):
            if diameter_value not in names:
                known = ", ".join(names) if names else "none"
                raise self.fail(
                    f"{field}.diameter",
                    f"unknown fastener '{diameter_value}'{_suggest(diameter_value, names)} (the kit has: {known})",
                )
            fastener = diameter_value
            diameter = next(f.diameter for f in fasteners if f.name == fastener)
            accepts: tuple[str, ...] = (fastener,)
        else:
            diameter = self.diameter(diameter_value, f"{field}.diameter")
            if hole_diameters and not any(
                abs(diameter - d) <= DIAMETER_TOLERANCE for d in hole_diameters
            ):
                raise self.fail(
                    f"{field}.diameter", f"{diameter:g} m is not listed in hole_diameters"
                )
            accepts = tuple(
                sorted(
                    f.name for f in fasteners if abs(f.diameter - diameter) <= DIAMETER_TOLERANCE
                )
            )
            if not accepts:
                raise self.fail(
                    f"{field}.diameter",
                    f"no fastener in attach_diameters fits a {diameter:g} m hole",
                )
        position = self.vector(self.require(block, "position", field), f"{field}.position")
        direction = self.vector(self.require(block, "direction", field), f"{field}.direction")
        length = math.sqrt(sum(c * c for c in direction))
        if length < 1e-9:
            raise self.fail(f"{field}.direction", "the direction has zero length")
        unit = (direction[0] / length, direction[1] / length, direction[2] / length)
        pass_through = None
        if "pass_through" in block:
            pass_through = self.positive(block["pass_through"], f"{field}.pass_through")
        return Hole(index, position, unit, diameter, fastener, accepts, pass_through)

    # ---- whole-kit checks ----

    def check_inside(self, part: PartType) -> None:
        """Catch mistyped numbers: a centre or a hole far outside the part cannot be right.

        A hole off the geometry by more than the slack is a warning with its distance, and an
        error only when the distance is absurd for the part's size.
        """
        bounds = part.bounds()
        low, high = bounds[0] - BOUNDS_SLACK, bounds[1] + BOUNDS_SLACK
        absurd = HOLE_ABSURD_FRACTION * float(np.linalg.norm(bounds[1] - bounds[0]))

        def inside(point: tuple[float, float, float]) -> bool:
            return all(low[i] <= point[i] <= high[i] for i in range(3))

        corners = [", ".join(f"{v:g}" for v in corner) for corner in bounds]
        box = f"[{corners[0]}] .. [{corners[1]}]"
        if not inside(part.center):
            raise self.fail(f"{part.name}.center", f"lies outside the part's geometry {box}")
        for hole in part.holes:
            field = f"{part.name}.holes[{hole.index}]"
            self.check_hole_point(hole.position, f"{field}.position", "", bounds, absurd, box)
            self.check_direction(hole, bounds, f"{field}.direction", box)
            if hole.pass_through is not None:
                self.check_hole_point(
                    hole.exit_position, f"{field}.pass_through", "the exit ", bounds, absurd, box
                )

    def check_direction(self, hole: Hole, bounds: np.ndarray, field: str, box: str) -> None:
        """Warn of a direction that points out of the part: a step along it leaves the part's
        bounds while a step against it enters them (a hole's direction points into its part;
        the preplanner pairs holes whose directions are opposed, so one reversed hole leaves
        its part without a join)."""
        point, direction = np.array(hole.position), np.array(hole.direction)

        def within(q: np.ndarray) -> bool:
            return bool(np.all(q >= bounds[0]) and np.all(q <= bounds[1]))

        step = DIRECTION_PROBE
        if not within(point + step * direction) and within(point - step * direction):
            shown = ", ".join(f"{v:g}" for v in hole.direction)
            self.problems.warn(
                f"[{shown}] points out of the part's geometry {box}: a hole's direction "
                "points into its part, from the opening; kept",
                at(self.file, field),
            )

    def check_hole_point(
        self,
        point: tuple[float, float, float],
        field: str,
        what: str,
        bounds: np.ndarray,
        absurd: float,
        box: str,
    ) -> None:
        distance = float(
            np.linalg.norm(np.maximum(bounds[0] - point, 0) + np.maximum(point - bounds[1], 0))
        )
        if distance <= BOUNDS_SLACK:
            return
        message = f"{what}lies {distance * 1000:.1f} mm outside the part's geometry {box}"
        if distance > absurd:
            raise self.fail(field, f"{message}, too far for a part this size")
        self.problems.warn(f"{message}; kept", at(self.file, field))

    def check_capacity(self, kit: Kit) -> None:
        """Every fastener fills two holes; refuse kits whose holes outnumber what can fill them."""
        total = sum(len(part.holes) * part.count for part in kit.parts)
        available = sum(f.count for f in kit.fasteners)
        if total > 2 * available:
            raise self.fail(
                "attach_parts",
                f"{total} holes need at least {(total + 1) // 2} fasteners, the kit has {available}",
            )
        for fastener in kit.fasteners:
            named = sum(
                part.count
                for part in kit.parts
                for h in part.holes
                if h.accepts == (fastener.name,)
            )
            if named > 2 * fastener.count:
                raise self.fail(
                    f"attach_parts.{fastener.name}",
                    f"{named} holes take only {fastener.name}, which needs at least "
                    f"{(named + 1) // 2} of them, the kit has {fastener.count}",
                )
