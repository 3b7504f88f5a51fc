r"""The singularity task: where the Jacobian loses rank, symbolically first, then at a configuration.

See :mod:`kinsolve.kinematics.singular` for the rank measure, the closed forms and the
classification of each singular configuration (boundary or interior), and
:mod:`kinsolve.kinematics.taskspace` for the rows analysed.
"""
from __future__ import annotations

import dataclasses

import sympy

from ..derivation import names
from ..derivation import Derivation, Note, NoteCode, Product, Quantity, Recursion, make_step
from ..derivation.results import SingularityResult
from ..kinematics.jacobian import velocity_jacobian
from ..kinematics.singular import (analyse, column_selection, measure_seconds, part_seconds, sample_values,
                                   symbolic_measure)
from ..kinematics.taskspace import Selection, conditioning, numeric, row_turn, select_rows
from ..model.problem import Problem
from ..symbolic.constants import has_atoms
from ..symbolic.evaluation import Evaluation
from ..symbolic.intermediates import has_intermediates
from ..model.tasks import TASK_ROWS
from .context import SolveContext, finished


def solve_singularity(problem: Problem, context: SolveContext | None = None) -> Derivation:
    """Singularities of the problem's arm on the selected rows, and, at a configuration, how close it is
    (within ``context``; without one, a plain context, :mod:`.context`)."""
    context = SolveContext.new() if context is None else context
    robot, spec, values = problem.robot, problem.spec, Evaluation(problem.values)
    frame = spec.frame if spec.frame is not None else 0    # lost directions are given here
    selection = select_rows(velocity_jacobian(robot, frame, spec.tool, context), spec.rows, context)
    generic = has_atoms(selection.J)
    # with constant angles every frame's J costs as much as this one: no search for the simplest
    shown, measured = (frame, selection) if generic else _simplest_frame(problem, frame, selection, context)
    J = make_step("J", Quantity.J, measured.J, values, frame=shown, components=measured.rows,
                  recursion=Recursion.SELECT_ROWS, operands=measured.operands, note=measured.note)
    if has_intermediates(measured.J):       # a measure in u's hides its factors: nothing to solve
        return finished(_numeric_only(problem, frame, selection, J, NoteCode.IN_INTERMEDIATES), context)
    symbolic = symbolic_measure(measured.J, context)
    if symbolic is None:
        return finished(_numeric_only(problem, frame, selection, J, NoteCode.SYMBOLIC_TOO_LARGE), context)
    (measure, recursion), (coefficient, factors), unfinished = symbolic
    product = Product(coefficient, tuple(factors)) if factors else Product(measure, ())
    C = column_selection(measured.J)            # columns identically zero on the rows: left out
    columns = () if C is None else (("C", C),)
    det = make_step("det", Quantity.DET, measure, values, recursion=recursion, inputs=("J",), factored=product,
                    operands=columns)
    sampled = frozenset(s for s in robot.symbols if s not in values or sympy.sympify(values[s]).free_symbols)
    configuration = dict(problem.configuration) if problem.has_configuration else None
    found = analyse(robot, spec.tool, selection, frame, factors, sample_values(robot, values), (shown, measured),
                    sampled=sampled, configuration=configuration, context=context)
    turn = row_turn(selection.rows, robot.rotation(frame, shown, context)) if shown != frame else sympy.eye(len(selection.rows))
    lost = tuple(_lost_step(i, item, selection.rows, frame, values, turn) for i, item in enumerate(found.found, start=1))
    notes = _analysis_notes(robot, values, measured.note, found, unfinished + found.unfinished, recursion, coefficient)
    at = _at_configuration(problem, selection, notes)
    result = SingularityResult(make_step("det", Quantity.DET, measure, values, recursion=recursion, inputs=("J",),
                                         operands=columns),
                               lost, frame,
                               shown, selection.rows, product, found.found, at, found.never_zero)
    return finished(Derivation("singularity", problem.title, robot, (J, det), result, tuple(values.items()),
                               notes=tuple(notes)), context)


def _analysis_notes(robot, values, selection_note, found, unfinished, recursion, coefficient) -> list[Note]:
    """The notes on the analysis: the rows, the parameter conditions, the closed forms real only for
    some lengths, the factors without a zero, the parts not finished in their time, and that nothing
    is singular when nothing is (or everything, when the measure is identically zero)."""
    notes = [n for n in (selection_note,) if n]
    notes += [Note.of(NoteCode.PARAMETER_SINGULAR, factor=f) for f in found.parameters]
    notes += _real_where_notes(found.found)
    notes += [_no_zero_note(robot, values, z) for z in found.never_zero]
    if unfinished:
        notes.append(Note.of(NoteCode.UNFINISHED, parts=unfinished, recursion=recursion, seconds=part_seconds()))
    if coefficient == 0:
        notes.append(Note.of(NoteCode.ALWAYS_SINGULAR, recursion=recursion))
    elif not found.found:
        notes.append(Note.of(NoteCode.NO_SINGULARITY))
    return notes


def _no_zero_note(robot, values: dict, z) -> Note:
    """Why a factor is no singular set: no real solution for the given lengths, or the search's proof."""
    joints = tuple(q for q in robot.joint_variables if z.factor.has(q))
    if z.unreal is not None:
        return Note.of(NoteCode.NO_REAL_SOLUTION, factor=z.factor, trig=z.unreal.trig, ratio=z.unreal.ratio,
                       value=z.unreal.value, given=tuple((s, values[s]) for s in sorted(z.unreal.ratio.free_symbols,
                                                                                           key=lambda s: s.name)))
    return Note.of(NoteCode.NEVER_ZERO, factor=z.factor, bound=z.lower_bound, joints=joints)


def _real_where_notes(found) -> list[Note]:
    """One note per factor whose closed form is real only where |r| <= 1 (lengths without values)."""
    notes, seen = [], {}
    for i, item in enumerate(found, start=1):
        if item.real_where is not None:
            seen.setdefault(item.factor, []).append((i, item))
    for factor, sets in seen.items():
        (q, _), = sets[0][1].fixed
        notes.append(Note.of(NoteCode.REAL_WHERE, factor=factor, joint=q, ratio=sets[0][1].real_where,
                             values=tuple(item.fixed[0][1] for _, item in sets), sets=tuple(i for i, _ in sets)))
    return notes


def _lost_step(i: int, item, rows: tuple[str, ...], frame: int, values: dict, turn):
    """``singularity_i``: the direction singular set i loses, in ``frame`` (0 where none was found);
    a symbolic one has numbers at the configuration its set names (none where it names none).  Its
    constants: the symbols the set fixes, their values there, and ``turn`` from the frame of J."""
    shown = sympy.Matrix(item.lost_direction) if item.lost_direction else sympy.Matrix([0])
    joints = set(dict(item.at))
    at = {**{s: v for s, v in values.items() if s not in joints}, **dict(item.at)} if item.at else {}
    symbolic = any(sympy.sympify(x).free_symbols for x in item.lost_direction)
    fixed = dict(item.fixed) if symbolic or not at else {**at, **dict(item.drawn)}
    operands = (("q", sympy.Matrix(list(fixed)) if fixed else sympy.zeros(0, 1)),
                ("at", sympy.Matrix(list(fixed.values())) if fixed else sympy.zeros(0, 1)), ("R", turn))
    return make_step(names.lost_direction(i), Quantity.LOST_DIRECTION, shown, at, of=i, frame=frame,
                     recursion=Recursion.LOST_DIRECTION, inputs=("J",), operands=operands,
                     components=rows if len(rows) == len(shown) else ())


def _whole_blocks(rows: tuple[str, ...]) -> bool:
    """Whether the rows are whole v and/or ω blocks (in any order)."""
    blocks = [set(TASK_ROWS[:3]), set(TASK_ROWS[3:])]
    return all(block <= set(rows) or not block & set(rows) for block in blocks)


def _numeric_only(problem: Problem, frame: int, selection: Selection, J, why: NoteCode) -> Derivation:
    """The analysis at the configuration alone, saying ``why`` the symbolic part is missing
    (SYMBOLIC_TOO_LARGE or IN_INTERMEDIATES)."""
    rows, cols = selection.J.shape
    recursion = Recursion.DET if rows == cols else Recursion.DET_JTJ if rows > cols else Recursion.DET_JJT
    notes = [n for n in (selection.note,) if n]
    timed = {"seconds": measure_seconds(selection.J), "generic": has_atoms(selection.J)} \
        if why is NoteCode.SYMBOLIC_TOO_LARGE else {}
    notes.append(Note.of(why, recursion=recursion, joints=cols, **timed))
    at = _at_configuration(problem, selection, notes)
    result = SingularityResult(None, (), frame, frame, selection.rows, None, (), at)
    return Derivation("singularity", problem.title, problem.robot, (J,), result, tuple(problem.values.items()),
                      notes=tuple(notes))


def _simplest_frame(problem: Problem, frame: int, selection: Selection, context: SolveContext
                    ) -> tuple[int, Selection]:
    r"""(frame, selection) to compute the rank measure in. When the rows are whole blocks
    ($v$ and/or $\omega$), the measure does not depend on the frame
    ($\det\operatorname{diag}(R, R) = 1$): the frame whose J has the most zeros, where the
    determinant falls apart into its factors; otherwise ``frame`` itself."""
    if not _whole_blocks(selection.rows) or problem.spec.rows is None and len(selection.rows) < 3:
        return frame, selection
    best = (sum(1 for x in selection.J if x == 0), frame, selection)
    for candidate in range(problem.robot.n + 1):
        if candidate == frame:
            continue
        sel = select_rows(velocity_jacobian(problem.robot, candidate, problem.spec.tool, context), selection.rows,
                          context)
        zeros = sum(1 for x in sel.J if x == 0)
        if zeros > best[0]:
            best = (zeros, candidate, sel)
    _, chosen_frame, chosen = best
    if chosen is not selection:
        chosen = dataclasses.replace(chosen, dropped=selection.dropped, reduced=selection.reduced,
                                     measure_frame=(chosen_frame, frame))
    return chosen_frame, chosen


def _at_configuration(problem: Problem, selection: Selection, notes: list):
    if not problem.has_configuration:
        return None
    Jn = numeric(selection.J, problem.values)
    if Jn is None:
        notes.append(Note.of(NoteCode.SYMBOLS_IN_J))
        return None
    c = conditioning(Jn, problem.spec.threshold)
    if c.near_singular:
        notes.append(Note.of(NoteCode.NEAR_SINGULAR, sigma_min=c.sigma_min, threshold=problem.spec.threshold))
    return c
