r"""The inverse task: joint rates from a wanted Cartesian velocity on the selected rows.

See :mod:`kinsolve.kinematics.inverse`: $\dot q = J^{-1}\dot y$ for a square, regular $J$
($J^{-1} = \operatorname{adj}J/\det J$ symbolically, the lecture's $\frac{1}{a_1a_2s_2}(\dots)$),
least squares, minimum norm, or damped least squares at or near a singularity.
"""
from __future__ import annotations

import sympy

from ..derivation import Derivation, Note, NoteCode, Quantity, Recursion, make_step
from ..derivation.results import InverseMethod, InverseResult
from ..errors import InputError
from ..kinematics.inverse import solve_rates, symbolic_inverse
from ..kinematics.jacobian import velocity_jacobian
from ..kinematics.singular import measure_seconds, timed_symbolic
from ..kinematics.taskspace import numeric, select_rows
from ..model.problem import Problem
from ..symbolic.constants import has_atoms
from ..symbolic.evaluation import Evaluation
from ..symbolic.floats import exact_float
from ..symbolic.intermediates import has_intermediates
from ..symbolic.lecture import common_factor
from ..symbolic.simplify import compact_matrix
from .context import SolveContext, finished
from .propagation import joint_numbers

FORMULAS = {InverseMethod.INVERSE: Recursion.INVERSE_RATES, InverseMethod.LEAST_SQUARES: Recursion.LEAST_SQUARES,
            InverseMethod.MINIMUM_NORM: Recursion.MINIMUM_NORM, InverseMethod.DAMPED: Recursion.DAMPED_LEAST_SQUARES}


def solve_inverse(problem: Problem, context: SolveContext | None = None) -> Derivation:
    """Joint rates for the problem's ``cartesian_velocity`` on the selected rows (within
    ``context``; without one, a plain context, :mod:`.context`)."""
    context = SolveContext.new() if context is None else context
    robot, spec, values = problem.robot, problem.spec, Evaluation(problem.values)
    frame = spec.frame if spec.frame is not None else 0
    selection = select_rows(velocity_jacobian(robot, frame, spec.tool, context), spec.rows, context)
    J, rows = selection.J, selection.rows
    y = sympy.ImmutableMatrix(spec.cartesian_velocity)
    if y.shape != (len(rows), 1):
        raise InputError(f"expected {len(rows)} entries, one per row ({', '.join(rows)}), got {y.shape[0]}",
                         file=problem.path, field="cartesian_velocity")
    steps = [make_step("J", Quantity.J, J, values, frame=frame, components=rows, note=selection.note,
                       recursion=Recursion.SELECT_ROWS, operands=selection.operands),
             make_step("y", Quantity.TWIST_RATE, y, values, components=rows)]
    notes = [n for n in (selection.note,) if n]
    square = J.rows == J.cols
    symbolic = _symbolic_inverse(J, y, notes, context) if square else None
    if symbolic is not None:
        det, inverse, factored, _ = symbolic
        steps.append(make_step("det", Quantity.DET, det, values, recursion=Recursion.DET, inputs=("J",)))
        if inverse is None:                 # singular everywhere: no J^-1 to write, the numbers decide
            notes.append(Note.of(NoteCode.ALWAYS_SINGULAR, recursion=Recursion.DET))
            symbolic = None
        else:
            steps.append(make_step("J_inv", Quantity.J_INV, inverse, values, factored=factored,
                                   recursion=Recursion.INVERSE, inputs=("J", "det")))
    rates, method, residual = _numeric_rates(problem, values, J, y, square, notes)
    if symbolic is not None and method is InverseMethod.INVERSE:
        rates = make_step("joint_rates", Quantity.JOINT_RATES, symbolic[3], values,
                          components=joint_numbers(robot), recursion=Recursion.INVERSE_RATES, inputs=("J_inv", "y"))
    steps.append(rates)
    result = InverseResult(rates, frame, rows, method, residual)
    return finished(Derivation("inverse", problem.title, robot, tuple(steps), result, tuple(values.items()),
                               notes=tuple(notes)), context)


def _symbolic_inverse(J, y, notes: list, context: SolveContext):
    """(det J, J^-1, its common factor, J^-1 y), or None -- with a note -- when J is written with
    intermediates, or they take longer to derive than
    :func:`~kinsolve.kinematics.singular.measure_seconds` allows."""
    if has_intermediates(J):                # adj J / det J in u's: no form to read or check
        notes.append(Note.of(NoteCode.IN_INTERMEDIATES, recursion=Recursion.INVERSE, joints=J.cols))
        return None
    found = timed_symbolic(_inverse_and_rates, J, y, context)
    if found is None:
        notes.append(Note.of(NoteCode.SYMBOLIC_TOO_LARGE, recursion=Recursion.INVERSE, joints=J.cols,
                             seconds=measure_seconds(J), generic=has_atoms(J)))
    return found


def _inverse_and_rates(J, y, context):
    """(det J, J^-1 = adj J / det J, its common factor, J^-1 y), compacted; (0, None, None, None)
    when det J is identically zero (J has no inverse at any configuration)."""
    det, adj = symbolic_inverse(J, context)
    if det == 0:
        return det, None, None, None
    inverse = compact_matrix(adj / det, (), context)
    return det, inverse, common_factor(inverse, context), compact_matrix((adj / det) * y, (), context)


def _numeric_rates(problem: Problem, values, J, y, square: bool, notes: list):
    """(the joint-rates step, method, residual) from the numeric J where there is one."""
    robot, spec = problem.robot, problem.spec
    components = joint_numbers(robot)
    Jn, yn = numeric(J, values), numeric(y, values)
    if Jn is None or yn is None:
        notes.append(Note.of(NoteCode.NEEDS_VALUES))
        method = InverseMethod.INVERSE if square else (InverseMethod.LEAST_SQUARES if J.rows > J.cols
                                                        else InverseMethod.MINIMUM_NORM)
        return make_step("joint_rates", Quantity.JOINT_RATES, sympy.zeros(J.cols, 1), {},
                         components=components), method, None
    solution = solve_rates(Jn, yn, spec.threshold, spec.damping)
    c = solution.conditioning
    operands = ()
    if solution.method is InverseMethod.DAMPED:
        notes.append(Note.of(NoteCode.INVERSE_REFUSED, singular=c.rank < min(Jn.shape), sigma_min=c.sigma_min,
                             sigma_max=c.sigma_max, damping=solution.damping))
        operands = (("damping", [[exact_float(solution.damping)]]),)
    elif solution.method is InverseMethod.MINIMUM_NORM:
        notes.append(Note.of(NoteCode.NULL_SPACE, count=Jn.shape[1] - c.rank))
    exact = sympy.Matrix([exact_float(x) for x in solution.rates])
    step = make_step("joint_rates", Quantity.JOINT_RATES, exact, values, components=components,
                     recursion=FORMULAS[solution.method], inputs=("J", "y"), operands=operands)
    return step, solution.method, solution.residual
