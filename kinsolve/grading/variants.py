"""Each student's variant of a randomised sheet: the drawn values, the derivation, the answer keys.

A variant is a pure function of the sheet, its ``seed`` and the student id (:func:`.randomize.draw`).
The derivation is done once per problem (:class:`Template`), with the drawn wrench components as
symbols and the configuration and parameters symbolic as always; a variant substitutes its values
into that derivation (:func:`substituted`) -- a step's expression with the drawn wrench, its value
at the drawn configuration by :func:`kinsolve.derivation.step.evaluate`, as every solver computes
it.  :func:`check_fresh` compares such a substituted derivation with one solved afresh from the
variant's problem file; :func:`course_variants` and :func:`prepare_keys` run it on two variants of
every run.  The variant's problem file and the problem it reads as: :mod:`.variantfiles`.
"""
from __future__ import annotations

import dataclasses
import hashlib
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
import sympy

from ..derivation import Derivation, Step
from ..derivation.step import evaluate
from ..errors import GradingError, InputError
from ..io.problems import problems_from_text
from ..kinematics.taskspace import conditioning
from ..model.problem import Problem
from ..model.tasks import JacobianSpec, Method
from ..solvers.registry import solve
from ..solvers.timelimit import within
from .key import AnswerKey, ProblemKey, prepare, problem_key
from .variantfiles import document_of, problem_text, variant_problem
from .randomize import WRENCH_NAMES, Randomize, draw, represented, value_text
from .results import identity
from .sheet import Sheet, SheetProblem

CHECKED = 2          # variants of a run whose substituted keys are compared with fresh derivations


@dataclass(frozen=True)
class Template:
    """A randomised problem of the sheet, derived once with its drawn quantities as symbols."""

    sp: SheetProblem
    block: Randomize
    document: dict                        # the problem file's fields, the robot written out unless bundled
    derivation: Derivation                # with the drawn wrench components as symbols
    wrench: Mapping[str, sympy.Symbol]    # force_x ... -> the template's symbol
    jacobian: sympy.ImmutableMatrix | None   # J, for the conditioning constraints


@dataclass(frozen=True)
class ProblemVariant:
    """One problem of one student's variant."""

    pid: str
    drawn: tuple[tuple[str, Fraction], ...]
    attempt: int
    text: str                 # its problem file
    problem: Problem
    derivation: Derivation    # the template's, substituted

    @property
    def values_text(self) -> str:
        """``theta2=30 deg; force_y=6``: the drawn values as the problem file writes them."""
        return "; ".join(f"{name}={text}" for name, text in self.written)

    @property
    def written(self) -> tuple[tuple[str, str], ...]:
        angles = {name for name, _ in self.drawn if self.problem.robot.is_angle(_symbol(self.problem, name))}
        return tuple((name, value_text(v, name in angles)) for name, v in self.drawn)


@dataclass(frozen=True)
class Variant:
    """One student's variant of the sheet."""

    student: str
    problems: tuple[ProblemVariant, ...]

    @property
    def id(self) -> str:
        """Eight hex digits of sha256 of the drawn values: two variants with one id drew the same."""
        text = "\n".join(f"{p.pid}:{p.values_text}" for p in self.problems)
        return hashlib.sha256(text.encode("utf-8")).hexdigest()[:8]

    def problem(self, pid: str) -> ProblemVariant | None:
        return next((p for p in self.problems if p.pid == pid), None)


def _symbol(problem: Problem, name: str) -> sympy.Symbol | None:
    robot = problem.robot
    return next((s for s in (*robot.joint_variables, *robot.symbols) if s.name == name), None)


def _jacobian(problem: Problem, derivation: Derivation) -> sympy.ImmutableMatrix | None:
    """The problem's own J (a Jacobian task), else its robot's geometric ⁿJ (in the end frame {n})."""
    step = derivation.quantity("J")
    if step is not None:
        return step.expression
    spec = JacobianSpec(frame=problem.robot.n, method=Method.GEOMETRIC)
    other = dataclasses.replace(problem, task="jacobian", spec=spec, expected=())
    return solve(other).quantity("J").expression


def template(sheet: Sheet, sp: SheetProblem) -> Template:
    """Derive a randomised problem once, its drawn wrench components as symbols."""
    block = sp.randomize
    names = {d.name for d in block.drawn}
    problem = dataclasses.replace(sp.problem, expected=())
    wrench = {n: sympy.Dummy(n) for n in WRENCH_NAMES if n in names}
    if wrench:
        given = problem.spec.wrench
        force = [wrench.get(f"force_{c}", given.force[i]) for i, c in enumerate("xyz")]
        moment = [wrench.get(f"moment_{c}", given.moment[i]) for i, c in enumerate("xyz")]
        spec = dataclasses.replace(problem.spec, wrench=dataclasses.replace(
            given, force=sympy.ImmutableMatrix(force), moment=sympy.ImmutableMatrix(moment)))
        problem = dataclasses.replace(problem, spec=spec)
    derivation = solve(problem)
    return Template(sp, block, document_of(sheet, sp), derivation, wrench,
                    _jacobian(problem, derivation) if block.needs_jacobian else None)


def substituted(t: Template, problem: Problem, drawn: Mapping[str, Fraction]) -> Derivation:
    """The template's derivation with a variant's values: the wrench in every expression, the values
    (configuration, parameters, joint rates) those of the variant's problem, and the value at the
    configuration of every quantity the sheet's number items read (the other steps' values are left
    out: the answer key evaluates them at the configuration itself, and a report is derived from the
    variant's problem file)."""
    subs = {symbol: sympy.Rational(drawn[name].numerator, drawn[name].denominator)
            for name, symbol in t.wrench.items()}
    values = dict(t.derivation.values)
    values.update(problem.values)
    values.update(dict(getattr(problem.spec, "joint_velocities", ())))
    keyed = {item.key for item in t.sp.items if item.accept == "number"}

    def step(s: Step) -> Step:
        expression = s.expression.xreplace(subs) if subs else s.expression
        operands = tuple((n, m.xreplace(subs)) for n, m in s.operands) if subs else s.operands
        return dataclasses.replace(s, expression=expression, operands=operands, factored=None,
                                   value=evaluate(expression, values) if s.name in keyed else None)
    result = t.derivation.result
    if result is not None:
        changes = {}
        for f in dataclasses.fields(result):
            value = getattr(result, f.name)
            if isinstance(value, Step):
                changes[f.name] = step(value)
            elif isinstance(value, tuple) and value and all(isinstance(v, Step) for v in value):
                changes[f.name] = tuple(step(v) for v in value)
        result = dataclasses.replace(result, **changes)
    return dataclasses.replace(t.derivation, title=problem.title, steps=tuple(step(s) for s in t.derivation.steps),
                               result=result, values=tuple(values.items()))


def _refusal(t: Template, problem: Problem, derivation: Derivation) -> str | None:
    """Why a draw breaks a constraint of the block, or None."""
    block = t.block
    if block.ratio is not None:
        J = evaluate(t.jacobian, problem.values)
        if J is None or any(v is None for row in J for v in row):
            return "J has no value at the configuration"
        c = conditioning(np.array(J, dtype=float), block.ratio)
        if c.near_singular:
            ratio = c.sigma_min / c.sigma_max if c.sigma_max else 0.0
            return f"J is near-singular there (sigma_min/sigma_max {ratio:.3g})"
    if block.digits is not None:
        exact = dict(derivation.values)            # the configuration, parameters and rates, exactly
        for item in t.sp.items:
            if item.accept != "number":
                continue
            for entry in derivation.quantity(item.key).expression:
                number = sympy.expand(entry.xreplace(exact))
                if not number.is_Rational or not represented(Fraction(int(number.p), int(number.q)), block.digits):
                    return f"{item.name} is not exact in {block.digits} significant digits"
    return None


def problem_variant(sheet: Sheet, t: Template, student: str, folder: str = "") -> ProblemVariant:
    """The variant of one problem for ``student``: drawn, redrawn while a constraint refuses it."""
    why = ""
    names = {s.name: s for s in (*t.sp.problem.robot.joint_variables, *t.sp.problem.robot.symbols)}
    path = Path(folder or Path(sheet.path).parent) / f"{t.sp.id}.yaml"
    for attempt in range(t.block.attempts):
        drawn = draw(t.block, sheet.seed, t.sp.id, identity(student), attempt)
        written = tuple((n, value_text(v, n in names and t.sp.problem.robot.is_angle(names[n]))) for n, v in drawn)
        problem = variant_problem(t, written, path)
        derivation = substituted(t, problem, dict(drawn))
        why = _refusal(t, problem, derivation)
        if why is None:
            return ProblemVariant(t.sp.id, drawn, attempt, problem_text(t, written, sheet, student), problem,
                                  derivation)
    raise InputError(f"no draw for student {student} met the constraints in {t.block.attempts} attempts "
                     f"(the last: {why}); widen the ranges or relax the constraints",
                     file=sheet.path, field=t.block.field, line=t.block.line)


def templates(sheet: Sheet, seconds: float | None = None) -> tuple[Template, ...]:
    """Every randomised problem derived once, each within ``seconds`` (None or 0: no limit)."""
    return tuple(within(seconds, sp.problem.path, template, sheet, sp)
                 for sp in sheet.problems if sp.randomize is not None)


def variant(sheet: Sheet, ts: Sequence[Template], student: str, folder: str = "") -> Variant:
    return Variant(student, tuple(problem_variant(sheet, t, student, folder) for t in ts))


def check_fresh(pv: ProblemVariant, keys: Sequence[str]) -> None:
    """Fail loudly unless the substituted derivation gives every keyed quantity as a fresh one does:
    the same value at the configuration, the same expression at random points."""
    read = problems_from_text(pv.text, pv.problem.path)[0]
    if (read.values, read.spec, read.robot.decimals) != (pv.problem.values, pv.problem.spec, pv.problem.robot.decimals):
        raise GradingError(f"{pv.problem.path}: the variant's problem differs from its problem file read afresh")
    fresh = solve(read)
    rng = np.random.default_rng(7)
    for key in keys:
        a, b = pv.derivation.quantity(key), fresh.quantity(key)
        if a is None or b is None:
            continue
        symbols = sorted(a.expression.free_symbols | b.expression.free_symbols, key=lambda s: s.name)
        for _ in range(3):
            point = {s: sympy.Float(rng.uniform(-2, 2)) for s in symbols}
            da = np.array(evaluate(a.expression, point) or (), dtype=float)
            db = np.array(evaluate(b.expression, point) or (), dtype=float)
            if da.shape != db.shape or not np.allclose(da, db, rtol=1e-9, atol=1e-9):
                raise GradingError(f"{pv.problem.path}: the substituted {key} differs from a fresh derivation")
        va = np.array(evaluate(a.expression, dict(pv.derivation.values)) or (), dtype=float)
        vb = np.array(b.value if b.value is not None else (), dtype=float)
        if va.shape != vb.shape or not np.allclose(va, vb, rtol=1e-9, atol=1e-9, equal_nan=True):
            raise GradingError(f"{pv.problem.path}: the substituted {key} differs from a fresh derivation "
                               "at the configuration")


def course_variants(sheet: Sheet, students: Sequence[str], checked: int = CHECKED) -> tuple[Variant, ...]:
    """Every student's variant (in the order given); the first ``checked`` are compared with fresh
    derivations of their problem files (:func:`check_fresh`)."""
    ts = templates(sheet)
    out = tuple(variant(sheet, ts, s) for s in students)
    for v in out[:checked]:
        for pv, t in zip(v.problems, ts):
            check_fresh(pv, [item.key for item in t.sp.items])
    return out


def coincidences(variants: Sequence[Variant]) -> tuple[tuple[str, tuple[str, ...]], ...]:
    """Variant ids drawn by more than one student, with those students."""
    by_id: dict[str, list[str]] = {}
    for v in variants:
        by_id.setdefault(v.id, []).append(v.student)
    return tuple((vid, tuple(who)) for vid, who in by_id.items() if len(who) > 1)


@dataclass(frozen=True)
class VariantKeys:
    """The answer keys of a randomised sheet: the sheet's own (for the items and the analytics) and
    every student's (:meth:`key_for`), from their variant (drawn once per process, :meth:`variant`)."""

    base: AnswerKey
    templates: tuple[Template, ...]
    memo: dict = field(default_factory=dict, compare=False, repr=False)

    @property
    def sheet(self) -> Sheet:
        return self.base.sheet

    @property
    def problems(self) -> tuple[ProblemKey, ...]:
        return self.base.problems

    def __getstate__(self) -> dict:
        return {**self.__dict__, "memo": {}}

    def variant(self, student: str) -> Variant:
        wanted = ("variant", identity(student))
        if wanted not in self.memo:
            self.memo[wanted] = variant(self.sheet, self.templates, student)
        return self.memo[wanted]

    def key_for(self, student: str) -> AnswerKey:
        """The answer key of ``student``'s variant (built anew: each student is graded once)."""
        v = self.variant(student)
        problems = []
        for pk in self.base.problems:
            pv = v.problem(pk.problem.id)
            if pv is None:
                problems.append(pk)
                continue
            sp = dataclasses.replace(pk.problem, problem=pv.problem)
            problems.append(problem_key(self.sheet, sp, pv.derivation))
        return AnswerKey(self.sheet, tuple(problems))


def prepare_keys(sheet: Sheet, seconds: float | None = None) -> AnswerKey | VariantKeys:
    """The sheet's answer key; for a randomised sheet every student's, drawn from the seed."""
    base = prepare(sheet, seconds)
    if not sheet.randomized:
        return base
    keys = VariantKeys(base, templates(sheet, seconds))
    for v in sample_variants(sheet, keys.templates, CHECKED):   # substitution against fresh derivations
        for pv in v.problems:
            sp = next(p for p in sheet.problems if p.id == pv.pid)
            check_fresh(pv, [item.key for item in sp.items])
    return keys


def sample_variants(sheet: Sheet, ts: Sequence[Template], count: int) -> list[Variant]:
    """The variants of the ids ``variant-1``, ``variant-2``, ... (as a student's are drawn), ``count`` of
    them, passing over ids whose draws the constraints refuse (at most ``10 * count + 10`` ids tried)."""
    found = []
    for k in range(1, 10 * count + 11):
        if len(found) == count:
            break
        try:
            found.append(variant(sheet, ts, f"variant-{k}"))
        except InputError:
            continue
    return found

