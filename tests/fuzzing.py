"""Seeded mutation fuzzing of the whole compile path, recipes and the kit loader (issue 14).

Each `fuzz_*` function runs N mutants and returns a `FuzzReport`; an input that raises
anything but the phase's own error type (a `KitError`/`BackendError` for kits; nothing for
programs, whose problems are diagnostics) is an internal error, the `exit 70` of the CLI.
Used by tests/unit/fuzz (a few hundred mutants) and bench/fuzz_hardening.py (the big run).
"""

from __future__ import annotations

import random
import re
import shutil
import tempfile
import traceback
from dataclasses import dataclass, field
from pathlib import Path

from abpl.conformance.case import suite_dir

ROOT = Path(__file__).resolve().parents[1]
FRONTEND = suite_dir() / "frontend"
SOLVE = suite_dir() / "solve"
LACK_DIR = ROOT / "examples" / "kits" / "lack"

TOKEN = re.compile(r'//[^\n]*|/\*.*?\*/|"[^"\n]*"|[A-Za-z_]\w*|\d+|==|!=|&&|\|\||\s+|.', re.S)
PROGRAM_WORDS = [
    "type", "object", "group", "property", "action", "goal", "pre", "post", "import",
    "bool", "Object", "True", "False", "None", "!", "&&", "||", "==", "!=", "=", ":", ";",
    ",", ".", "(", ")", "[", "]", "{", "}", "0", "1", "2", "99", "100000", "100001",
    "9" * 40, "typeT", "objectx", '"_lib/rooms.abpl"', '"/proc/self/environ"', '"x.txt"',
    "\n", " ", "\t", "\x00", "\ufeff", "é", "group g(T)[100000]{}",
    "type T { group s(T)[2]{} }", "type T {} object T {}", "pre { }", "post { }",
    "relation", "static", "init", "cost", "forall", "exists", "in", "#", "[#0]", "[#9]",
    "relation r(T);", "static relation r(T, T);", "init { }", "cost 5", "forall x(T) {",
    "exists x(T) {", "forall x in g {", "r(t, t)", "t.r(t)",
]  # fmt: skip
YAML_WORDS = [
    "0", "1", "-1", "4", "1000000000", "9" * 40, "1e-3", "6e-3", "0.006", ".nan", ".inf",
    "1e400", "-0.0", "true", "null", "~", "''", '"x"', "{", "}", "[", "]", ":", ",", "-",
    "&a", "*a", "!!python/object:os.system", "!!binary", "parts", "attach_parts",
    "hole_diameters", "attach_diameters", "leg", "table_top", "double_screw", "file",
    "center", "holes", "diameter", "position", "direction", "pass_through", "leg.xml",
    "table_top.xml", "../leg.xml", "/etc/passwd", "lack.yaml", "x.stl", "\n", "  ", "\t",
    "#", "? ", "|", ">", "%YAML 1.1\n", "---\n", "...\n", "type", "robot",
]  # fmt: skip
XML_WORDS = [
    "<", ">", "/", '"', "=", "Body", "Geom", "Extents", "Translation", "RotationAxis",
    "Quat", "RotationMat", 'type="box"', 'type="cylinder"', 'type="trimesh"', "Radius",
    "Height", "Data", "0", "-1", "nan", "1e9", "0.025", "<!DOCTYPE x [<!ENTITY a 'b'>]>",
    "&a;", "KinBody", 'file="x.xml"',
]  # fmt: skip
YAML_TOKEN = re.compile(r"#[^\n]*|[A-Za-z_][\w.]*|[-+]?\d[\w.+-]*|\s+|.", re.S)
XML_TOKEN = re.compile(r"<[^<>]*>|[^<>\s]+|\s+", re.S)


@dataclass
class FuzzReport:
    runs: int = 0
    accepted: int = 0  # mutants that passed the phase (checked clean, loaded, ...)
    deeper: int = 0  # mutants that went on to the next phase (compiled, preplanned)
    crashes: list[tuple[str, str, str]] = field(default_factory=list)  # label, error, input

    def crash(self, label: str, err: BaseException, text: str) -> None:
        tb = "".join(traceback.format_exception(type(err), err, err.__traceback__)[-3:])
        self.crashes.append((label, f"{type(err).__name__}: {err}\n{tb}", text[:4000]))

    def summary(self, what: str) -> str:
        return (
            f"{what}: {self.runs} mutants, {self.accepted} accepted, {self.deeper} went "
            f"further, {len(self.crashes)} internal errors"
        )


def mutate(text: str, rng: random.Random, words: list[str], token: re.Pattern) -> str:
    """One random damage: a truncation, or 1-4 token deletions, copies, swaps or insertions."""
    tokens = token.findall(text)
    kind = rng.randrange(8)
    if kind == 0:
        return text[: rng.randrange(len(text) + 1)]
    if kind == 1:
        return "".join(tokens[: rng.randrange(len(tokens) + 1)])
    for _ in range(rng.randint(1, 4)):
        if not tokens:
            break
        i = rng.randrange(len(tokens))
        if kind == 2:
            del tokens[i]
        elif kind == 3:
            tokens.insert(i, tokens[i])
        elif kind == 4:
            j = rng.randrange(len(tokens))
            tokens[i], tokens[j] = tokens[j], tokens[i]
        elif kind == 5:
            tokens[i] = rng.choice(words)
        elif kind == 6:
            tokens.insert(i, rng.choice(words))
        else:
            tokens.insert(i, _random_character(rng))
    return "".join(tokens)


def _random_character(rng: random.Random) -> str:
    """Printable ASCII, a control character, or something from the rest of the BMP's start."""
    return chr(
        rng.choice([rng.randrange(0x20, 0x7F), rng.randrange(0, 0x20), rng.randrange(0x80, 0x3000)])
    )


def program_seeds() -> list[tuple[str, str, Path]]:
    seeds = []
    for folder in (FRONTEND, SOLVE, ROOT / "examples" / "abpl"):
        for path in sorted(folder.rglob("*.abpl")):
            text = path.read_text(encoding="utf-8")
            if folder != FRONTEND or path.name.startswith("ok_"):
                seeds.append((path.stem, text, path.parent))
    return seeds


# ---- programs: check, fmt, lower (every option), write PDDL; recipes ----


def fuzz_programs(
    count: int, seed: int, recipes_per_model: int = 2
) -> tuple[FuzzReport, FuzzReport]:
    """(programs, recipes): each mutant is checked and formatted; one that checks clean is
    lowered (symmetry and splitting on, or the positive-STRIPS variant) and written as PDDL,
    and random recipes over its actions and objects are checked against it."""
    from abpl.api import check_text, parse
    from abpl.fmt import format_program
    from abpl.lower import LowerOptions, lower_model
    from abpl.lower.pddl import write_pddl

    rng = random.Random(seed)
    seeds = program_seeds()
    words = sorted(
        {t for _, s, _ in seeds for t in TOKEN.findall(s) if not t.isspace() and len(t) < 40}
        | set(PROGRAM_WORDS)
    )
    programs, recipes = FuzzReport(), FuzzReport()
    options = [
        LowerOptions(),
        LowerOptions(symmetry=False, split=False),
        LowerOptions(positive=True),
    ]
    for n in range(count):
        name, text, base = seeds[n % len(seeds)]
        text = mutate(text, rng, words, TOKEN) if n >= len(seeds) else text
        label = f"{name}#{n}"
        programs.runs += 1
        try:
            result = check_text(text, "fuzz.abpl", base)
            program, _ = parse(text, "fuzz.abpl")
            if program is not None:
                format_program(program, text)
            if not result.ok:
                continue
            programs.accepted += 1
            lowered = lower_model(result.model, result.sink, options[n % len(options)])
            if lowered is not None and not result.sink.has_errors:
                write_pddl(lowered)
                programs.deeper += 1
        except Exception as err:  # noqa: BLE001 - an internal error: record and go on
            programs.crash(label, err, text)
            continue
        for k in range(recipes_per_model):
            recipe = random_recipe(result.model, rng)
            recipes.runs += 1
            try:
                if _check_recipe(result.model, recipe):
                    recipes.accepted += 1
            except Exception as err:  # noqa: BLE001
                recipes.crash(f"{label}/recipe{k}", err, text + "\n--- recipe ---\n" + recipe)
    return programs, recipes


def random_recipe(model, rng: random.Random) -> str:
    """A few `step action(args);` lines over the model's names, then a token mutation."""
    actions = sorted(model.actions) or ["go"]
    paths = sorted(model.by_path)[:200] or ["x"]
    lines = []
    for _ in range(rng.randint(0, 5)):
        action = rng.choice(actions)
        info = model.actions.get(action)
        arity = len(getattr(info, "params", ())) if info is not None else 1
        arity = max(0, arity + rng.choice([0, 0, 0, -1, 1]))
        args = ", ".join(rng.choice(paths) for _ in range(arity))
        where = ""
        if rng.random() < 0.2:
            where = f" where {rng.choice(paths)} = {rng.choice(paths)}"
        lines.append(f"step {action}({args}){where};")
    text = "\n".join(lines) + "\n"
    if rng.random() < 0.5:
        text = mutate(
            text, rng, [*actions, *paths[:20], "step", "where", ",", "(", ")", ";"], TOKEN
        )
    return text


def _check_recipe(model, text: str) -> bool:
    from abpl.diagnostics import DiagnosticSink
    from abpl.lift.reading import check_recipe

    sink = DiagnosticSink()
    ok = check_recipe(model, text, "fuzz.recipe", sink)
    if any(d.code == "E9999" for d in sink.diagnostics):
        raise AssertionError("E9999 reported for a recipe")
    return ok


# ---- kits: load, then preplan ----


def fuzz_kits(count: int, seed: int) -> FuzzReport:
    """Mutants of the Lack kit (its YAML, sometimes a geometry file) through `load_kit`;
    a kit that loads goes through the preplanner."""
    from ikeabot.kit import load_kit
    from ikeabot.preplan import preplan
    from ikeabot.problems import BackendError

    rng = random.Random(seed)
    report = FuzzReport()
    kit_text = (LACK_DIR / "lack.yaml").read_text(encoding="utf-8")
    xml_text = (LACK_DIR / "leg.xml").read_text(encoding="utf-8")
    yaml_words = sorted({*YAML_WORDS, *(t for t in YAML_TOKEN.findall(kit_text) if t.strip())})
    with tempfile.TemporaryDirectory(prefix="abpl-kit-fuzz-") as scratch:
        folder = Path(scratch) / "kit"
        shutil.copytree(LACK_DIR, folder)
        for n in range(count):
            text = mutate(kit_text, rng, yaml_words, YAML_TOKEN)
            xml = xml_text
            if rng.random() < 0.2:
                text, xml = kit_text, mutate(xml_text, rng, XML_WORDS, XML_TOKEN)
            (folder / "lack.yaml").write_text(text, encoding="utf-8", errors="surrogatepass")
            (folder / "leg.xml").write_text(xml, encoding="utf-8", errors="surrogatepass")
            report.runs += 1
            try:
                kit = load_kit(folder / "lack.yaml")
                report.accepted += 1
                preplan(kit)
                report.deeper += 1
            except BackendError:
                continue
            except Exception as err:  # noqa: BLE001 - an internal error: record and go on
                report.crash(f"kit#{n}", err, text if xml == xml_text else xml)
    return report
