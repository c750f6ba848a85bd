"""Property: on random small ABPL programs with groups, the counting lowering, symmetry
breaking alone and neither agree on the optimal plan length (or on unsolvability), and every
lifted plan replays in the interpreter (the pipeline raises ReplayMismatch otherwise)."""

from __future__ import annotations

from dataclasses import dataclass

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from abpl.lower import LowerOptions
from abpl.pipeline import solve_text

ACTIONS = {
    "move": """action move(from(Room), to(Room)) {
  pre { bot.at == from; }
  post { bot.at = to; }
}""",
    "pick": """action pick(t(Token), r(Room), h(Hand)) {
  pre { t.at == r; bot.at == r; h.holding == None; }
  post { h.holding = t; t.at = None; }
}""",
    "drop": """action drop(t(Token), r(Room), h(Hand)) {
  pre { h.holding == t; bot.at == r; }
  post { h.holding = None; t.at = r; }
}""",
    "polish": """action polish(t(Token), r(Room)) {
  pre { t.at == r; bot.at == r; t.done == False; }
  post { t.done = True; }
}""",
    "polish_held": """action polish_held(t(Token), h(Hand)) {
  pre { h.holding == t; }
  post { t.done = True; }
}""",
    "kick": """action kick(t(Token), from(Room), to(Room)) {
  pre { t.at == from; t.done == True; bot.at == to; }
  post { t.at = to; }
}""",
    "pair": """action pair(a(Token), b(Token)) {
  pre { a.done == True; b.done == False; a.at == b.at; }
  post { b.done = True; }
}""",
    "stamp": """action stamp(t(Token)) {
  pre { t.done == True; bot.stamped == False; }
  post { bot.stamped = True; }
}""",
}


@dataclass(frozen=True)
class Program:
    rooms: int
    tokens: int
    hands: int
    start: tuple[int, ...]  # each token's initial room
    actions: tuple[str, ...]
    goal_room: int | None
    goal_done: bool
    goal_count: int  # how many tokens the goal names (symbolically)
    stamped: bool

    def text(self) -> str:
        rooms = "\n".join(f"object r{i}(Room){{}}" for i in range(self.rooms))
        # one group per distinct start room keeps a group's members interchangeable; a group
        # of mixed starts is legal too (and then not counted)
        groups = f"group tok(Token)[{self.tokens}]{{ at = r{self.start[0]}; }}"
        if len(set(self.start)) > 1:
            groups = f"group tok(Token)[{self.tokens}]{{}}\n" + "\n".join(
                f"object spare{i}(Token){{ at = r{r}; }}" for i, r in enumerate(self.start[1:])
            )
        goal = []
        for k in range(self.goal_count):
            if self.goal_room is not None:
                goal.append(f"tok[{k}].at == r{self.goal_room};")
            if self.goal_done:
                goal.append(f"tok[{k}].done == True;")
        if self.stamped:
            goal.append("bot.stamped == True;")
        body = "\n".join(ACTIONS[a] for a in self.actions)
        return f"""type Room {{}}
type Token {{
  property(Room) at = None;
  property(bool) done = False;
}}
type Hand {{ property(Token) holding = None; }}
type Robot {{
  property(Room) at = None;
  property(bool) stamped = False;
}}
{rooms}
object bot(Robot){{ at = r0; }}
group hand(Hand)[{self.hands}]{{}}
{groups}
{body}
goal g() {{
  {" ".join(goal) or "bot.at == r0;"}
}}
"""


@st.composite
def programs(draw) -> Program:
    rooms = draw(st.integers(2, 3))
    tokens = draw(st.integers(2, 4))
    mixed = draw(st.booleans()) and draw(st.booleans())
    start = tuple(
        draw(st.integers(0, rooms - 1)) if mixed else 0 for _ in range(draw(st.integers(1, 2)))
    )
    optional = draw(st.sets(st.sampled_from(sorted(set(ACTIONS) - {"move"})), min_size=1))
    actions = ("move", *sorted(optional))
    goal_room = draw(st.one_of(st.none(), st.integers(0, rooms - 1)))
    return Program(
        rooms=rooms,
        tokens=tokens,
        hands=draw(st.integers(1, 2)),
        start=start,
        actions=actions,
        goal_room=goal_room,
        goal_done=draw(st.booleans()),
        goal_count=draw(st.integers(1, tokens)),
        stamped=draw(st.booleans()) and "stamp" in actions,
    )


MODES = {
    "counting": LowerOptions(),
    "no-counting": LowerOptions(counting=False),
    "no-symmetry": LowerOptions(counting=False, symmetry=False),
}


@pytest.mark.slow
@settings(
    max_examples=25,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    derandomize=True,
)
@given(programs())
def test_counting_keeps_the_optimal_length(program: Program) -> None:
    text = program.text()
    outcomes = {}
    for mode, options in MODES.items():
        sol = solve_text(text, "random.abpl", optimal=True, timeout=60, options=options)
        assert sol.status in ("solved-optimally", "unsolvable"), (mode, sol.status, text)
        if sol.status == "solved-optimally":
            assert sol.replayed, (mode, text)
        outcomes[mode] = (sol.status, len(sol.steps))
    assert len(set(outcomes.values())) == 1, (outcomes, text)


def test_the_generator_makes_countable_and_uncountable_programs() -> None:
    """The property above is about the counting lowering only if some programs are counted."""
    from abpl.api import check_text
    from abpl.lower import lower_model

    counted = ruled_out = 0
    for program in (
        Program(2, 3, 1, (0,), ("move", "pick", "drop"), 1, False, 3, False),
        Program(2, 3, 1, (0,), ("move", "pair", "polish"), None, True, 3, False),
    ):
        checked = check_text(program.text(), "random.abpl")
        assert checked.ok, [str(d) for d in checked.diagnostics]
        low = lower_model(checked.model, checked.sink)
        counted += "tok" in low.counted_groups()
        ruled_out += "tok" in low.counting.ruled_out
    assert counted == 1 and ruled_out == 1
