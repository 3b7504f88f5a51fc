"""The solve context: a solver is a function of its problem and its context, and no derivation sees
another's state."""
import random
import threading

import pytest
import sympy

from kinsolve.kinematics.velocity import outward_link, rates_of
from kinsolve.io.problems import load_problem
from kinsolve.model.problem import Wrench
from kinsolve.solvers.context import context_for
from kinsolve.solvers.registry import make_problem, solve, solver
from kinsolve.symbolic.context import SolveContext
from kinsolve.symbolic.intermediates import intermediates_in
from kinsolve.symbolic.simplify import compact
from tests.conftest import ROOT, robot_from

R = sympy.Rational
DEG = sympy.pi / 180


def generic_rows(seed: int, joints: int = 6):
    """A measured arm (every twist a generic angle, lengths with four decimals) with one fixed row."""
    rng = random.Random(seed)
    kinds = ["revolute"] * joints
    kinds.insert(rng.randrange(1, joints), "fixed")
    return [(joint, 0 if joint == "revolute" else R(rng.randint(-40000, 40000), 1000) * DEG,
             R(rng.randint(-9999, 9999), 10000), R(rng.randint(-9999, 9999), 10000),
             R(rng.randint(-179000, 179000), 1000) * DEG) for joint in kinds]


def printed(derivation) -> list[str]:
    """Everything a derivation prints, exactly: every step's and result's expression, its numbers,
    the definitions of its intermediates, its notes."""
    out = [f"{s.name} {sympy.srepr(s.expression)} {s.value!r}" for s in derivation.computed()]
    out += [f"{u.symbol} = {sympy.srepr(u.definition)} {u.value!r}" for u in derivation.intermediates]
    return out + [repr(derivation.notes), repr(derivation.failures)]


def problems():
    robot = robot_from(generic_rows(3), "modified")
    config = tuple((q, R(i + 1, 7)) for i, q in enumerate(robot.joint_variables))
    wrench = Wrench(robot.n, sympy.ImmutableMatrix([1, -2, R(1, 2)]), sympy.ImmutableMatrix([R(3, 10), 0, -1]))
    return [make_problem("t", "t.yaml", robot, "jacobian", frame=0, configuration=config),
            make_problem("t", "t.yaml", robot, "statics", wrench=wrench, configuration=config),
            load_problem(ROOT / "problems/p02.yaml")]


@pytest.mark.parametrize("problem", problems(), ids=["generic jacobian", "generic statics", "sheet 03 P02"])
def test_a_solver_called_with_a_context_gives_the_registrys_derivation(problem):
    by_registry = solve(problem)
    direct = solver(problem.task)(problem, context_for(problem, seconds=20.0))
    assert printed(direct) == printed(by_registry)
    again = solver(problem.task)(problem, context_for(problem, seconds=20.0))
    assert printed(again) == printed(by_registry)                              # and again: nothing kept


def test_without_a_context_a_solver_names_nothing():
    robot = robot_from(generic_rows(5, joints=4), "standard")           # five rows: the registry names parts
    problem = make_problem("t", "t.yaml", robot, "jacobian", frame=0,
                           configuration=tuple((q, R(i + 2, 9)) for i, q in enumerate(robot.joint_variables)))
    plain, named = solver("jacobian")(problem), solve(problem)
    assert named.intermediates and not plain.intermediates
    for a, b in zip(plain.quantity("J").value, named.quantity("J").value):
        assert a == pytest.approx(b, abs=1e-9)


def test_two_derivations_interleaved_in_one_thread_see_nothing_of_each_other():
    """Link by link, two arms' propagations alternate in one thread, each in its own context: each
    gets the forms and the intermediates u1, u2, ... it gets alone."""
    arms = [robot_from(generic_rows(seed), convention) for seed, convention in ((1, "standard"), (2, "modified"))]

    def propagation(robot, context):
        omega = v = sympy.ImmutableMatrix.zeros(3, 1)
        rates = rates_of(robot)
        for link in robot.links:
            out = outward_link(robot, link, omega, v, rates.get(link.q, 0), robot.joint_rates, context=context)
            omega, v = out.omega.value, out.v.value
            yield [*omega, *v]

    def context():
        return SolveContext.new(20.0, polynomial=True, names=True)

    alone = [list(propagation(robot, context())) for robot in arms]
    steps = [propagation(robot, context()) for robot in arms]
    together = [[], []]
    for pair in zip(*steps):                        # the two arms' links in turn
        for k, entries in enumerate(pair):
            together[k].append(entries)
    for a, b in zip(alone, together):
        assert [sympy.srepr(e) for link in a for e in link] == [sympy.srepr(e) for link in b for e in link]
        us = intermediates_in([e for link in b for e in link])
        assert us and [u.number for u in us] == list(range(1, len(us) + 1))
        assert [sympy.srepr(u.definition) for u in us] == [sympy.srepr(u.definition)
                                                           for u in intermediates_in([e for link in a for e in link])]


def test_two_derivations_in_two_threads_see_nothing_of_each_other():
    """Two arms' derivations run side by side in two threads, each in its own context, the threads
    started together and each one's links alternating with the other's: each derivation is the one
    it is alone (the same forms, the same intermediates u1, u2, ... with the same definitions)."""
    arms = [robot_from(generic_rows(seed, joints=5), convention) for seed, convention in ((6, "standard"),
                                                                                         (7, "modified"))]
    problems = [make_problem("t", "t.yaml", robot, "velocity", frame=0,
                             configuration=tuple((q, R(i + 1, 5)) for i, q in enumerate(robot.joint_variables)))
                for robot in arms]
    alone = [printed(solver("velocity")(p, context_for(p))) for p in problems]
    start, results = threading.Barrier(2), [None, None]

    def derive(k):
        start.wait()
        results[k] = printed(solver("velocity")(problems[k], context_for(problems[k])))

    threads = [threading.Thread(target=derive, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == alone
    assert all(any(line.startswith("u1 = ") for line in r) for r in results)      # both named parts


def test_an_over_budget_context_marks_only_its_own_derivation():
    t2, t3 = sympy.symbols("theta2 theta3")
    e = sympy.sin(t2) * sympy.cos(t3) + sympy.cos(t2) * sympy.sin(t3)
    hurried, calm = SolveContext.new(1e-6), SolveContext.new(20.0)
    assert compact(e, context=calm) == sympy.sin(t2 + t3)
    assert compact(e, context=hurried) == e
    assert compact(e + 1, context=calm) == sympy.sin(t2 + t3) + 1
    assert len(hurried.budget.fallbacks) == 1 and not calm.budget.fallbacks


def test_a_ring_survives_simplifications_interrupted_anywhere():
    """Simplifications that run out of time stop wherever they are; the derivation's ring, which
    outlives them, still gives every expression its canonical form."""
    t = sympy.symbols("theta1:5")
    a, b = sympy.symbols("a b")
    rng = random.Random(4)
    angles = [t[0], t[1], t[2], t[3], t[0] + t[1], t[1] + t[2] + t[3], 2 * t[2]]
    pieces = [sympy.sin(x) for x in angles] + [sympy.cos(x) for x in angles] + [a, b, sympy.sqrt(2), sympy.sqrt(3)]
    exprs = [sympy.Add(*(sympy.Mul(*rng.sample(pieces, 3)) for _ in range(5))) ** 2 for _ in range(40)]
    hurried = SolveContext.new(2e-4)
    for e in exprs:
        compact(e, context=hurried)
    assert hurried.budget.fallbacks                       # some did run out, somewhere inside
    fresh = SolveContext.new()
    for e in exprs:
        assert hurried.ring.terms(hurried.ring.lift(e)) == fresh.ring.terms(fresh.ring.lift(e))
    for e in exprs[:5]:
        assert compact(e, context=hurried) == compact(e) or e in hurried.budget.fallbacks


def test_a_derivation_is_finished_once():
    """The registry finishes what any task's solver returns (a plug-in's solver need not): a built-in
    solver's derivation, finished already, keeps its one note on what ran out of time."""
    from kinsolve.solvers.context import finished
    from kinsolve.derivation import NoteCode
    problem = load_problem(ROOT / "problems/p02.yaml")
    context = context_for(problem, seconds=1e-6)
    derivation = solver(problem.task)(problem, context)
    assert context.budget.fallbacks
    again = finished(derivation, context)
    assert [n.code for n in again.notes].count(NoteCode.NOT_SIMPLIFIED) == 1
    assert again == derivation
