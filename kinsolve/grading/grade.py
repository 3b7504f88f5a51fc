"""One submission against the answer key: every item parsed, checked and credited.

Rules (``docs/grading.md``): an item of *n* entries earns ``points · k/n`` for *k*
right entries (``partial: false``: all or nothing).  An item that is not fully
right directly, and whose step has a recursion, is recomputed by it from the
student's own earlier answers (:mod:`.followthrough`); an entry that matches the
recomputed value earns the item's ``follow_through`` share of its credit (1 unless the
sheet says otherwise).  An answer that is read but not right as given keeps, per entry,
what the checking core knows of the wrong entries (for the summary's wrong answers).  Unknown problems and items are noted and
ignored; an answer that cannot be parsed earns nothing and says why.
"""
from __future__ import annotations

from fractions import Fraction
from typing import Any

import numpy as np
import sympy

from ..errors import ExpressionError
from ..io.expressions import parse_expression
from ..io.yamlsource import MAX_INTEGER_DIGITS, LongInteger
from ..checking.entries import Entry, Target, check_entry
from ..checking.exact import Budget
from ..checking.numeric import Values, entry
from ..checking.verdicts import Reason, Verdict, shape_error, weakest
from ..present.labels import label
from ..present.notation import entries_text
from ..present.verdicts import value_text
from ..symbolic.intermediates import has_intermediates
from .followthrough import OwnSteps, follows
from .key import AnswerKey, ProblemKey, Reference
from .results import ItemResult, Status, SubmissionResult, WrongEntry, coded
from .sets import SetReference, grade_set
from .submission import Submission, names_note

MAX_ENTRIES = 100
MAX_GIVEN = 160
MAX_MEMO_TEXT = 300     # longer texts go to a small memo of their own
MAX_LONG_MEMO = 500


class _Invalid(Exception):
    def __init__(self, detail: str, code: str) -> None:
        super().__init__(detail)
        self.detail, self.code = detail, code


def _layout(raw: Any) -> list[list[Any]]:
    """A plain value as rows of entries: a scalar, a list (a column) or a list of lists."""
    if isinstance(raw, list):
        if not raw:
            raise _Invalid("an empty list", "shape")
        if all(isinstance(r, list) for r in raw):
            if len({len(r) for r in raw}) != 1 or not raw[0]:
                raise _Invalid("the rows of the matrix have different lengths", "shape")
            rows = [list(r) for r in raw]
        elif any(isinstance(r, list) for r in raw):
            raise _Invalid("mixes entries and lists", "shape")
        else:
            rows = [[r] for r in raw]
    else:
        rows = [[raw]]
    if sum(len(r) for r in rows) > MAX_ENTRIES:
        raise _Invalid(f"more than {MAX_ENTRIES} entries", "too_big")
    for row in rows:
        for value in row:
            if isinstance(value, bool) or not isinstance(value, (int, float, str, LongInteger)):
                what = "nothing" if value is None else type(value).__name__
                raise _Invalid(f"an entry is {what}: expected a number or a formula in text", "type")
    return rows


def parsed_entry(pk: ProblemKey, value: int | float | str) -> Entry:
    """An entry parsed and evaluated (cached: many students write the same text, and one file
    may repeat a long formula in every entry; long texts have a small memo of their own).  An integer
    too long to convert is refused by its length, never converted."""
    if isinstance(value, LongInteger):
        raise ExpressionError(f"{value}: numbers of at most {MAX_INTEGER_DIGITS} digits are read", reason="too_large")
    long = isinstance(value, str) and len(value) > MAX_MEMO_TEXT
    memo = pk.parsed.setdefault("long", {}) if long else pk.parsed
    key = (type(value).__name__, value)
    found = memo.get(key)
    if found is None:
        try:
            found = entry(parse_expression(value, pk.names, joint_angles=pk.joint_angles), pk.points)
        except ExpressionError as exc:
            found = exc
        if len(memo) > (MAX_LONG_MEMO if long else 50_000):
            memo.clear()
        memo[key] = found
    if isinstance(found, ExpressionError):
        raise found
    return found


def _rows(ref: Reference, raw: Any) -> list[list[Any]]:
    """The student's plain value as rows of the reference's shape (a row list counts as the column)."""
    rows = _layout(raw)
    shape = (len(rows), len(rows[0]))
    if shape == (1, ref.shape[0]) and ref.shape[1] == 1 and shape != ref.shape:
        rows = [[v] for v in rows[0]]
        shape = ref.shape
    wrong = shape_error(shape, ref.shape)
    if wrong:
        raise _Invalid(wrong, Reason.SHAPE.value)
    return rows


def parse_answer(pk: ProblemKey, ref: Reference, raw: Any) -> list[list[Entry]]:
    """The student's value as rows of entries of the reference's shape (else ``_Invalid``)."""
    return _parsed_rows(pk, ref, _rows(ref, raw))


def _parsed_rows(pk: ProblemKey, ref: Reference, rows: list[list[Any]]) -> list[list[Entry]]:
    shape = (len(rows), len(rows[0]))
    entries = []
    for i, row in enumerate(rows):
        out = []
        for j, value in enumerate(row):
            try:
                out.append(parsed_entry(pk, value))
            except ExpressionError as exc:
                name = ref.entries[i * shape[1] + j]
                raise _Invalid((f"{name}: " if name else "") + exc.what, exc.reason) from None
        entries.append(out)
    return entries


def _functional(ref: Reference, entries: list[list[Entry]]) -> bool:
    """Whether every entry is a function of the variables where the expected one is."""
    return all(e.points is not None and (e.is_formula or not ref.symbolic[i, j])
               for i, row in enumerate(entries) for j, e in enumerate(row))


def student_formula(ref: Reference, entries: list[list[Entry]]) -> sympy.ImmutableMatrix | None:
    """The student's answer as a formula (None unless every entry is a function of the variables
    where the expected one is: numbers are no formula to differentiate)."""
    return sympy.ImmutableMatrix([[e.expr for e in row] for row in entries]) if _functional(ref, entries) else None


def student_values(ref: Reference, entries: list[list[Entry]]) -> Values:
    """The student's answer as :class:`Values`; no point values unless every entry is a function
    of the variables where the expected one is (numbers stand only for the configuration)."""
    rows, cols = ref.shape
    functional = _functional(ref, entries)
    points = np.array([[e.points for e in row] for row in entries]) if functional else None
    config = np.array([[e.config if e.config is not None else complex(np.nan) for e in row]
                       for row in entries]).reshape(rows, cols)
    return Values(points, config)


def _verdicts(entries, targets: Values, ref: Reference, budget: Budget, exact: bool) -> list[Verdict]:
    out = []
    for i, row in enumerate(entries):
        for j, given in enumerate(row):
            points, config = targets.entry(i, j)
            target = Target(points, config, bool(ref.symbolic[i, j]),
                            ref.step.expression[i, j] if exact else None)
            out.append(check_entry(given, target, ref.item.accept, ref.item.tolerance, budget))
    return out


def _score(ref: Reference, verdicts: list[Verdict]) -> Fraction:
    """Credit per entry: 1 when right, the item's follow-through share when it follows from the
    student's own values, else 0; partial credit is their mean, all or nothing their least."""
    followed = sum(1 for v in verdicts if v.ok and v.reason is Reason.FOLLOW_THROUGH)
    right = sum(1 for v in verdicts if v.ok) - followed
    share = ref.item.follow_through if followed else 1
    if not ref.item.partial:
        return ref.item.points * share if right + followed == len(verdicts) else Fraction(0)
    if not followed:
        return ref.item.points * Fraction(right, len(verdicts))
    return ref.item.points * (right + share * followed) / len(verdicts)




def _code(verdicts: list[Verdict]) -> str:
    """The weakest reason among the entries: what the item's verdict rests on."""
    return weakest(v.reason for v in verdicts).value


def _follow_through(pk: ProblemKey, ref: Reference, entries, own: OwnSteps
                    ) -> tuple[list[Verdict], tuple[str, ...]] | None:
    """Per entry whether it follows from the student's own values (:func:`.followthrough.follows`:
    right against the item's step recomputed from them), and the items (keys) it follows from; None
    when it follows from none of them."""
    found = own.recomputed(pk.graph.positions[ref.item.key])
    if found is None:
        return None
    values, used = found
    keys = {k: key for key, k in pk.graph.positions.items()}
    item = ref.item
    verdicts = [Verdict(follows(given, values.entry(i, j), ref.values.entry(i, j), bool(ref.symbolic[i, j]),
                                item.accept, item.tolerance), Reason.FOLLOW_THROUGH)
                for i, row in enumerate(entries) for j, given in enumerate(row)]
    return verdicts, tuple(keys[k] for k in used)


def _credit(direct: list[Verdict], found: tuple[list[Verdict], tuple[str, ...]] | None
            ) -> tuple[list[Verdict], tuple[str, ...]]:
    """Per entry the direct verdict, or a follow-through one where that is right; and the items
    followed from (none when no entry needed them)."""
    if found is None:
        return direct, ()
    others, used = found
    verdicts = [v if v.ok or not other.ok else Verdict(True, Reason.FOLLOW_THROUGH)
                for v, other in zip(direct, others)]
    return verdicts, used if verdicts != direct else ()


def show_value(raw: Any) -> str:
    """A submitted value as text, shortened."""
    if isinstance(raw, list):
        text = "[" + ", ".join(show_value(v) for v in raw) + "]"
    elif isinstance(raw, dict):
        text = "{" + ", ".join(f"{k}: {show_value(v)}" for k, v in raw.items()) + "}"
    elif isinstance(raw, float):
        text = repr(raw)
    else:
        text = str(raw)
    text = " ".join(text.split())
    return text if len(text) <= MAX_GIVEN else text[:MAX_GIVEN - 1] + "…"


def expected_text(ref: Reference | SetReference) -> str:
    """The expected value: formulas, or numbers at the configuration for ``accept: number`` --
    and for a formula written with intermediates $u_k$ (a long generic arm), which would mean
    nothing to a student without their definitions; a singular set's values and condition."""
    if isinstance(ref, SetReference):
        return ref.expected
    named = has_intermediates(ref.step.expression) and ref.values.config is not None
    if ref.item.accept == "number" or named:
        parts = [value_text(complex(v)) for v in ref.values.config.ravel()]
    else:
        parts = list(ref.expected_text)
    return entries_text(parts, ref.shape)


def _status(score: Fraction, verdicts: list[Verdict]) -> Status:
    if any(v.ok is None for v in verdicts):
        return Status.REVIEW
    if all(v.ok for v in verdicts):
        return Status.CORRECT
    return Status.PARTIAL if score > 0 else Status.WRONG


def _wrong_entries(rows: list[list[Any]], entries, direct: list[Verdict]) -> tuple[tuple | None, ...]:
    """Per entry of an answer not right as given: None where the entry is right, else the entry."""
    values = [v for row in rows for v in row]
    flat = [e for row in entries for e in row]
    return tuple(None if v.ok else WrongEntry.sent(value, e) for value, e, v in zip(values, flat, direct))


def _checked(pk: ProblemKey, ref: Reference, rows: list[list[Any]], entries, own: OwnSteps, budget: Budget) -> dict:
    """Verdicts on a parsed answer, with follow-through where it earns more: the ItemResult fields."""
    direct = verdicts = _verdicts(entries, ref.values, ref, budget, exact=True)
    followed: tuple = ()
    if ref.item.follow_through and not all(v.ok for v in verdicts):
        verdicts, followed = _credit(verdicts, _follow_through(pk, ref, entries, own))
    score = _score(ref, verdicts)
    status, code, follows = _status(score, verdicts), _code(verdicts), ()
    if followed:
        labels = {r.item.key: label(r.step).text for r in pk.references.values() if isinstance(r, Reference)}
        status = Status.FOLLOW_THROUGH if status is Status.CORRECT else status
        code = Reason.FOLLOW_THROUGH.value
        follows = tuple(labels[f] for f in followed)
    wrong = _wrong_entries(rows, entries, direct) if status in (Status.PARTIAL, Status.WRONG,
                                                                Status.FOLLOW_THROUGH) else ()
    return dict(points=score, status=status, entries=coded(ref.entries, verdicts), code=code, follows_from=followed,
                follows=follows, share=ref.item.follow_through, wrong=wrong)


def _grade_problem(pk: ProblemKey, answers: dict, budget: Budget) -> list[ItemResult]:
    """Every item of one problem: parsed first (a later step may need an earlier one), then checked."""
    parsed, answered, tolerances, formulas = {}, {}, {}, {}
    for name, ref in pk.references.items():
        if name in answers and not isinstance(ref, SetReference):
            try:
                rows = _rows(ref, answers[name])
                parsed[name] = (rows, _parsed_rows(pk, ref, rows))
                at = pk.graph.positions[ref.item.key]
                if at not in answered:
                    answered[at], tolerances[at] = student_values(ref, parsed[name][1]), ref.item.tolerance
                    formula = student_formula(ref, parsed[name][1])
                    if formula is not None:
                        formulas[at] = formula
            except _Invalid as exc:
                parsed[name] = exc
    own, results = OwnSteps(pk.graph, answered, tolerances, formulas), []
    for name, ref in pk.references.items():
        base = dict(problem=pk.problem.id, item=name, label=ref.label,
                    max_points=ref.item.points, expected=expected_text(ref), order=ref.order)
        if name not in answers:
            results.append(ItemResult(points=Fraction(0), status=Status.MISSING, given="", **base))
        elif isinstance(ref, SetReference):
            given = show_value(answers[name])
            results.append(ItemResult(given=given, **grade_set(pk, ref, answers[name], given, budget), **base))
        elif isinstance(parsed[name], _Invalid):
            results.append(ItemResult(points=Fraction(0), status=Status.INVALID, given=show_value(answers[name]),
                                      message=parsed[name].detail, code=parsed[name].code, **base))
        else:
            results.append(ItemResult(given=show_value(answers[name]),
                                      **_checked(pk, ref, *parsed[name], own, budget), **base))
    return results


def grade_submission(key: AnswerKey, submission: Submission, budget: Budget | None = None) -> SubmissionResult:
    """Grade one read submission (pure: no files, no printing)."""
    head = dict(file=submission.file, student=submission.student, name=submission.name, email=submission.email,
                lms_id=submission.lms_id)
    if submission.error is not None:
        return SubmissionResult(notes=submission.notes, error=submission.error, **head)
    budget = budget or Budget()
    notes = list(submission.notes)
    items: list[ItemResult] = []
    unknown = [pid for pid in submission.answers if key.problem(pid) is None]
    if unknown:
        notes.append(names_note("unknown problem", unknown,
                                "this sheet has: " + ", ".join(p.problem.id for p in key.problems)))
    for pk in key.problems:
        answers = submission.answers.get(pk.problem.id, {})
        unknown = [name for name in answers if name not in pk.references]
        if unknown:
            notes.append(names_note("unknown item", unknown, f"problem {pk.problem.id} has: "
                                    + ", ".join(pk.references), quote=lambda n, p=pk.problem.id: f"{p}.{n[:40]}"))
        items += _grade_problem(pk, answers, budget)
    return SubmissionResult(items=tuple(items), notes=tuple(notes), **head)
