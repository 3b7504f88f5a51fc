"""The whitelist parser: user text to exact sympy expressions, without ``eval``.

Text from robot and problem files (and, later, untrusted student submissions)
is tokenized by hand and parsed by recursive descent with loops for the binary
chains; sympy objects are built directly, so nothing is ever evaluated as
Python and decimals stay exact rationals.  Grammar (loosest binding first)::

    expression := term (('+' | '-') term)*
    term       := unary (('*' | '/') unary)*
    unary      := ('+' | '-')* power
    power      := primary (('^' | '**') ('+' | '-')* primary)*   # right-assoc
    primary    := atom [unit]                  # unit: 'deg' | '°' | 'rad'
    atom       := number | name | 'π' | function '(' expression (',' expression)* ')'
                | '(' expression ')'
    number     := digits ['.' digits] [('e' | 'E') ['+' | '-'] digits]   (or '.5'; decimal only:
                                                                    '0x1F', '0o17', '0b101' are refused)
    name       := [A-Za-z_][A-Za-z_0-9]*

So ``-x^2`` is ``-(x^2)``, ``2^-1`` is ``1/2`` and ``2^3^2`` is ``2^9``.  There
is no implicit multiplication (``2x`` is an error) except the postfix angle
units.  Names come from a mapping; ``pi``/``π`` is the only constant; with
``joint_angles`` the lecture abbreviations ``s23``/``C4`` mean
``sin(theta2 + theta3)``/``cos(theta4)``.  Budgets (:class:`Limits`) bound
length, nesting, size and the digits of numbers computed while building, so
hostile text fails fast.  Every failure is an :class:`ExpressionError` whose
``reason`` is one of: ``type``, ``too_long``, ``too_big``, ``too_deep``,
``too_large``, ``syntax``, ``bad_name``, ``unknown_name``, ``not_callable``,
``arity``, ``division_by_zero``, ``not_finite``, ``angle_unit``,
``evaluation`` (sympy itself failed).
"""
from __future__ import annotations

import difflib
import math
import re
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import NamedTuple, NoReturn

import sympy

from ..errors import ExpressionError

__all__ = ["DEFAULT_LIMITS", "FUNCTIONS", "Function", "Limits", "RESERVED_NAMES",
           "identifiers", "parse_angle", "parse_expression"]


@dataclass(frozen=True)
class Limits:
    """Budgets that keep hostile text cheap to refuse."""

    max_length: int = 2000         # characters of text
    max_depth: int = 50            # nesting of parentheses/unary/calls/power chains
    max_nodes: int = 1000          # tokens
    max_digits: int = 60           # digits of one numeric literal
    max_result_digits: int = 2000  # estimated digits of a number computed while building


DEFAULT_LIMITS = Limits()

_MAX_SYMBOLIC_EXPONENT = 1000  # |n| above this on a non-rational base: expansions explode
_MAX_ROOT_DIGITS = 100         # digits of a number under a fractional power (sympy factors it)
_BITS_PER_DIGIT = 100000 / 30103
_NOT_FINITE = (sympy.zoo, sympy.nan, sympy.oo, -sympy.oo)
_INVERSE_TRIG = (sympy.asin, sympy.acos, sympy.atan, sympy.atan2)


class Function(NamedTuple):
    """A whitelisted function: its argument count, builder and power guard."""

    arity: int
    build: Callable[..., sympy.Expr]
    powers: Callable[[tuple], Iterable[tuple]] = lambda args: ()  # (base, exp) it computes


def _exp_powers(args: tuple) -> Iterable[tuple]:
    """``exp(c*log(b) + ...)`` evaluates to ``b**c``: report those powers."""
    for term in sympy.Add.make_args(args[0]):
        coeff, rest = term.as_coeff_Mul()
        if isinstance(rest, sympy.log):
            yield rest.args[0], coeff


FUNCTIONS: Mapping[str, Function] = MappingProxyType({
    "sqrt": Function(1, sympy.sqrt, lambda args: [(args[0], sympy.S.Half)]),
    "sin": Function(1, sympy.sin), "cos": Function(1, sympy.cos), "tan": Function(1, sympy.tan),
    "asin": Function(1, sympy.asin), "acos": Function(1, sympy.acos),
    "atan": Function(1, sympy.atan), "atan2": Function(2, sympy.atan2),
    "arcsin": Function(1, sympy.asin), "arccos": Function(1, sympy.acos), "arctan": Function(1, sympy.atan),
    "exp": Function(1, sympy.exp, _exp_powers), "log": Function(1, sympy.log),
    "abs": Function(1, sympy.Abs), "deg": Function(1, lambda x: x * sympy.pi / 180),
})
RESERVED_NAMES = frozenset(FUNCTIONS) | {"pi", "deg", "rad"}
ANGLE_UNITS = ("deg", "rad")       # a misspelt one after a number ('30 degrees') is suggested

_TOKEN_RE = re.compile(r"""
    (?P<ws>[ \t\r\n]+)
  | (?P<based>0[xXoObB][0-9A-Za-z_]*)
  | (?P<num>(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)
  | (?P<name>[A-Za-z_][A-Za-z_0-9]*)
  | (?P<op>\*\*|[-+*/^(),°π])
""", re.VERBOSE)
_ABBREVIATION_RE = re.compile(r"([scSC])([0-9]+(?:_[0-9]+)*)")


class _Token(NamedTuple):
    kind: str   # 'num', 'name', 'op' or 'end'
    text: str
    pos: int
    value: sympy.Rational | None = None


def _fail(what: str, reason: str, position: int | None = None) -> NoReturn:
    raise ExpressionError(what, reason=reason, position=position)


def _fragment(text: str, pos: int | None = None) -> str:
    """The text (or a window of about 40 characters around ``pos``), quoted."""
    if len(text) <= 40:
        return repr(text)
    start = 0 if pos is None else max(0, min(pos - 20, len(text) - 40))
    end = "..." if start + 40 < len(text) else ""
    return repr(("..." if start else "") + text[start:start + 40] + end)


def _at(text: str, pos: int) -> str:
    return f"at position {pos} in {_fragment(text, pos)}"


def _bits(r: sympy.Expr) -> tuple[int, int]:
    """floor(log2) of a rational's numerator magnitude and denominator (else 0, 0)."""
    if not isinstance(r, sympy.Rational) or r.p == 0:
        return 0, 0
    return abs(r.p).bit_length() - 1, r.q.bit_length() - 1


_BASES = {"x": "hexadecimal", "o": "octal", "b": "binary"}


def _digits(count: int, limits: Limits, about: str = "", what: str = "a number") -> str:
    """``a number of 4,002 digits: numbers of at most 60 digits are read`` (the digits are never printed)."""
    return f"{what} of {about}{count:,} digits: numbers of at most {limits.max_digits} digits are read"


def _number(text: str, tok: str, pos: int, limits: Limits) -> sympy.Rational:
    """The exact value of a numeric literal, refusing oversized ones."""
    mantissa, _, exponent = tok.lower().partition("e")
    whole, _, frac = mantissa.partition(".")
    if len(whole) + len(frac) > limits.max_digits:
        _fail(f"{_digits(len(whole) + len(frac), limits)} ({_at(text, pos)})", "too_large", pos)
    shift = 0
    if exponent:
        if len(exponent.lstrip("+-").lstrip("0")) > 9 or abs(int(exponent)) > limits.max_result_digits:
            _fail(f"number exponent too large {_at(text, pos)}", "too_large", pos)
        shift = int(exponent)
    shift -= len(frac)
    digits = int(whole + frac or "0")
    if shift >= 0:
        return sympy.Integer(digits * 10 ** shift)
    return sympy.Rational(digits, 10 ** -shift)


def _tokenize(text: str, limits: Limits) -> list[_Token]:
    """Split ``text`` into tokens (whitespace dropped), ending with an 'end' token."""
    tokens: list[_Token] = []
    pos = 0
    while pos < len(text):
        match = _TOKEN_RE.match(text, pos)
        if match is None:
            _fail(f"unexpected character {text[pos]!r} {_at(text, pos)}", "syntax", pos)
        kind, tok = match.lastgroup, match.group()
        if kind == "based":
            _fail(f"{_BASES[tok[1].lower()]} integer {_fragment(tok)} {_at(text, pos)}: write numbers in decimal",
                  "syntax", pos)
        if kind != "ws":
            if len(tokens) >= limits.max_nodes:
                _fail(f"more than {limits.max_nodes} tokens in {_fragment(text)}", "too_big", pos)
            value = _number(text, tok, pos, limits) if kind == "num" else None
            tokens.append(_Token(kind, tok, pos, value))
        pos = match.end()
    tokens.append(_Token("end", "", len(text)))
    return tokens


def _source(text: object, limits: Limits) -> str | sympy.Integer:
    """Check the input's type and length; a Python int becomes an Integer at once."""
    if isinstance(text, bool) or not isinstance(text, (str, int, float)):
        _fail(f"expected text or a number, got {type(text).__name__}", "type")
    if isinstance(text, int):
        if abs(text).bit_length() > limits.max_digits * _BITS_PER_DIGIT:   # never converted to text
            digits = int(abs(text).bit_length() * 30103 // 100000) + 1
            _fail(_digits(digits, limits, "about ", "an integer"), "too_large")
        return sympy.Integer(int(text))
    if isinstance(text, float):
        if not math.isfinite(text):
            _fail(f"number {text!r} is not finite", "not_finite")
        text = repr(float(text))
    if len(text) > limits.max_length:
        _fail(f"text of {len(text)} characters is longer than {limits.max_length}: "
              f"{_fragment(text, 0)}", "too_long", limits.max_length)
    return str(text)


class _Parser:
    """Recursive descent over a token list; builds sympy objects as it goes."""

    def __init__(self, text: str, tokens: list[_Token], names: Mapping[str, sympy.Basic],
                 joint_angles: Mapping[int, sympy.Basic] | None, limits: Limits) -> None:
        self.text, self.tokens, self.names = text, tokens, names
        self.joints, self.limits = joint_angles, limits
        self.k = 0
        self.depth = 0
        self.used_unit = False

    # -- token helpers -------------------------------------------------------
    def _peek(self) -> _Token:
        return self.tokens[self.k]

    def _take(self) -> _Token:
        tok = self.tokens[self.k]
        self.k = min(self.k + 1, len(self.tokens) - 1)
        return tok

    @staticmethod
    def _is(tok: _Token, *ops: str) -> bool:
        return tok.kind == "op" and tok.text in ops

    def _enter(self, tok: _Token) -> None:
        self.depth += 1
        if self.depth > self.limits.max_depth:
            _fail(f"nesting deeper than {self.limits.max_depth} {_at(self.text, tok.pos)}",
                  "too_deep", tok.pos)

    def _unexpected(self, tok: _Token) -> None:
        if tok.kind == "end":
            _fail(f"unexpected end of text {_at(self.text, tok.pos)}", "syntax", tok.pos)
        what = {"num": "number ", "name": "name "}.get(tok.kind, "")
        hint = ""
        starts_operand = tok.kind in ("num", "name") or self._is(tok, "(", "π")
        unit = difflib.get_close_matches(tok.text.lower(), ANGLE_UNITS, n=1, cutoff=0.5) \
            if tok.kind == "name" and len(tok.text) >= 3 else []
        if self.k > 1 and unit and self.tokens[self.k - 2].kind in ("num", "op") \
                and not self._is(self.tokens[self.k - 2], *"+-*/^(,", "**"):
            written = self.text[:tok.pos] + unit[0] + self.text[tok.pos + len(tok.text):]
            hint = f" (did you mean {written.strip()!r}? the angle units are deg, ° and rad)"
        elif self.k > 1 and starts_operand and not self._is(self.tokens[self.k - 2], *"+-*/^(,", "**"):
            hint = " (implicit multiplication is not allowed: write '*')"
        elif self._is(tok, ","):
            hint = " (commas only separate function arguments)"
        _fail(f"unexpected {what}{tok.text!r} {_at(self.text, tok.pos)}{hint}", "syntax", tok.pos)

    def _expect_close(self, opener: _Token) -> None:
        tok = self._take()
        if self._is(tok, ")"):
            return
        if tok.kind == "end":
            _fail(f"unbalanced parentheses: '(' at position {opener.pos} is never closed "
                  f"in {_fragment(self.text, opener.pos)}", "syntax", opener.pos)
        self._unexpected(tok)

    # -- grammar -------------------------------------------------------------
    def parse(self) -> sympy.Expr:
        if self._peek().kind == "end":
            _fail("empty expression", "syntax", 0)
        value = self.expression()
        tok = self._take()
        if tok.kind != "end":
            if self._is(tok, ")"):
                _fail(f"unbalanced parentheses: unmatched ')' {_at(self.text, tok.pos)}",
                      "syntax", tok.pos)
            self._unexpected(tok)
        self._check_finite(value, 0)
        return value

    def expression(self) -> sympy.Expr:
        start = self._peek().pos
        terms = [self.term()]
        while self._is(self._peek(), "+", "-"):
            op = self._take()
            term = self.term()
            terms.append(term if op.text == "+" else -term)
        if len(terms) == 1:
            return terms[0]
        coeffs = [_bits(t.as_coeff_Mul()[0]) for t in terms]
        bits = max(p for p, _ in coeffs) + sum(q for _, q in coeffs) + len(terms).bit_length()
        self._check_bits(bits, start)
        return sympy.Add(*terms)

    def term(self) -> sympy.Expr:
        start = self._peek().pos
        factors = [self.unary()]
        while self._is(self._peek(), "*", "/"):
            op = self._take()
            factor = self.unary()
            if op.text == "/":
                if factor.is_zero:
                    _fail(f"division by zero {_at(self.text, op.pos)}", "division_by_zero", op.pos)
                factor = sympy.Pow(factor, -1)
            factors.append(factor)
        if len(factors) == 1:
            return factors[0]
        self._check_bits(sum(sum(_bits(f.as_coeff_Mul()[0])) for f in factors), start)
        return sympy.Mul(*factors)

    def _signs(self) -> bool:
        """Consume a run of unary signs; True when they make a negation."""
        negative = False
        while self._is(self._peek(), "+", "-"):
            tok = self._take()
            self._enter(tok)
            negative ^= tok.text == "-"
        return negative

    def unary(self) -> sympy.Expr:
        saved = self.depth
        negative = self._signs()
        value = self.power()
        self.depth = saved
        return -value if negative else value

    def power(self) -> sympy.Expr:
        saved = self.depth
        operands, signs, carets = [self.primary()], [False], []
        while self._is(self._peek(), "^", "**"):
            carets.append(self._take())
            self._enter(carets[-1])
            signs.append(self._signs())
            operands.append(self.primary())
        self.depth = saved
        value = -operands[-1] if signs[-1] else operands[-1]
        for i in range(len(carets) - 1, -1, -1):   # right-associative fold
            value = self._pow(operands[i], value, carets[i])
            if i and signs[i]:
                value = -value
        return value

    def primary(self) -> sympy.Expr:
        value = self.atom()
        tok = self._peek()
        if self._is(tok, "°") or (tok.kind == "name" and tok.text in ("deg", "rad")):
            self._take()
            self.used_unit = True
            if tok.text != "rad":
                value = value * sympy.pi / 180
        return value

    def atom(self) -> sympy.Expr:
        tok = self._take()
        if tok.kind == "num":
            return tok.value
        if tok.kind == "name":
            return self._name(tok)
        if self._is(tok, "π"):
            return sympy.pi
        if self._is(tok, "("):
            saved = self.depth
            self._enter(tok)
            value = self.expression()
            self._expect_close(tok)
            self.depth = saved
            return value
        self._unexpected(tok)

    # -- names and calls -----------------------------------------------------
    def _name(self, tok: _Token) -> sympy.Expr:
        name = tok.text
        if name.startswith("_"):
            _fail(f"name {name!r} starting with '_' is not allowed {_at(self.text, tok.pos)}",
                  "bad_name", tok.pos)
        if self._is(self._peek(), "("):
            return self._call(tok)
        if name in self.names:
            return self._lookup(tok)
        if name == "pi":
            return sympy.pi
        if self.joints is not None and _ABBREVIATION_RE.fullmatch(name):
            return self._abbreviation(tok)
        if name in FUNCTIONS:
            _fail(f"function {name!r} must be called with parentheses, e.g. '{name}(x)' "
                  f"{_at(self.text, tok.pos)}", "syntax", tok.pos)
        _fail(self._unknown_message(name), "unknown_name", tok.pos)

    def _lookup(self, tok: _Token) -> sympy.Expr:
        value = self.names[tok.text]
        if isinstance(value, int) and not isinstance(value, bool):
            value = sympy.Integer(value)
        if not isinstance(value, sympy.Expr):
            _fail(f"name {tok.text!r} does not stand for a scalar expression "
                  f"(got {type(value).__name__})", "type", tok.pos)
        return value

    def _unknown_message(self, name: str) -> str:
        known = sorted({k for k in self.names if isinstance(k, str) and not k.startswith("_")}
                       | {"pi"})
        listed = ", ".join(known[:10]) + (", ..." if len(known) > 10 else "")
        if self.joints:
            joints = ", ".join(str(j) for j in sorted(self.joints))
            listed += f"; abbreviations s<joints>/c<joints> for joints {joints}"
        close = difflib.get_close_matches(name, known, n=2, cutoff=0.6)
        hint = ("; did you mean " + " or ".join(repr(c) for c in close) + "?") if close else ""
        return f"unknown name {name!r}{hint} (known: {listed})"

    def _abbreviation(self, tok: _Token) -> sympy.Expr:
        """``s23`` -> sin(theta2 + theta3), ``C4`` -> cos(theta4); on an arm with a joint numbered 10 or
        more, the joints of a sum are separated by ``_`` (``s1_10``) and ``s12`` is sin(theta12)."""
        letter, digits = tok.text[0].lower(), tok.text[1:]
        if "_" in digits:
            joints = [int(d) for d in digits.split("_")]
        elif self.joints and max(self.joints) >= 10:
            joints = [int(digits)]
        else:
            joints = [int(d) for d in digits]
        for j in joints:
            if j not in self.joints:
                have = ", ".join(str(i) for i in sorted(self.joints))
                _fail(f"abbreviation {tok.text!r}: joint {j} has no angle (joints: {have})",
                      "unknown_name", tok.pos)
            if joints.count(j) > 1:
                _fail(f"abbreviation {tok.text!r} repeats joint {j}", "unknown_name", tok.pos)
        angle = sympy.Add(*(self.joints[j] for j in joints))
        return sympy.sin(angle) if letter == "s" else sympy.cos(angle)

    def _call(self, name_tok: _Token) -> sympy.Expr:
        function = FUNCTIONS.get(name_tok.text)
        if function is None:
            _fail(f"{name_tok.text!r} is not a function (functions: {', '.join(sorted(FUNCTIONS))}) "
                  f"{_at(self.text, name_tok.pos)}", "not_callable", name_tok.pos)
        opener = self._take()
        saved = self.depth
        self._enter(opener)
        args = []
        if not self._is(self._peek(), ")"):
            args.append(self.expression())
            while self._is(self._peek(), ","):
                self._take()
                args.append(self.expression())
        self._expect_close(opener)
        self.depth = saved
        if len(args) != function.arity:
            plural = "" if function.arity == 1 else "s"
            _fail(f"{name_tok.text}() takes {function.arity} argument{plural}, got {len(args)} "
                  f"{_at(self.text, name_tok.pos)}", "arity", name_tok.pos)
        if name_tok.text == "deg":
            self.used_unit = True
        for base, exponent in function.powers(tuple(args)):
            self._check_power(base, exponent, name_tok)
        value = function.build(*args)
        self._check_finite(value, name_tok.pos)
        return value

    # -- budgets and checks --------------------------------------------------
    def _pow(self, base: sympy.Expr, exponent: sympy.Expr, caret: _Token) -> sympy.Expr:
        if base.is_zero and exponent.is_extended_negative:
            _fail(f"division by zero (0 to a negative power) {_at(self.text, caret.pos)}",
                  "division_by_zero", caret.pos)
        self._check_power(base, exponent, caret)
        value = sympy.Pow(base, exponent)
        if isinstance(value, sympy.Pow) and isinstance(value.exp, sympy.Rational) \
                and abs(value.exp) > _MAX_SYMBOLIC_EXPONENT:
            _fail(f"exponent {value.exp} too large {_at(self.text, caret.pos)}", "too_large", caret.pos)
        self._check_finite(value, caret.pos)
        return value

    def _check_power(self, base: sympy.Expr, exponent: sympy.Expr, tok: _Token) -> None:
        """Refuse ``base**exponent`` when sympy would compute something huge."""
        if not isinstance(exponent, sympy.Rational):
            return  # symbolic or irrational exponents stay unevaluated
        where = _at(self.text, tok.pos)
        if not isinstance(base, sympy.Rational) and abs(exponent) > _MAX_SYMBOLIC_EXPONENT:
            _fail(f"exponent {exponent} too large {where}", "too_large", tok.pos)
        atoms = [a for a in base.atoms(sympy.Rational) if abs(a.p) != 1 or a.q != 1]
        if not exponent.is_Integer and any(max(_bits(a)) > _MAX_ROOT_DIGITS * _BITS_PER_DIGIT
                                           for a in atoms):
            _fail(f"number under a root too large {where}", "too_large", tok.pos)
        millibits = sum(math.ceil(1000 * math.log2(max(abs(a.p), a.q))) for a in atoms)
        # estimated result bits = bits * |p/q|, compared in exact integers
        if millibits * abs(exponent.p) * 30103 > \
                self.limits.max_result_digits * 100_000_000 * exponent.q:
            _fail(f"power would have more than {self.limits.max_result_digits} digits {where}",
                  "too_large", tok.pos)

    def _check_bits(self, bits: int, pos: int) -> None:
        if bits > self.limits.max_result_digits * _BITS_PER_DIGIT:
            _fail(f"number would have more than {self.limits.max_result_digits} digits "
                  f"{_at(self.text, pos)}", "too_large", pos)

    def _check_finite(self, value: sympy.Expr, pos: int) -> None:
        if value.has(*_NOT_FINITE):
            _fail(f"result is not finite ({value}) {_at(self.text, pos)}", "not_finite", pos)


def _parse(text: str | int | float, names: Mapping[str, sympy.Basic] | None,
           joint_angles: Mapping[int, sympy.Symbol] | None,
           limits: Limits) -> tuple[sympy.Expr, bool, str]:
    """Parse; return the expression, whether a unit was used, and the source text."""
    source = _source(text, limits)
    if isinstance(source, sympy.Integer):
        return source, False, str(source)
    if names is not None and not isinstance(names, Mapping):
        _fail(f"names must be a mapping, got {type(names).__name__}", "type")
    parser = _Parser(source, _tokenize(source, limits), names or {}, joint_angles, limits)
    try:
        return parser.parse(), parser.used_unit, source
    except ExpressionError:
        raise
    except RecursionError:
        _fail(f"nesting too deep in {_fragment(source)}", "too_deep")
    except MemoryError:
        _fail(f"expression too large: {_fragment(source)}", "too_large")
    except Exception as exc:  # sympy failing on odd input must not escape as-is
        _fail(f"cannot evaluate {_fragment(source)}: {type(exc).__name__}", "evaluation")


def parse_expression(text: str | int | float, names: Mapping[str, sympy.Basic] | None = None, *,
                     joint_angles: Mapping[int, sympy.Symbol] | None = None,
                     limits: Limits = DEFAULT_LIMITS) -> sympy.Expr:
    """Parse ``text`` into an exact sympy expression (see the module docstring).

    >>> import sympy
    >>> t2, t3 = sympy.symbols("theta2 theta3")
    >>> parse_expression("0.4318*c23 - 2^-1", {"theta2": t2}, joint_angles={2: t2, 3: t3})
    2159*cos(theta2 + theta3)/5000 - 1/2
    >>> parse_expression(0.1), parse_expression("-2^2"), parse_expression("90 deg")
    (1/10, -4, pi/2)
    >>> parse_expression("2x")
    Traceback (most recent call last):
    ...
    kinsolve.errors.ExpressionError: unexpected name 'x' at position 1 in '2x' (implicit multiplication is not allowed: write '*')
    """
    return _parse(text, names, joint_angles, limits)[0]


def _unit_hint(source: str) -> str:
    tokens = _TOKEN_RE.fullmatch(source.strip())
    number = source.strip() if tokens and tokens.lastgroup == "num" else "1.2"
    return f"'{number} rad'"


def parse_angle(text: str | int | float, names: Mapping[str, sympy.Basic] | None = None, *,
                joint_angles: Mapping[int, sympy.Symbol] | None = None,
                limits: Limits = DEFAULT_LIMITS) -> sympy.Expr:
    """Parse an angle into radians; a non-zero plain number needs a unit.

    Fine: a unit anywhere (``deg``, ``°``, ``rad``), or a constant part that is
    zero or contains ``pi`` or an inverse trigonometric function.

    >>> import sympy
    >>> t2 = sympy.Symbol("theta2")
    >>> parse_angle("theta2 - 90 deg", {"theta2": t2}), parse_angle("-pi/4"), parse_angle(0)
    (theta2 - pi/2, -pi/4, 0)
    >>> parse_angle("1.57")
    Traceback (most recent call last):
    ...
    kinsolve.errors.ExpressionError: angle '1.57' has no unit: write degrees as '90 deg' or '90°', or radians as an expression with pi such as 'pi/2' (or '1.57 rad')
    """
    expr, used_unit, source = _parse(text, names, joint_angles, limits)
    if used_unit:
        return expr
    free = expr.free_symbols
    constant = expr.as_independent(*free, as_Add=True)[0] if free else expr
    if constant == 0 or constant.has(sympy.pi, *_INVERSE_TRIG):
        return expr
    _fail(f"angle {_fragment(source)} has no unit: write degrees as '90 deg' or '90°', "
          f"or radians as an expression with pi such as 'pi/2' (or {_unit_hint(source)})",
          "angle_unit")


def identifiers(text: str, *, limits: Limits = DEFAULT_LIMITS) -> tuple[str, ...]:
    """The identifier tokens of ``text`` in order of first appearance.

    Function names, ``pi``, ``deg`` and ``rad`` are included (see
    ``RESERVED_NAMES``); ``π`` is not an identifier.

    >>> identifiers("a1*cos(theta1) + a2*c12 + a1")
    ('a1', 'cos', 'theta1', 'a2', 'c12')
    """
    if not isinstance(text, str):
        _fail(f"expected text, got {type(text).__name__}", "type")
    source = _source(text, limits)
    names = (tok.text for tok in _tokenize(source, limits) if tok.kind == "name")
    return tuple(dict.fromkeys(names))
