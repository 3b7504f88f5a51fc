r"""Constant angles of a DH table that are not special angles, as atoms of their own.

A twist such as $\alpha_2 = -29.195^\circ$ has no small closed form for its sine and
cosine (sympy keeps ``cos(5839*pi/36000)``, or expands 3° into nested radicals), and
carrying such numbers through a derivation makes it slow and unreadable.  So every
constant angle that is not a multiple of 15° or 18° becomes a :class:`ConstantAngle`
symbol -- ``alpha2``, printed $\alpha_2$, whose sine and cosine print as $s_{\alpha_2}$,
$c_{\alpha_2}$ -- exactly as the lecture abbreviates $\sin\theta_2$ as $s_2$.  The
canonical form treats $\sin\alpha_2$, $\cos\alpha_2$ like a joint angle's (reducing
modulo $s^2 + c^2 - 1$), and numbers come from substituting the atom's exact value
into the same expression at the very end.

The atom carries its exact value, so any expression that holds it can be evaluated
without further context (:mod:`.evaluation`: the zero test's numeric second opinion, values
at a configuration).

>>> from kinsolve.model.robot import DHRow
>>> theta1, theta2 = sympy.symbols("theta1 theta2")
>>> rows, table = atomize_rows([DHRow("revolute", theta1, 0, 1, -sympy.pi * 5839 / 36000),
...                             DHRow("revolute", theta2 + sympy.pi * 5 / 72, 0, 1, sympy.pi / 2)], "standard")
>>> rows[0].alpha, rows[1].theta, rows[1].alpha
(alpha1, phi2 + theta2, pi/2)
>>> [(c.symbol, c.degrees, c.role) for c in table]
[(alpha1, -29.195, 'twist of row 1'), (phi2, 12.5, 'offset of joint 2')]
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Iterable, Sequence

import sympy
from sympy import cos, sin

from .intermediates import Intermediate

__all__ = ["ConstantAngle", "Constant", "atomize_rows", "is_special", "with_atoms", "atom_values",
           "has_atoms", "holds_atom", "free_variables", "has_named_values"]


class ConstantAngle(sympy.Symbol):
    """A constant angle of the table standing for its exact ``value`` (radians).

    Two atoms are equal only when both name and value are; an atom never equals a plain
    symbol of the same name.
    """

    __slots__ = ("value",)

    def __new__(cls, name: str, value) -> "ConstantAngle":
        obj = sympy.Symbol.__xnew__(cls, name, real=True)
        obj.value = sympy.sympify(value)
        return obj

    def __getnewargs_ex__(self):
        return ((self.name, self.value), {})

    def _hashable_content(self):
        return super()._hashable_content() + (self.value,)


@dataclass(frozen=True)
class Constant:
    """One atom of a robot: the symbol, its exact value, and which table entry it comes from."""

    symbol: ConstantAngle
    role: str            # 'twist of row 2', 'offset of joint 3', 'angle of row 4'

    @property
    def value(self) -> sympy.Expr:
        return self.symbol.value

    @property
    def degrees(self) -> float | None:
        """The angle in degrees when it is a rational multiple of pi (``-29.195``), else None."""
        ratio = self.value / sympy.pi
        return float(ratio * 180) if ratio.is_Rational else None

    def numbers(self) -> tuple[float, float]:
        """(sin, cos) of the angle as floats."""
        return float(sympy.sin(self.value).evalf(17)), float(sympy.cos(self.value).evalf(17))


def is_special(angle) -> bool:
    """True when the sine and cosine of a constant angle keep their closed form (no atom).

    Multiples of 15° and 18° are special; so is an angle whose cosine sympy evaluates
    outright (``acos(1/3)``).  Any other rational multiple of pi is not, even where sympy
    would expand it into nested radicals (3°, 22.5°).

    >>> is_special(sympy.pi / 4), is_special(sympy.pi / 5), is_special(sympy.pi * 5839 / 36000)
    (True, True, False)
    >>> is_special(sympy.pi / 60), is_special(sympy.Rational(13, 10)), is_special(sympy.acos(sympy.Rational(1, 3)))
    (False, False, True)
    """
    angle = sympy.sympify(angle)
    ratio = angle / sympy.pi
    if ratio.is_Rational:
        degrees = ratio * 180
        return (degrees / 15).is_Integer or (degrees / 18).is_Integer
    return not isinstance(cos(angle), cos)


def _related(value, known: Sequence[ConstantAngle]):
    """``sign * atom + r`` with r a multiple of 90° when ``value`` is such a shift of a known atom."""
    for atom in known:
        for sign in (1, -1):
            rest = value - sign * atom.value
            ratio = rest / (sympy.pi / 2)
            if ratio.is_Integer:
                return sign * atom + rest
    return None


def _atomized(angle, name: str, role: str, known: list[ConstantAngle], table: list[Constant],
              taken: set[str]):
    """The angle with its generic constant part replaced by an atom (a known one where related)."""
    angle = sympy.sympify(angle)
    const, var = angle.as_independent(*angle.free_symbols, as_Add=True) if angle.free_symbols else (angle, 0)
    if const == 0 or is_special(const):
        return angle
    related = _related(const, known)
    if related is not None:
        return var + related
    while name in taken:
        name += "_"
    atom = ConstantAngle(name, const)
    taken.add(name)
    known.append(atom)
    table.append(Constant(atom, role))
    return var + atom


def atomize_rows(rows: Iterable, convention: str, taken: Iterable[str] = ()) -> tuple[list, tuple[Constant, ...]]:
    r"""The rows with every generic constant angle replaced by an atom, and the table of atoms.

    Twists are named as the convention numbers them ($\alpha_i$ in row *i* of the standard
    table, $\alpha_{i-1}$ in the modified one); the constant part of a row's $\theta$
    (a revolute joint's offset, the whole angle of a prismatic or fixed row) is $\varphi_i$.
    An angle that equals $\pm$ an earlier atom up to a multiple of 90° reuses that atom.
    ``taken`` are names already in use (the robot's parameters), never given to an atom.
    """
    known: list[ConstantAngle] = []
    table: list[Constant] = []
    used = set(taken)
    out = []
    for i, row in enumerate(rows, start=1):
        k = i if convention == "standard" else i - 1
        alpha = _atomized(row.alpha, f"alpha{k}", f"twist of row {i}", known, table, used)
        role = f"offset of joint {i}" if row.joint == "revolute" else f"angle of row {i}"
        theta = _atomized(row.theta, f"phi{i}", role, known, table, used)
        out.append(replace(row, theta=theta, alpha=alpha))
    return out, tuple(table)


def holds_atom(factor) -> bool:
    """True for a symbol-like factor that is an atom, or a sine/cosine of an angle holding one (fast)."""
    if factor.is_Symbol:
        return isinstance(factor, ConstantAngle)
    if isinstance(factor, (sin, cos)):
        arg = factor.args[0]
        return isinstance(arg, ConstantAngle) if arg.is_Symbol else has_atoms(arg)
    return has_atoms(factor)


def has_atoms(expr) -> bool:
    """True when an expression holds a :class:`ConstantAngle`."""
    return any(isinstance(s, ConstantAngle) for s in sympy.sympify(expr).free_symbols)


def has_named_values(expr) -> bool:
    """True when ``expr`` holds an atom or an intermediate $u_k$: symbols that stand for exact
    values, which :func:`~kinsolve.symbolic.evaluation.value_at` evaluates (an expression or a matrix)."""
    return any(isinstance(s, (ConstantAngle, Intermediate)) for s in sympy.sympify(expr).free_symbols)


def free_variables(expr) -> set:
    """The free symbols of ``expr`` that are not atoms: what its value depends on.

    >>> a, x = ConstantAngle("alpha1", sympy.pi / 7), sympy.Symbol("x")
    >>> free_variables(x * sympy.cos(a)), free_variables(sympy.cos(a))
    ({x}, set())
    """
    return {s for s in sympy.sympify(expr).free_symbols if not isinstance(s, (ConstantAngle, Intermediate))}


def atom_values(expr) -> dict:
    """{atom: exact value} for every atom in ``expr``."""
    return {s: s.value for s in sympy.sympify(expr).free_symbols if isinstance(s, ConstantAngle)}


def with_atoms(expr, atoms: Iterable[ConstantAngle]):
    r"""``expr`` with every $\sin c$, $\cos c$ of a constant that is $\pm$ an atom's angle up to a
    multiple of 90° written with that atom -- so an answer key may write ``cos(-29.195 deg)``.

    >>> a = ConstantAngle("alpha2", -sympy.pi * 5839 / 36000)
    >>> with_atoms(sympy.cos(sympy.pi * 5839 / 36000) + sympy.sin(sympy.pi * 5839 / 36000 + sympy.pi / 2), [a])
    2*cos(alpha2)
    """
    atoms = list(atoms)
    if not atoms:
        return expr

    def generic(e):
        return isinstance(e, (sin, cos)) and not e.args[0].free_symbols and not is_special(e.args[0])

    def rewrite(e):
        related = _related(e.args[0], atoms)
        return e.func(related) if related is not None else e

    return sympy.sympify(expr).replace(generic, rewrite)

