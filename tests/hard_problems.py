"""Problems that keep a planner busy, for tests of deadlines and signals."""

from __future__ import annotations


def gripper(balls: int) -> str:
    """IPC gripper with every ball declared on its own (no group: neither symmetry breaking
    nor counting makes it easy), so that an optimal search takes a long time."""
    names = [f"b{i}" for i in range(balls)]
    return (
        "type Room {}\ntype Ball { property(Room) at = None; }\n"
        "type Gripper { property(Ball) carrying = None; }\n"
        "object rooma(Room){}\nobject roomb(Room){}\n"
        "object robby { property(Room) at = rooma; }\n"
        "object left(Gripper){}\nobject right(Gripper){}\n"
        + "".join(f"object {n}(Ball){{ at = rooma; }}\n" for n in names)
        + "action move(from(Room), to(Room)) { pre { robby.at == from; } post { robby.at = to; } }\n"
        "action pick(b(Ball), room(Room), g(Gripper)) {\n"
        "  pre { b.at == room; robby.at == room; g.carrying == None; }\n"
        "  post { g.carrying = b; b.at = None; }\n}\n"
        "action drop(b(Ball), room(Room), g(Gripper)) {\n"
        "  pre { g.carrying == b; robby.at == room; }\n"
        "  post { g.carrying = None; b.at = room; }\n}\n"
        "goal all_in_b() { " + " ".join(f"{n}.at == roomb;" for n in names) + " }\n"
    )
