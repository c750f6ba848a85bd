"""IPC gripper problems as ABPL, generated from the IPC problem files (../shared/ipc/gripper).

The IPC domain has rooms, balls, grippers and one robot (`at-robby`). We read the problem's
objects, initial state and goal, and write the ABPL program of examples/abpl/gripper.abpl:
the grippers are a group of the robot, and balls that start in the same room and must end
in the same room form one group whose goal names its members symbolically (`ball[i]`), so
the group is a set of interchangeable members, as the IPC balls are.

    .venv/bin/python bench/ipc_gripper.py ../shared/ipc/gripper/prob07.pddl > prob07.abpl
"""

from __future__ import annotations

import re
import sys
from dataclasses import dataclass
from pathlib import Path


class GripperFormatError(ValueError):
    """The problem file is not an IPC gripper problem this generator reads."""


@dataclass(frozen=True)
class GripperProblem:
    name: str
    rooms: tuple[str, ...]
    grippers: tuple[str, ...]
    robby: str  # the robot's initial room
    balls: dict[str, tuple[str, str]]  # ball -> (initial room, goal room)


def _sexp(text: str):
    tokens = re.findall(r"\(|\)|[^\s()]+", re.sub(r";[^\n]*", "", text.lower()))
    stack: list[list] = [[]]
    for tok in tokens:
        if tok == "(":
            stack.append([])
        elif tok == ")":
            if len(stack) < 2:
                raise GripperFormatError("unbalanced parentheses")
            done = stack.pop()
            stack[-1].append(done)
        else:
            stack[-1].append(tok)
    if len(stack) != 1 or len(stack[0]) != 1:
        raise GripperFormatError("not one s-expression")
    return stack[0][0]


def read_problem(text: str) -> GripperProblem:
    tree = _sexp(text)
    if not tree or tree[0] != "define":
        raise GripperFormatError("not a PDDL problem")
    fields = {f[0]: f[1:] for f in tree[1:] if isinstance(f, list) and f}
    name = fields.get("problem", ["gripper"])[0]
    init = [f for f in fields.get(":init", []) if isinstance(f, list)]
    goal = fields.get(":goal", [[]])[0]
    goal = goal[1:] if goal and goal[0] == "and" else [goal]
    unary = {p: sorted(f[1] for f in init if f[0] == p and len(f) == 2) for p in ("room", "ball")}
    grippers = sorted(f[1] for f in init if f[0] == "gripper")
    robby = [f[1] for f in init if f[0] == "at-robby"]
    start = {f[1]: f[2] for f in init if f[0] == "at" and len(f) == 3}
    end = {f[1]: f[2] for f in goal if f and f[0] == "at" and len(f) == 3}
    if len(robby) != 1 or not unary["room"] or not grippers:
        raise GripperFormatError("needs rooms, grippers and one `at-robby`")
    if any(f[0] == "carry" for f in init) or any(
        g not in {f[1] for f in init if f[0] == "free"} for g in grippers
    ):
        raise GripperFormatError("grippers must start free")
    balls = {}
    for b in unary["ball"]:
        if b not in start or b not in end:
            raise GripperFormatError(f"ball {b} needs an initial and a goal room")
        balls[b] = (start[b], end[b])
    return GripperProblem(name, tuple(unary["room"]), tuple(grippers), robby[0], balls)


def gripper_abpl(p: GripperProblem) -> str:
    classes: dict[tuple[str, str], int] = {}
    for where in p.balls.values():
        classes[where] = classes.get(where, 0) + 1
    groups, goals = [], []
    for i, ((start, end), n) in enumerate(sorted(classes.items())):
        g = "ball" if len(classes) == 1 else f"ball{i}"
        groups.append(f"group {g}(Ball)[{n}]{{ at = {start}; }}")
        goals += [f"  {g}[{k}].at == {end};" for k in range(n)]
    rooms = "\n".join(f"object {r}(Room){{}}" for r in p.rooms)
    return f"""// IPC gripper {p.name}, generated from the IPC problem file by bench/ipc_gripper.py
type Room {{}}
type Ball {{
  property(Room) at = None;
}}
type Gripper {{
  property(Ball) carrying = None;
}}
type Robot {{
  property(Room) at = None;
  group gripper(Gripper)[{len(p.grippers)}]{{}}
}}
{rooms}
object robby(Robot){{ at = {p.robby}; }}
{chr(10).join(groups)}

action move(from(Room), to(Room)) {{
  pre {{ robby.at == from; }}
  post {{ robby.at = to; }}
}}
action pick(b(Ball), room(Room), g(Gripper)) {{
  pre {{
    b.at == room;
    robby.at == room;
    g.carrying == None;
  }}
  post {{
    g.carrying = b;
    b.at = None;
  }}
}}
action drop(b(Ball), room(Room), g(Gripper)) {{
  pre {{
    g.carrying == b;
    robby.at == room;
  }}
  post {{
    g.carrying = None;
    b.at = room;
  }}
}}
goal delivered() {{
{chr(10).join(goals)}
}}
"""


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print("usage: ipc_gripper.py PROBLEM.pddl", file=sys.stderr)
        return 2
    try:
        sys.stdout.write(gripper_abpl(read_problem(Path(argv[0]).read_text(encoding="utf-8"))))
    except (OSError, GripperFormatError) as err:
        print(f"error: {argv[0]}: {err}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
