"""A Lack-like ABPL problem with N legs: the blueprint of Listing 2, generalised."""

from __future__ import annotations


def lack_like(n_legs: int, n_robots: int = 2) -> str:
    pairs = "\n".join(
        f"    leg[{i}].hole.attached_to == table_top.hole[{(i + 1) % n_legs}];"
        for i in range(n_legs)
    )
    return f"""// Lack-like table with {n_legs} legs (generated)
type Robot {{
  object arm {{
    property(Object) holding = None;
  }}
}}
type AttachmentSpot {{
  property(Object) attached_to = None;
}}
type TableTop {{
  group hole(AttachmentSpot)[{n_legs}]{{}}
  property(bool) upside_down = True;
}}
type Leg {{
  object hole(AttachmentSpot){{}}
}}
object table_top(TableTop){{}}
group leg(Leg)[{n_legs}]{{}}
group robot(Robot)[{n_robots}]{{}}

action pick_up_leg(robot(Robot), leg(Leg)) {{
  pre {{
    robot.arm.holding == None;
    leg.hole.attached_to == None;
  }}
  post {{
    robot.arm.holding = leg;
  }}
}}
action attach_leg_to_top(robot(Robot), leg(Leg), table_top(TableTop)) {{
  pre {{
    robot.arm.holding == leg;
    leg.hole.attached_to == None;
    table_top.hole[0].attached_to == None;
  }}
  post {{
    robot.arm.holding = None;
    table_top.hole[0].attached_to = leg.hole;
    leg.hole.attached_to = table_top.hole[0];
  }}
}}
action flip_table(robot(Robot)[2], leg(Leg)[{n_legs}], table_top(TableTop)) {{
  pre {{
{pairs}
    table_top.upside_down == True;
  }}
  post {{
    table_top.upside_down = False;
  }}
}}
goal assembly(table_top(TableTop)) {{
  table_top.upside_down == False;
}}
"""
