"""Programs with action costs read from a static number, shared by the lowering's and the
solver's tests."""

from __future__ import annotations

_SPOTS = """
type Spot {}
type Walker { property(Spot) at; }
static relation road(Spot, Spot);
static number dist(Spot, Spot);
object a(Spot) {}
object b(Spot) {}
object c(Spot) {}
"""
_WALK = """action walk(x(Walker), from(Spot), to(Spot)) cost dist(from, to) {
  pre { x.at == from; ROAD }
  post { x.at = to; }
}
"""

# a walker from a to d: the roads a-b-c-d cost 2 + 2 + 2 by `dist`, the direct road 10;
# ROAD is replaced by the precondition a test wants (`road(from, to);` or nothing)
WALK = (
    _SPOTS
    + """object d(Spot) {}
object w(Walker) { at = a; }
init {
  road(a, b); road(b, c); road(c, d); road(a, d);
  dist(a, b) = 2; dist(b, c) = 2; dist(c, d) = 2; dist(a, d) = 10;
}
"""
    + _WALK
    + "goal there() { w.at == d; }\n"
)

# three walkers from a to c: a-b-c costs 1 + 1 each, the direct road 5; a group, so counted
WALKERS = (
    _SPOTS
    + """group walkers(Walker)[3] { at = a; }
init { road(a, b); road(b, c); road(a, c); dist(a, b) = 1; dist(b, c) = 1; dist(a, c) = 5; }
"""
    + _WALK.replace("ROAD", "road(from, to);")
    + "goal there() { forall w in walkers { w.at == c; } }\n"
)
