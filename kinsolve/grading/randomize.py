"""A sheet problem's ``randomize:`` block: what each student's variant draws, and the draw itself.

A block names quantities of the problem and where each is drawn from, and the constraints a
variant must meet (``docs/variants.md``)::

    randomize:
      theta2: {choices: [30 deg, 45 deg, 60 deg]}      # one of these
      force_y: {from: 2, to: 9, step: 1}               # a point of the grid 2, 3, ..., 9
      well_conditioned: 0.1                            # sigma_min / sigma_max of J at least 0.1
      digits: 4                                        # every keyed number exact in 4 significant digits

Values are exact: a grid's points and the choices are fractions (``0.1`` is 1/10, not a
float), angles are read in degrees.  A student's draw is a pure function of the sheet's
``seed``, the problem id and the student id (:func:`draw`): ``sha256`` of the three, and of the
attempt number when a draw is redrawn for a constraint, seeds the generator.

>>> r = Range(Fraction(1, 2), Fraction(3, 2), Fraction(1, 10))
>>> len(r.points()), str(r.points()[3])
(11, '4/5')
>>> value_text(Fraction(4, 5), False), value_text(Fraction(45), True), value_text(Fraction(1, 3), False)
('0.8', '45 deg', '1/3')
"""
from __future__ import annotations

import hashlib
import random
import re
from dataclasses import dataclass
from fractions import Fraction

from ..io import yamlsource
from ..io.yamlsource import Node

WRENCH_NAMES = ("force_x", "force_y", "force_z", "moment_x", "moment_y", "moment_z")
CONSTRAINTS = ("well_conditioned", "away_from_singularity", "digits", "attempts")
DEFAULT_ATTEMPTS = 100
MAX_ATTEMPTS = 10_000
MAX_POINTS = 1_000_000
AWAY = 1e-2          # away_from_singularity: sigma_min / sigma_max above this
NUMBER_RE = re.compile(r"\s*([-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][-+]?[0-9]+)?)\s*(deg|°)?\s*")


@dataclass(frozen=True)
class Range:
    """The grid ``start, start + step, ..., stop``."""

    start: Fraction
    stop: Fraction
    step: Fraction

    def points(self) -> tuple[Fraction, ...]:
        count = int((self.stop - self.start) / self.step) + 1
        return tuple(self.start + k * self.step for k in range(count))


@dataclass(frozen=True)
class Choices:
    values: tuple[Fraction, ...]

    def points(self) -> tuple[Fraction, ...]:
        return self.values


@dataclass(frozen=True)
class Drawn:
    """One randomised quantity: its name in the problem, whether it is an angle (degrees)."""

    name: str
    angle: bool
    source: Range | Choices
    field: str = ""
    line: int | None = None


@dataclass(frozen=True)
class Randomize:
    """A problem's randomize block, validated against the names the problem can draw."""

    drawn: tuple[Drawn, ...]
    well_conditioned: float | None = None
    away_from_singularity: bool = False
    digits: int | None = None
    attempts: int = DEFAULT_ATTEMPTS
    field: str = ""
    line: int | None = None

    @property
    def needs_jacobian(self) -> bool:
        return self.well_conditioned is not None or self.away_from_singularity

    @property
    def ratio(self) -> float | None:
        """The least sigma_min / sigma_max a variant's J may have (None: no such constraint)."""
        wanted = [r for r in (self.well_conditioned, AWAY if self.away_from_singularity else None) if r is not None]
        return max(wanted) if wanted else None


def value_text(value: Fraction, angle: bool) -> str:
    """A drawn value as a person writes it: a decimal where it has one, else ``p/q``; angles in degrees."""
    if value.denominator == 1:
        text = str(value.numerator)
    else:
        d, twos, fives = value.denominator, 0, 0
        while d % 2 == 0:
            d, twos = d // 2, twos + 1
        while d % 5 == 0:
            d, fives = d // 5, fives + 1
        if d == 1:
            places = max(twos, fives)
            scaled = abs(value.numerator) * (10 ** places // value.denominator)
            digits = str(scaled).rjust(places + 1, "0")
            text = ("-" if value < 0 else "") + digits[:-places] + "." + digits[-places:]
        else:
            text = f"{value.numerator}/{value.denominator}"
    return f"{text} deg" if angle else text


def _exact(node: Node, angle: bool) -> Fraction:
    """A number of the block, exactly (``0.1`` is 1/10); an angle in degrees (``30 deg``, or 0)."""
    value = node.value
    text = repr(value) if isinstance(value, float) else str(value) if isinstance(value, int) else value
    if isinstance(value, bool) or not isinstance(text, str):
        raise node.error(f"expected a number, got {yamlsource.describe(value)}")
    match = NUMBER_RE.fullmatch(text)
    if not match:
        unit = "an angle in degrees such as '30 deg'" if angle else "a number such as 0.5"
        raise node.error(f"expected {unit}, got {yamlsource.describe(value)}")
    number = Fraction(match.group(1))
    if angle and match.group(2) is None and number != 0:
        raise node.error(f"an angle is drawn in degrees: write '{match.group(1)} deg', "
                         f"got {yamlsource.describe(value)}")
    if not angle and match.group(2) is not None:
        raise node.error("this quantity is not an angle: write it without 'deg'")
    return number


def _source(node: Node, angle: bool) -> Range | Choices:
    if isinstance(node.value, dict) and "choices" in node.value:
        fields = node.mapping(required=("choices",), what="{choices: [...]}")
        items = fields["choices"].items(what="a list of values")
        if not items:
            raise fields["choices"].error("expected at least one choice")
        return Choices(tuple(_exact(item, angle) for item in items))
    fields = node.mapping(required=("from", "to", "step"), what="{from, to, step} or {choices: [...]}")
    start, stop, step = (_exact(fields[k], angle) for k in ("from", "to", "step"))
    if step <= 0:
        raise fields["step"].error("step must be positive")
    if stop < start:
        raise fields["to"].error(f"'to' ({value_text(stop, angle)}) is below 'from' ({value_text(start, angle)})")
    if ((stop - start) / step).denominator != 1:
        raise fields["step"].error(f"the step {value_text(step, angle)} does not divide to - from "
                                   f"({value_text(stop - start, angle)}): choose a step that reaches 'to'")
    if (stop - start) / step >= MAX_POINTS:
        raise fields["step"].error(f"more than {MAX_POINTS} grid points: choose a larger step")
    return Range(start, stop, step)


def read_randomize(node: Node, drawable: dict[str, bool]) -> Randomize:
    """Validate a block; ``drawable``: the names the problem can draw -> whether each is an angle."""
    if not isinstance(node.value, dict) or not node.value:
        raise node.error("expected a mapping of quantity -> {from, to, step} or {choices: [...]}, and constraints")
    drawn, settings = [], {}
    for name in node.value:
        child = node.child(name)
        if name in CONSTRAINTS:
            settings[name] = child
            continue
        if name not in drawable:
            raise child.error(f"{name!r} is not a quantity this problem can draw: it can draw "
                              + (", ".join(drawable) or "nothing") + yamlsource.did_you_mean(name, drawable)
                              + " (a joint angle where the problem has a configuration), and take the "
                              "constraints " + ", ".join(CONSTRAINTS))
        drawn.append(Drawn(name, drawable[name], _source(child, drawable[name]), yamlsource.field_name(child.path),
                           child.source.line(child.path)))
    if not drawn:
        raise node.error("nothing to draw: name at least one quantity")
    ratio = settings.get("well_conditioned")
    if ratio is not None and not (isinstance(ratio.value, (int, float)) and not isinstance(ratio.value, bool)
                                  and 0 < ratio.value <= 1):
        raise ratio.error(f"well_conditioned is the least sigma_min/sigma_max, a number in (0, 1], "
                          f"got {yamlsource.describe(ratio.value)}")
    away = settings.get("away_from_singularity")
    if away is not None and not isinstance(away.value, bool):
        raise away.error(f"expected true or false, got {yamlsource.describe(away.value)}")
    digits = settings.get("digits")
    attempts = settings.get("attempts")
    return Randomize(tuple(drawn), float(ratio.value) if ratio is not None else None,
                     bool(away.value) if away is not None else False,
                     digits.integer(1, 15, "a number of significant digits") if digits is not None else None,
                     attempts.integer(1, MAX_ATTEMPTS, "a number of attempts") if attempts is not None
                     else DEFAULT_ATTEMPTS,
                     yamlsource.field_name(node.path), node.source.line(node.path))


def seed_of(seed: str, problem: str, student: str, attempt: int) -> int:
    """The generator's seed of one draw: sha256 of the sheet's seed, the problem, the student, the attempt.

    >>> seed_of("2026", "p1", "s1", 0) == seed_of("2026", "p1", "s1", 0) != seed_of("2026", "p1", "s2", 0)
    True
    """
    text = "\x1f".join((seed, problem, student, str(attempt)))
    return int.from_bytes(hashlib.sha256(text.encode("utf-8")).digest()[:16], "big")


def draw(block: Randomize, seed: str, problem: str, student: str, attempt: int = 0) -> tuple[tuple[str, Fraction], ...]:
    """One draw of every quantity of the block, in the block's order."""
    rng = random.Random(seed_of(seed, problem, student, attempt))
    return tuple((d.name, d.source.points()[rng.randrange(len(d.source.points()))]) for d in block.drawn)


def represented(value, digits: int) -> bool:
    """An exact number written exactly with at most ``digits`` significant digits.

    >>> from fractions import Fraction
    >>> represented(Fraction(1234, 10), 4), represented(Fraction(12345, 10), 4), represented(Fraction(1, 3), 9)
    (True, False, False)
    >>> represented(Fraction(0), 1), represented(Fraction(-5, 1000), 1)
    (True, True)
    """
    value = abs(Fraction(value))
    if value == 0:
        return True
    d = value.denominator
    for p in (2, 5):
        while d % p == 0:
            d //= p
    if d != 1:
        return False
    scale = 0
    while (value * 10 ** scale).denominator != 1:
        scale += 1
    significant = str((value * 10 ** scale).numerator).rstrip("0")
    return len(significant) <= digits


def drawable(problem) -> dict[str, bool]:
    """The names a problem's variant may draw -> whether each is an angle: the joint variables (where
    the problem has a configuration), the robot's parameters, the joint rates (where the problem gives
    ``joint_velocities``) and the wrench's components (``force_x`` ... ``moment_z``, where its task has
    a wrench)."""
    robot = problem.robot
    names = {q.name: robot.is_angle(q) for q in robot.joint_variables} if problem.configuration else {}
    names.update({s.name: robot.is_angle(s) for s in robot.symbols})
    if getattr(problem.spec, "joint_velocities", ()):
        names.update({q.name: False for q, _ in problem.spec.joint_velocities})
    if getattr(problem.spec, "wrench", None) is not None:
        names.update({n: False for n in WRENCH_NAMES})
    return names
