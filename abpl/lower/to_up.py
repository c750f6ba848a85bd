"""The IR as a unified-planning `Problem` (imports only UP's model, not its engines)."""

from __future__ import annotations

from dataclasses import dataclass

from unified_planning.environment import get_environment
from unified_planning.model import Fluent, InstantaneousAction, Object, Problem
from unified_planning.model.metrics import MinimizeActionCosts, MinimizeSequentialPlanLength

from abpl.lower.ir import Atom, CostTerm, Eq, Lit, Task


@dataclass
class UpProblem:
    problem: Problem
    actions: dict[str, InstantaneousAction]
    objects: dict[str, Object]


def to_up(task: Task, optimal_metric: bool = False) -> UpProblem:
    env = get_environment()
    em, tm = env.expression_manager, env.type_manager
    And, Not, Equals = em.And, em.Not, em.Equals
    problem = Problem(task.name)
    types: dict = {}
    # PDDL keeps types apart from other names (`hand - hand`); UP wants every name unique,
    # and a type never appears in a plan, so a type that shares a name gets a suffix here
    symbols = set(task.objects) | set(task.predicates) | set(task.functions)
    symbols |= {s.name for s in task.schemas}

    def utype(name: str):
        if name not in types:
            parent = task.types[name]
            up_name = f"{name}_type" if name in symbols else name
            types[name] = tm.UserType(up_name, utype(parent) if parent else None)
        return types[name]

    for name in task.types:
        utype(name)
    fluents = {}
    for pred, arg_types in task.predicates.items():
        f = Fluent(pred, tm.BoolType(), **{f"x{i}": utype(t) for i, t in enumerate(arg_types)})
        fluents[pred] = f
        problem.add_fluent(f, default_initial_value=False)
    # static numbers read by costs; a tuple without a value is never bound (costs.py guards
    # it), so the default 0 is never read
    functions = {}
    for func, arg_types in task.functions.items():
        f = Fluent(func, tm.IntType(), **{f"x{i}": utype(t) for i, t in enumerate(arg_types)})
        functions[func] = f
        problem.add_fluent(f, default_initial_value=em.Int(0))
    objects = {}
    for name, t in task.objects.items():
        objects[name] = Object(name, utype(t))
    _add_objects(problem, list(objects.values()))

    actions, costs = {}, {}
    for s in task.schemas:
        act = InstantaneousAction(s.name, **{v[1:]: utype(t) for v, t in s.params})
        bound = {v: act.parameter(v[1:]) for v, _ in s.params}

        def arg(a: str, bound=bound):
            return bound[a] if a.startswith("?") else objects[a]

        def expr(lit: Lit):
            atom = lit.atom
            e = (
                Equals(arg(atom.left), arg(atom.right))
                if isinstance(atom, Eq)
                else fluents[atom.pred](*[arg(x) for x in atom.args])
            )
            return e if lit.positive else Not(e)

        if s.pre:
            act.add_precondition(
                And(*[expr(lit) for lit in s.pre]) if len(s.pre) > 1 else expr(s.pre[0])
            )
        for atom in s.delete:
            act.add_effect(fluents[atom.pred](*[arg(x) for x in atom.args]), False)
        for atom in s.add:
            act.add_effect(fluents[atom.pred](*[arg(x) for x in atom.args]), True)
        problem.add_action(act)
        actions[s.name] = act
        costs[s.name] = (
            functions[s.cost.func](*[arg(x) for x in s.cost.args])
            if isinstance(s.cost, CostTerm)
            else em.Int(s.cost)
        )

    for atom in sorted(task.init, key=str):
        problem.set_initial_value(_ground(fluents, objects, atom), True)
    for atom, value in sorted(task.numbers.items(), key=lambda item: str(item[0])):
        problem.set_initial_value(_ground(functions, objects, atom), em.Int(value))
    for lit in task.goal:
        g = (
            em.Equals(objects[lit.atom.left], objects[lit.atom.right])
            if isinstance(lit.atom, Eq)
            else _ground(fluents, objects, lit.atom)
        )
        problem.add_goal(g if lit.positive else em.Not(g))
    if task.uses_costs:
        problem.add_quality_metric(
            MinimizeActionCosts(
                {actions[name]: cost for name, cost in costs.items()}, default=em.Int(1)
            )
        )
    elif optimal_metric:
        problem.add_quality_metric(MinimizeSequentialPlanLength())
    return UpProblem(problem, actions, objects)


def _add_objects(problem: Problem, objects: list[Object]) -> None:
    """`problem.add_objects(objects)` in linear time.

    UP's `add_object` compares each new name with every object already added, which is
    quadratic in the object count (20 s of a 10,000-member group's compile). The names come
    from a `NameTable`, unique across kinds; the check is repeated here with a set.
    """
    taken = {f.name for f in problem.fluents} | {a.name for a in problem.actions}
    names = {o.name for o in objects}
    if len(names) != len(objects) or names & taken or not hasattr(problem, "_objects"):
        problem.add_objects(objects)  # UP reports the clash (or its private layout changed)
        return
    problem._objects.extend(objects)
    for t in {o.type for o in objects}:
        problem._add_user_type(t)


def _ground(fluents, objects, atom: Atom):
    return fluents[atom.pred](*[objects[a] for a in atom.args])
