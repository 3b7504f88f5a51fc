r"""The lecture's notation for printing: $s_{23}$, $c_{12}$, $\dot\theta_1$, ${}^if_i$.

This is the one place that calls a LaTeX printer: these functions take sympy expressions
and return strings, LaTeX for reports and JSON and plain Unicode text for the terminal and
feedback.  Sines and cosines of joint angles are abbreviated ($s_{23}$) for the angles the
robot's revolute joints have -- pass the robot, or a mapping {joint number: angle}.
Labels and formulas of steps are built from these in :mod:`kinsolve.present.labels`.

>>> import sympy
>>> t2, t3 = sympy.symbols("theta2 theta3")
>>> angles = {1: sympy.Symbol("theta1"), 2: t2, 3: t3}
>>> text(sympy.sin(t2 + t3) * 3 + sympy.cos(t2), angles)
'3·s23 + c2'
>>> latex(sympy.sin(t2 + t3) * 3, angles)
'3 s_{23}'
"""
from __future__ import annotations

import re
from typing import Mapping, NamedTuple

import sympy
from sympy.printing.latex import LatexPrinter
from sympy.printing.precedence import PRECEDENCE
from sympy.printing.str import StrPrinter

from ..model.joints import JointSymbol
from ..symbolic.constants import ConstantAngle

SUPERSCRIPT = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")
SUBSCRIPT = str.maketrans("0123456789-", "₀₁₂₃₄₅₆₇₈₉₋")
GREEK = {"theta": "θ", "alpha": "α", "omega": "ω", "tau": "τ", "phi": "φ", "psi": "ψ",
         "beta": "β", "gamma": "γ", "delta": "δ"}


class Formula(NamedTuple):
    """A formula (or label) in two spellings: LaTeX for reports and JSON, Unicode text for the terminal."""

    latex: str
    text: str


def sup(n) -> str:
    """A frame number as a Unicode superscript: ``sup(12)`` is ``¹²``."""
    return str(n).translate(SUPERSCRIPT)


def sub(n) -> str:
    """A frame or joint number as a Unicode subscript."""
    return str(n).translate(SUBSCRIPT)


def _angle_numbers(angles) -> dict:
    """{angle symbol: its joint number as text} from a robot or a mapping {joint number: angle}."""
    if hasattr(angles, "angles"):
        angles = angles.angles
    return {q: str(i) for i, q in (angles or {}).items()}


def _split_name(name: str) -> tuple[str, str]:
    """A plain symbol's letters and index: 'alpha2' -> ('alpha', '2'); 'l1' -> ('l', '1'); 'dx1' -> ('dx', '1')
    (a rate is a joint's symbol, never a name that looks like one)."""
    m = re.fullmatch(r"([A-Za-z]+?)(\d*)", name)
    return m.groups() if m else (name, "")


DOTS = ("", "\u0307", "\u0308")            # a joint symbol's derivative order: q, q̇ (dot), q̈ (two dots)
LATEX_DOTS = ("", "\\dot", "\\ddot")


def _joint_text(q: JointSymbol) -> str:
    """θ₁, θ̇₁, θ̈₁, d₃, ḋ₃, d̈₃: the joint's letter, a dot per derivative, the joint's number below."""
    return GREEK.get(q.joint_type.field, q.joint_type.field) + DOTS[q.order] + sub(q.joint)


def _joint_latex(q: JointSymbol) -> str:
    r"""``\theta_{1}``, ``\dot{\theta}_{1}``, ``\ddot{d}_{3}``."""
    letter = "\\" + q.joint_type.field if q.joint_type.field in GREEK else q.joint_type.field
    return (f"{LATEX_DOTS[q.order]}{{{letter}}}" if q.order else letter) + f"_{{{q.joint}}}"


def _split_coefficient(expr: sympy.Mul) -> tuple[sympy.Expr, sympy.Expr] | None:
    """(coefficient, rest) when a product has an irrational or compound number in front."""
    numeric = [a for a in expr.args if a.is_number]
    rest = [a for a in expr.args if not a.is_number]
    if not numeric or not rest:
        return None
    coeff = sympy.Mul(*numeric)
    if coeff.is_Rational:
        return None
    return coeff, sympy.Mul(*rest)


def _factor_rank(factor) -> tuple:
    """Order of factors in a printed product, as a sheet writes it: l2·c3, F1·l2·s3."""
    if factor.is_number:
        return (0, "")
    if factor.is_Symbol:
        return (1, factor.name)
    if isinstance(factor, (sympy.sin, sympy.cos)):
        return (2, sympy.default_sort_key(factor))
    return (3, sympy.default_sort_key(factor))


MAX_DECIMAL_DIGITS = 10     # a terminating fraction with more digits is shown as a fraction


def _decimal_coefficient(c) -> str | None:
    """A non-integer rational as a decimal of at most ``MAX_DECIMAL_DIGITS`` significant digits, else None."""
    shown = decimal(c)
    return shown if shown is not None and len(shown.lstrip("-0.").replace(".", "")) <= MAX_DECIMAL_DIGITS \
        else None


class _LecturePrinter:
    """Shared by the text and LaTeX printers: abbreviations, factor order, coefficient first; with
    ``decimals`` (a robot or problem that writes its numbers as decimals), terminating fractions as
    decimals: ``0.325·θ̇₁·s2``, not ``13·θ̇₁·s2/40``."""

    brackets = ("(", ")")
    times = "*"
    joint_numbers: dict = {}
    decimals = False

    def _print_Rational(self, expr, *args, **kwargs):
        shown = _decimal_coefficient(expr) if self.decimals else None
        return shown if shown is not None else super()._print_Rational(expr, *args, **kwargs)

    def _decimal_product(self, expr) -> str | None:
        """``0.325·θ̇₁·s2``: a product with a terminating fraction in front, when ``decimals``."""
        c, rest = expr.as_coeff_Mul()
        if not self.decimals or not c.is_Rational or c.is_Integer or rest == 1:
            return None
        shown = _decimal_coefficient(abs(c))
        if shown is None or any((f.is_Pow and f.exp.is_negative) or f.is_number for f in sympy.Mul.make_args(rest)):
            return None             # 7·√2/2, not 3.5·√2: a surd keeps its fraction
        factors = sorted(sympy.Mul.make_args(rest), key=_factor_rank)
        sums = [f for f in factors if f.is_Add]
        if c.q > 100 and len(sums) == 1:      # 0.0001·(203·s3 + 4318), nested: 0.0203·s3 + 0.4318, as written
            inner = sympy.Add(*(c * t for t in sums[0].args), evaluate=False)
            others = [f for f in factors if f is not sums[0]]
            return self._print(sympy.Mul(*others, inner, evaluate=False)) if others else self._print(inner)
        parts = [self.parenthesize(f, PRECEDENCE["Mul"], strict=True) for f in factors]
        return ("-" if c < 0 else "") + self.times.join([shown, *parts])

    def _abbreviation(self, f) -> str | None:
        if isinstance(f.args[0], ConstantAngle):        # s_{alpha2}: an atom's sine, as the legend defines it
            return self._print(f.args[0])
        terms = sympy.Add.make_args(f.args[0])
        if terms and all(t in self.joint_numbers for t in terms) and len(set(terms)) == len(terms):
            # s23 is sin(θ2 + θ3); where a joint is numbered 10 or more, s1_10 (s_{1,10}): never misread
            wide = any(len(n) > 1 for n in self.joint_numbers.values())
            return ("_" if wide else "").join(sorted((self.joint_numbers[t] for t in terms), key=int))
        return None

    def _difference(self, f, exp=None) -> str | None:
        r"""sin(θ₂ − θ₄) in the lecture's abbreviations, which name sums only: ``(s2·c4 - c2·s4)``
        -- sin(P − N) = sin P cos N − cos P sin N, cos(P − N) = cos P cos N + sin P sin N, P and N
        sums of joint angles (in brackets, so that it stays one factor of a product)."""
        terms = sympy.Add.make_args(f.args[0])
        plus = [t for t in terms if t in self.joint_numbers]
        minus = [-t for t in terms if -t in self.joint_numbers]
        if not plus or not minus or len(plus) + len(minus) != len(terms):
            return None
        P, N = sympy.Add(*plus), sympy.Add(*minus)
        if isinstance(f, sympy.sin):
            expanded = sympy.Add(sympy.Mul(sympy.sin(P), sympy.cos(N), evaluate=False),
                                 -sympy.Mul(sympy.cos(P), sympy.sin(N), evaluate=False), evaluate=False)
        else:
            expanded = sympy.Add(sympy.Mul(sympy.cos(P), sympy.cos(N), evaluate=False),
                                 sympy.Mul(sympy.sin(P), sympy.sin(N), evaluate=False), evaluate=False)
        shown = self.brackets[0] + self._print(expanded) + self.brackets[1]
        return shown + (f"^{{{exp}}}" if exp and self.times == " " else f"**{exp}" if exp else "")

    def _print_sin(self, expr, exp=None):
        digits = self._abbreviation(expr)
        if digits:
            return self._short("s", digits, exp)
        return self._difference(expr, exp) or self._function(expr, exp)

    def _print_cos(self, expr, exp=None):
        digits = self._abbreviation(expr)
        if digits:
            return self._short("c", digits, exp)
        return self._difference(expr, exp) or self._function(expr, exp)

    def _print_Mul(self, expr):
        written = self._decimal_product(expr)
        if written is not None:
            return written
        split = _split_coefficient(expr)
        if split is not None:
            coeff, rest = split
            head = self._print(coeff)
            if coeff.is_Add:
                head = self.brackets[0] + head + self.brackets[1]
            return head + self.times + self.parenthesize(rest, PRECEDENCE["Mul"], strict=True)
        c, rest = expr.as_coeff_Mul()
        factors = sympy.Mul.make_args(rest)
        if not c.is_Integer or any(f.is_Pow and f.exp.is_negative for f in factors) or len(factors) < 2:
            return super()._print_Mul(expr)
        parts = [self.parenthesize(f, PRECEDENCE["Mul"], strict=True) for f in sorted(factors, key=_factor_rank)]
        sign = "-" if c < 0 else ""
        head = [] if abs(c) == 1 else [self._print(abs(c))]
        return sign + self.times.join(head + parts)


class _TextPrinter(_LecturePrinter, StrPrinter):
    def _short(self, letter, digits, exp=None):
        return letter + digits

    def _function(self, expr, exp=None):
        return StrPrinter._print_Function(self, expr)

    def _print_Pi(self, expr):
        return "π"

    def _inverse(self, expr, name: str) -> str:
        return f"{name}({self._print(expr.args[0])})"

    def _print_acos(self, expr):
        """``arccos(-l1/l3)``, as the lecture writes it (the expression parser reads it too)."""
        return self._inverse(expr, "arccos")

    def _print_asin(self, expr):
        return self._inverse(expr, "arcsin")

    def _print_atan(self, expr):
        return self._inverse(expr, "arctan")

    def _print_Float(self, expr):
        """A computed number (a numeric lost direction, joint rates): kept to its last digit in
        the expression, shown as the numbers are (:func:`number`)."""
        return number(float(expr))

    def _print_Symbol(self, expr):
        """θ₁, θ̇₁, θ̈₁, d₃, ḋ₃ as the formulas write them (a joint's symbol from its joint and order, the
        index of a Greek name as a subscript); the other Latin names a file writes (a1, l2, F1) as
        written."""
        if isinstance(expr, JointSymbol):
            return _joint_text(expr)
        base, index = _split_name(expr.name)
        return GREEK[base] + sub(index) if base in GREEK else expr.name

    def _print_Intermediate(self, expr):
        """``u₁₂``: an intermediate quantity's number as a subscript."""
        return "u" + sub(expr.number)

    def _print_Pow(self, expr, rational=False):
        if expr.exp == sympy.S.Half:
            return "√" + (self._print(expr.base) if expr.base.is_Atom else self.parenthesize(expr.base, 60))
        return super()._print_Pow(expr, rational)


class _LatexPrinter(_LecturePrinter, LatexPrinter):
    brackets = (r"\left(", r"\right)")
    times = " "

    def _short(self, letter, digits, exp=None):
        r"""``s_{23}``, ``s_{1,10}`` for joints numbered 10 and more; ``s_{\alpha_{1}}`` for a constant angle."""
        shown = digits.replace("_", ",") if re.fullmatch(r"[0-9_]+", digits) else digits
        return f"{letter}_{{{shown}}}" + (f"^{{{exp}}}" if exp else "")

    def _function(self, expr, exp=None):
        r"""``\cos^{2}{\left(\theta_{2} - \theta_{4} \right)}`` (sympy's own form, without its
        dispatch back to ``_print_cos``)."""
        head = "\\" + expr.func.__name__ + (f"^{{{exp}}}" if exp else "")
        return f"{head}{{\\left({self._print(expr.args[0])} \\right)}}"

    def _print_Symbol(self, expr, style="plain"):
        if isinstance(expr, JointSymbol):
            return _joint_latex(expr)
        base, index = _split_name(expr.name)
        return ("\\" + base if base in GREEK else base) + (f"_{{{index}}}" if index else "")

    def _print_Intermediate(self, expr, style="plain"):
        return f"u_{{{expr.number}}}"

    def _print_Float(self, expr):
        return number_latex(float(expr))


def _printer(cls, angles, settings: dict):
    printer = cls(settings)
    printer.joint_numbers = _angle_numbers(angles)
    printer.decimals = bool(getattr(angles, "decimals", False))
    return printer


def text(expr, angles: "Mapping[int, sympy.Symbol] | object" = None) -> str:
    """One-line Unicode text of an expression in lecture notation (``·`` for products); ``angles``:
    the robot, or {joint number: angle}, whose sines and cosines are abbreviated."""
    s = _printer(_TextPrinter, angles, {"order": None}).doprint(sympy.sympify(expr))
    return s.replace("**", "^").replace("*", "·")


def latex(expr, angles: "Mapping[int, sympy.Symbol] | object" = None) -> str:
    r"""LaTeX of an expression or matrix in lecture notation (matrices as ``pmatrix``)."""
    printer = _printer(_LatexPrinter, angles, {"mat_delim": "(", "mat_str": "matrix", "inv_trig_style": "full"})
    return printer.doprint(expr).replace(r"\left(\begin{matrix}", r"\begin{pmatrix}") \
        .replace(r"\end{matrix}\right)", r"\end{pmatrix}")


def number(x: float | None, digits: int = 6) -> str:
    """A float as the terminal shows it: up to ``digits`` significant digits, no ``-0``."""
    if x is None:
        return "—"
    if abs(x) < 10 ** -(digits + 3):
        x = 0.0
    s = f"{x:.{digits}g}"
    return "0" if s in ("-0", "0") else s


def number_latex(x: float) -> str:
    r"""A float in LaTeX, rounded as :func:`number` rounds it.

    >>> number_latex(18.70710678), number_latex(-2.5e-07)
    ('18.7071', '-2.5 \\times 10^{-7}')
    """
    shown = number(x)
    if "e" not in shown:
        return shown
    mantissa, exponent = shown.split("e")
    return f"{mantissa} \\times 10^{{{int(exponent)}}}"


def entries_text(parts, shape: tuple[int, int]) -> str:
    """A quantity's entries (texts, row by row) on one line: a scalar as it is, a vector ``(a, b, c)``,
    a matrix ``[a, b; c, d]``.

    >>> entries_text(["1"], (1, 1)), entries_text(["a", "b"], (2, 1)), entries_text(["a", "b", "c", "d"], (2, 2))
    ('1', '(a, b)', '[a, b; c, d]')
    """
    parts, (rows, cols) = list(parts), shape
    if (rows, cols) == (1, 1):
        return parts[0]
    if cols == 1:
        return "(" + ", ".join(parts) + ")"
    return "[" + "; ".join(", ".join(parts[i * cols:(i + 1) * cols]) for i in range(rows)) + "]"


def frame_label(symbol: str, frame: int | str, index: int | str | None = None) -> tuple[str, str]:
    r"""A quantity in a frame: ('{}^{3}f_{3}', '³f₃') for ``frame_label('f', 3)``.

    >>> frame_label("n", 2)
    ('{}^{2}n_{2}', '²n₂')
    """
    index = frame if index is None else index
    greek = {"omega": r"\omega", "tau": r"\tau"}
    tex = f"{{}}^{{{frame}}}{greek.get(symbol, symbol)}_{{{index}}}"
    txt = str(frame).translate(SUPERSCRIPT) + GREEK.get(symbol, symbol) + str(index).translate(SUBSCRIPT)
    return tex, txt


def coefficient(k) -> tuple[str, str]:
    r"""A number written in front of a quantity, as (LaTeX, text): nothing for 1, a sign for -1.

    >>> coefficient(1), coefficient(-1), coefficient(2), coefficient(sympy.Rational(-1, 2))
    (('', ''), ('-', '-'), ('2\\,', '2·'), ('- \\frac{1}{2}\\,', '-1/2·'))
    """
    k = sympy.sympify(k)
    if k == 1:
        return "", ""
    if k == -1:
        return "-", "-"
    return latex(k) + r"\,", text(k) + "·"


def angle_text(angle) -> str:
    """An angle for display: constant multiples of pi in degrees (``90°``), else as text.

    >>> angle_text(sympy.pi/4), angle_text(sympy.Symbol("theta2") - sympy.pi/2), angle_text(0)
    ('45°', 'θ₂ - 90°', '0')
    >>> angle_text(-sympy.pi * 5839 / 36000), angle_text(sympy.pi / 7), angle_text(sympy.Rational(1, 2))
    ('-29.195°', '180/7°', '0.5 rad')
    """
    angle = sympy.sympify(angle)
    if angle == 0:
        return "0"
    if angle.free_symbols:
        var, const = angle.as_independent(*angle.free_symbols, as_Add=True)[::-1]
        if const == 0:
            return text(var)
        sign = "-" if const.could_extract_minus_sign() else "+"
        return f"{text(var)} {sign} {angle_text(abs(const))}"
    degrees = sympy.nsimplify(angle * 180 / sympy.pi)
    if degrees.is_Rational:
        return f"{length_text(degrees)}°"      # -29.195°, not -5839/200°
    written = decimal(angle) or (str(angle) if angle.is_Integer else None)
    return f"{written} rad" if written else text(angle)


def decimal(value) -> str | None:
    """A terminating fraction as the decimal a file writes for it (``0.4318``), else None.

    Numbers are exact inside (a decimal a file writes becomes a fraction); a value shown to the
    reader -- a parameter, a DH entry, a configuration -- is shown as the decimal again.

    >>> decimal(sympy.Rational(2159, 5000)), decimal(sympy.Rational(4, 5)), decimal(sympy.Rational(1, 3)), decimal(3)
    ('0.4318', '0.8', None, None)
    """
    value = sympy.sympify(value)
    if not (value.is_Rational and not value.is_Integer):
        return None
    q, places = int(value.q), 0
    for prime in (2, 5):
        while q % prime == 0:
            q //= prime
            places += 1
    if q != 1:
        return None
    return f"{sympy.Float(value, places + len(str(abs(value.p))) + 1):f}".rstrip("0").rstrip(".")


def length_text(value) -> str:
    """A value for display: a terminating decimal fraction as a decimal (0.4318), else as text.

    >>> length_text(sympy.Rational(4318, 10000)), length_text(sympy.sqrt(2)), length_text(sympy.Rational(1, 3))
    ('0.4318', '√2', '1/3')
    """
    return decimal(value) or text(value)


def value_latex(value) -> str:
    r"""A value in LaTeX: a terminating decimal fraction as a decimal (``0.4318``), else :func:`latex`.

    >>> value_latex(sympy.Rational(3001, 20000)), value_latex(sympy.Rational(1, 3))
    ('0.15005', '\\frac{1}{3}')
    """
    return decimal(value) or latex(value)


# -- ASCII notation, for an output that cannot encode the lecture's symbols -------------------
_ASCII_SUPERSCRIPTS = dict(zip("⁰¹²³⁴⁵⁶⁷⁸⁹⁻⁺ⁱʲᵏᵀᵐᵉᵃʷⁿ", "0123456789-+ijkTmeawn"))
_ASCII_SUBSCRIPTS = dict(zip("₀₁₂₃₄₅₆₇₈₉₋₊ᵢⱼₖₑₙₘₐ", "0123456789-+ijkenma"))
_ASCII_GREEK = {**{v: k for k, v in GREEK.items()}, "σ": "sigma", "π": "pi", "λ": "lambda", "µ": "mu",
                "μ": "mu", "ε": "epsilon", "Δ": "Delta", "Σ": "Sigma", "ρ": "rho"}
_ASCII_SIGNS = {"·": "*", "×": "x", "—": "-", "–": "-", "−": "-", "…": "...", "≤": "<=", "≥": ">=",
                "≠": "!=", "≈": "~", "±": "+/-", "√": "sqrt", "→": "->", "⇒": "=>", "°": " deg", "∂": "d",
                "ẑ": "zhat", "ŷ": "yhat", "\u0302": "hat", "ẋ": "dx", "ẏ": "dy", "ż": "dz", "ḋ": "dd",
                "⊙": "(.)", "⊗": "(x)", "○": "o", "□": "[]", "✓": "ok", "✗": "x", "‖": "||", "ᵀ": "^T",
                "“": '"', "”": '"', "‘": "'", "’": "'", "\u00a0": " "}
_ROOT_OF_ATOM = re.compile(r"√(\d+|[A-Za-z]\w*)")      # √2 -> sqrt(2); √(…) -> sqrt(…)
_JOINT_INDEXED = {"θ", "τ", "d", "ḋ", "ẋ", "ẏ", "ż"}   # their number subscript is a joint's: theta1, tau1, d3, dd3
_ASCII_DOTS = {DOTS[1]: "d", DOTS[2]: "dd"}   # a dot or two above: a rate or an acceleration, named as in files


def _intermediate_u(text_: str, i: int) -> bool:
    """Whether the ``u`` at ``i`` is an intermediate quantity's (``u₁₂``, written ``u12`` as its
    name is), not an offset's (``⁰u₁``, framed) nor a letter of a word."""
    before = text_[i - 1] if i else ""
    return not (before in _ASCII_SUPERSCRIPTS or before.isalnum() or before == "_")


def ascii_notation(text_: str) -> str:
    """The lecture's Unicode notation in ASCII, for an output that cannot encode it: ``θ̇₁`` is
    ``dtheta1`` and ``θ̈₁`` ``ddtheta1`` (the names of the rate and the acceleration in a problem
    file), ``τ₁`` ``tau1``, ``³n₃`` ``^3n_3``,
    ``³₄R`` ``^3_4R``, ``·`` ``*``; anything else that is not ASCII becomes its closest ASCII
    letters (NFKD) or ``?``.

    >>> ascii_notation("³n₃ = ³₄R·⁴n₄ + ³P₄ × ³f₃, τ₁ = θ̇₁·√2, θ2 = 90°")
    '^3n_3 = ^3_4R*^4n_4 + ^3P_4 x ^3f_3, tau1 = dtheta1*sqrt(2), theta2 = 90 deg'
    >>> ascii_notation("⁰ω₁ = ⁰ω₀ + θ̇₁·⁰ẑ₀, ḋ₃, J⁻¹, Rᵀ")
    '^0omega_1 = ^0omega_0 + dtheta1*^0zhat_0, dd3, J^-1, R^T'
    >>> ascii_notation("τ₁ = a₁·θ̈₁ + m·d̈₃")
    'tau1 = a_1*ddtheta1 + m*ddd3'
    >>> ascii_notation("¹v₂ = ¹v₁ + ¹ω₂ × ¹u₂, θ̇₁·u₁₂ + u₃")     # an intermediate: u12, its name
    '^1v_2 = ^1v_1 + ^1omega_2 x ^1u_2, dtheta1*u12 + u3'
    """
    import unicodedata
    text_ = _ROOT_OF_ATOM.sub(r"sqrt(\1)", text_)
    out, i, joint_indexed = [], 0, False
    while i < len(text_):
        ch = text_[i]
        table = _ASCII_SUPERSCRIPTS if ch in _ASCII_SUPERSCRIPTS else _ASCII_SUBSCRIPTS \
            if ch in _ASCII_SUBSCRIPTS else None
        if table is not None:
            j = i
            while j < len(text_) and text_[j] in table:
                j += 1
            digits = all(c in "₀₁₂₃₄₅₆₇₈₉" for c in text_[i:j])
            mark = "^" if table is _ASCII_SUPERSCRIPTS else "" if joint_indexed and digits else "_"
            out.append(mark + "".join(table[c] for c in text_[i:j]))
            i, joint_indexed = j, False
            continue
        dots = _ASCII_DOTS.get(text_[i + 1:i + 2], "")
        if ch.isascii():
            shown = ch
        elif ch in _ASCII_GREEK or ch in _ASCII_SIGNS:
            shown = _ASCII_GREEK.get(ch) or _ASCII_SIGNS[ch]
        else:
            shown = unicodedata.normalize("NFKD", ch).encode("ascii", "ignore").decode() or "?"
        out.append(dots + shown)
        joint_indexed = bool(dots) or ch in _JOINT_INDEXED or ch == "u" and _intermediate_u(text_, i)
        i += 2 if dots else 1
    return "".join(out)
