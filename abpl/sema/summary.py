"""What the checker inferred about a program, for `abpl check --explain`: which relations
and properties are static (declared or inferred), the actions' costs, and the group members
that left their interchangeable class because the program names them."""

from __future__ import annotations

from abpl.sema.model import Model, PropertyInfo, PropValue, RelValue


def static_properties(model: Model) -> list[tuple[PropertyInfo, bool]]:
    """Every property no action assigns, with whether it was declared `static`."""
    assigned = {
        id(e.target.prop)
        for a in model.actions.values()
        for e in a.post
        if isinstance(e.target, PropValue)
    }
    out = []
    for t in model.types.values():
        for m in t.members.values():
            if isinstance(m, PropertyInfo) and (m.static or id(m) not in assigned):
                out.append((m, m.static))
    return out


def summary(model: Model) -> list[str]:
    changed = {
        id(e.target.rel)
        for a in model.actions.values()
        for e in a.post
        if isinstance(e.target, RelValue)
    }
    notes: list[str] = []
    for rel in model.static_relations():
        how = "declared static" if rel.static else "static: no action changes it"
        notes.append(f"relation `{rel.label}`: {how}")
    for rel in model.relations.values():
        if id(rel) in changed:
            notes.append(f"relation `{rel.label}`: changed by actions")
    for prop, declared in static_properties(model):
        how = "declared static" if declared else "static: no action changes it"
        notes.append(f"property `{prop.owner.name}.{prop.name}`: {how}")
    for a in model.actions.values():
        if a.cost_number is not None:
            num, params = a.cost_number
            notes.append(f"action `{a.name}` costs {num.name}({', '.join(params)})")
        elif a.cost != 1:
            notes.append(f"action `{a.name}` costs {a.cost}")
    if model.distinguished:
        shown = ", ".join(sorted(model.distinguished)[:6])
        more = f" ({len(model.distinguished)} in all)" if len(model.distinguished) > 6 else ""
        notes.append(f"named group members, not interchangeable: {shown}{more}")
    return notes
