"""Tests of the whitelist expression parser (kinsolve.io.expressions)."""
from __future__ import annotations

import builtins
import os
import time

import pytest
import sympy
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from kinsolve.errors import ExpressionError
from kinsolve.io.expressions import (DEFAULT_LIMITS, FUNCTIONS, Limits, identifiers, parse_angle,
                                  parse_expression)

pi = sympy.pi
x, y, a1, a2 = sympy.symbols("x y a1 a2")
t1, t2, t3, t4 = sympy.symbols("theta1 theta2 theta3 theta4")
NAMES = {"x": x, "y": y, "a1": a1, "a2": a2, "theta1": t1, "theta2": t2, "theta3": t3}
JOINTS = {1: t1, 2: t2, 3: t3, 4: t4}


def same(a, b) -> bool:
    return sympy.simplify(a - b) == 0


def error_of(text, *args, **kwargs) -> ExpressionError:
    with pytest.raises(ExpressionError) as info:
        parse_expression(text, *args, **kwargs)
    return info.value


# -- numbers -------------------------------------------------------------------

@pytest.mark.parametrize("text, expected", [
    ("12", sympy.Integer(12)), ("0.4318", sympy.Rational(4318, 10000)), (".5", sympy.Rational(1, 2)),
    ("1e-3", sympy.Rational(1, 1000)), ("2.5E2", sympy.Integer(250)), ("1.", sympy.Integer(1)),
    ("1e+2", sympy.Integer(100)), ("0.1", sympy.Rational(1, 10)), ("007", sympy.Integer(7)),
    (12, sympy.Integer(12)), (-3, sympy.Integer(-3)), (0.1, sympy.Rational(1, 10)),
    (0.4318, sympy.Rational(4318, 10000)), (-2.5, sympy.Rational(-5, 2)), (1e20, sympy.Integer(10) ** 20),
    (1.5e-7, sympy.Rational(15, 10 ** 8)), ("1e0000000000000000000000001", sympy.Integer(10)),
])
def test_numbers_are_exact(text, expected):
    result = parse_expression(text)
    assert result == expected
    assert isinstance(result, sympy.Rational)
    assert not result.atoms(sympy.Float)


def test_no_float_in_mixed_result():
    result = parse_expression("0.5*x + 1.25e-1*sin(0.3*y) + 2.0", NAMES)
    assert not result.atoms(sympy.Float)
    assert result == x / 2 + sympy.sin(3 * y / 10) / 8 + 2


@pytest.mark.parametrize("value, reason", [
    (True, "type"), (False, "type"), (None, "type"), ([1], "type"), ({"a": 1}, "type"),
    (b"1", "type"), (float("inf"), "not_finite"), (float("nan"), "not_finite"),
    (10 ** 100, "too_large"), ("1" * 61, "too_large"), ("1e99999", "too_large"),
])
def test_bad_inputs(value, reason):
    assert error_of(value).reason == reason


@pytest.mark.parametrize("text, message", [
    ("0x1F", "hexadecimal integer '0x1F' at position 0 in '0x1F': write numbers in decimal"),
    ("2*0b101", "binary integer '0b101' at position 2 in '2*0b101': write numbers in decimal"),
    ("0O17 + x", "octal integer '0O17' at position 0 in '0O17 + x': write numbers in decimal"),
])
def test_integers_in_another_base_are_refused_in_words(text, message):
    error = error_of(text, NAMES)
    assert (error.reason, str(error)) == ("syntax", message)


def test_long_numbers_are_described_by_their_length_not_shown():
    long = error_of("1" * 1500)
    assert long.reason == "too_large" and str(long).startswith("a number of 1,500 digits: numbers of at most 60 ")
    assert "1" * 41 not in str(long)
    huge = error_of(16 ** 4000)                                         # an integer from a file: never converted
    assert str(huge) == "an integer of about 4,817 digits: numbers of at most 60 digits are read"
    assert parse_expression("0deg") == 0 and parse_expression("0.5e1") == 5    # a 0 before a unit or a fraction


def test_digit_limit_is_configurable():
    assert parse_expression("1" * 61, limits=Limits(max_digits=61)) == int("1" * 61)
    assert parse_expression("1" * 60) == int("1" * 60)


# -- precedence and associativity -----------------------------------------------

@pytest.mark.parametrize("text, expected", [
    ("2^3^2", 512), ("2**3**2", 512), ("(2^3)^2", 64), ("-2^2", -4), ("(-2)^2", 4),
    ("2^-1", sympy.Rational(1, 2)),
    ("2*3+4", 10), ("2+3*4", 14), ("(1+2)*3", 9), ("8/2/2", 2), ("8/(2/2)", 8), ("10-4-3", 3),
    ("2*-3", -6), ("2--3", 5), ("-+-2", 2), ("+5", 5), ("2^-1^2", sympy.Rational(1, 2)),
    ("-2**2", -4), ("2^2*3", 12), ("3*2^2", 12), ("1/2^2", sympy.Rational(1, 4)),
    (" 1 +\t2\n* 3 ", 7),
])
def test_precedence(text, expected):
    assert parse_expression(text) == expected


def test_symbolic_precedence():
    assert parse_expression("-x^2", NAMES) == -(x ** 2)
    assert parse_expression("x^-y^2", NAMES) == x ** (-(y ** 2))
    assert parse_expression("a1/a2/x", NAMES) == a1 / (a2 * x)
    assert parse_expression("x - y - a1", NAMES) == x - y - a1
    assert parse_expression("2^x", NAMES) == 2 ** x
    assert parse_expression("x^y", NAMES) == x ** y


# -- names -----------------------------------------------------------------------

def test_names_and_pi():
    assert parse_expression("pi", NAMES) == pi
    assert parse_expression("π/2") == pi / 2
    assert parse_expression("a1*theta1", NAMES) == a1 * t1
    p = sympy.Symbol("p")
    assert parse_expression("pi", {"pi": p}) == p


def test_e_is_not_special():
    e = sympy.Symbol("e")
    assert parse_expression("e + E", {"e": e, "E": y}) == e + y
    for name in ("e", "E", "I"):
        assert error_of(name).reason == "unknown_name"


def test_unknown_name_message():
    err = error_of("theta1 + thta1", {"a1": a1, "a2": a2, "theta1": t1, "theta2": t2})
    assert err.reason == "unknown_name"
    assert err.position == 9
    assert "unknown name 'thta1'; did you mean 'theta1' or 'theta2'? (known: a1, a2, pi, theta1, theta2)" in str(err)


def test_unknown_name_list_is_truncated():
    names = {f"q{i:02d}": sympy.Symbol(f"q{i:02d}") for i in range(30)}
    message = str(error_of("zz", names))
    assert "q00" in message and "q29" not in message and "..." in message


@pytest.mark.parametrize("text", ["_x", "__import__", "_", "__class__", "a + _b"])
def test_underscore_names_refused_even_when_defined(text):
    names = {"_x": x, "__import__": x, "_": x, "__class__": x, "a": a1, "_b": y}
    assert error_of(text, names).reason == "bad_name"


def test_name_mapping_to_non_expression():
    assert error_of("m", {"m": sympy.Matrix([1, 2])}).reason == "type"
    assert parse_expression("k + 1", {"k": 3}) == 4


# -- functions -------------------------------------------------------------------

@pytest.mark.parametrize("text, expected", [
    ("sqrt(x)", sympy.sqrt(x)), ("sin(x)", sympy.sin(x)), ("cos(x)", sympy.cos(x)), ("tan(x)", sympy.tan(x)),
    ("asin(x)", sympy.asin(x)), ("acos(x)", sympy.acos(x)), ("atan(x)", sympy.atan(x)),
    ("atan2(y, x)", sympy.atan2(y, x)), ("exp(x)", sympy.exp(x)), ("log(x)", sympy.log(x)),
    ("abs(x)", sympy.Abs(x)), ("deg(x)", x * pi / 180), ("sqrt(4)", 2), ("sin(pi/6)", sympy.Rational(1, 2)),
    ("cos(deg(60))", sympy.Rational(1, 2)), ("atan2(1, 1)", pi / 4), ("abs(-3)", 3),
    ("sin(x)^2 + cos(x)^2", sympy.sin(x) ** 2 + sympy.cos(x) ** 2),
    ("sqrt(0.4318^2 + 0.0203^2)", sympy.sqrt(sympy.Rational(4318, 10000) ** 2 + sympy.Rational(203, 10000) ** 2)),
])
def test_functions(text, expected):
    assert parse_expression(text, NAMES) == expected


def test_function_whitelist():
    assert set(FUNCTIONS) == {"sqrt", "sin", "cos", "tan", "asin", "acos", "atan", "atan2", "exp", "log",
                              "abs", "deg", "arcsin", "arccos", "arctan"}


@pytest.mark.parametrize("text, reason", [
    ("sin()", "arity"), ("sin(1, 2)", "arity"), ("atan2(1)", "arity"), ("atan2(1, 2, 3)", "arity"),
    ("log(x, 2)", "arity"), ("sin", "syntax"), ("2*cos + 1", "syntax"), ("theta1(2)", "not_callable"),
    ("foo(1)", "not_callable"), ("pi(1)", "not_callable"), ("atan2(1,)", "syntax"), ("sin(,1)", "syntax"),
    ("sin(1", "syntax"), ("exp", "syntax"),
])
def test_function_errors(text, reason):
    assert error_of(text, NAMES).reason == reason


def test_arity_message():
    err = error_of("atan2(1)")
    assert "atan2() takes 2 arguments, got 1" in str(err)
    assert err.position == 0


def test_symbol_named_like_function_is_usable():
    assert parse_expression("sin + sin(x)", {"sin": y, "x": x}) == y + sympy.sin(x)


# -- abbreviations ---------------------------------------------------------------

@pytest.mark.parametrize("text, expected", [
    ("s2", sympy.sin(t2)), ("c1", sympy.cos(t1)), ("c23", sympy.cos(t2 + t3)), ("C34", sympy.cos(t3 + t4)),
    ("S4", sympy.sin(t4)), ("s234", sympy.sin(t2 + t3 + t4)), ("c12*a1 + s1", sympy.cos(t1 + t2) * a1 + sympy.sin(t1)),
])
def test_abbreviations(text, expected):
    assert same(parse_expression(text, NAMES, joint_angles=JOINTS), expected)


@pytest.mark.parametrize("text, fragment", [("s27", "joint 7"), ("c5", "joint 5"), ("s22", "repeats joint 2")])
def test_bad_abbreviations(text, fragment):
    err = error_of(text, NAMES, joint_angles=JOINTS)
    assert err.reason == "unknown_name"
    assert fragment in str(err) and text in str(err)


def test_abbreviations_need_joint_angles():
    assert error_of("s2", NAMES).reason == "unknown_name"


def test_names_win_over_abbreviations():
    assert parse_expression("c1 + s2", {"c1": x, "theta2": t2}, joint_angles=JOINTS) == x + sympy.sin(t2)


def test_abbreviation_is_not_callable():
    assert error_of("s2(1)", NAMES, joint_angles=JOINTS).reason == "not_callable"


# -- units and angles ------------------------------------------------------------

@pytest.mark.parametrize("text, expected", [
    ("90 deg", pi / 2), ("90deg", pi / 2), ("90°", pi / 2), ("90 °", pi / 2), ("(45+45) deg", pi / 2),
    ("1.2 rad", sympy.Rational(6, 5)), ("-90 deg", -pi / 2), ("180°", pi), ("2*45deg", pi / 2),
    ("deg(90)", pi / 2), ("theta1 deg", t1 * pi / 180), ("0.5 deg", pi / 360),
])
def test_units(text, expected):
    assert same(parse_expression(text, NAMES), expected)
    assert same(parse_angle(text, NAMES), expected)


@pytest.mark.parametrize("text", ["90 deg deg", "90 rad deg", "deg", "90 deg(1)"])
def test_unit_misuse(text):
    assert error_of(text).reason == "syntax"


@pytest.mark.parametrize("text, expected", [
    (0, 0), ("0", 0), (0.0, 0), ("0.0", 0), ("theta2 - 90 deg", t2 - pi / 2), ("-pi/4", -pi / 4),
    ("theta1", t1), ("2*theta1", 2 * t1), ("1.2 rad", sympy.Rational(6, 5)), ("pi", pi),
    ("theta1 + pi/2", t1 + pi / 2), ("acos(1/3)", sympy.acos(sympy.Rational(1, 3))),
    ("atan2(1, 2)", sympy.atan2(1, 2)), ("theta1 + atan(2)", t1 + sympy.atan(2)), ("deg(30)", pi / 6),
])
def test_angles_accepted(text, expected):
    assert same(parse_angle(text, NAMES), expected)


@pytest.mark.parametrize("text", [90, "90", "1.5707", 1.5707, "theta2 + 1.5", "sin(1)", "-3", "2*theta1 + 1"])
def test_angles_rejected(text):
    with pytest.raises(ExpressionError) as info:
        parse_angle(text, NAMES)
    assert info.value.reason == "angle_unit"


def test_angle_message():
    with pytest.raises(ExpressionError) as info:
        parse_angle("1.57")
    assert str(info.value) == ("angle '1.57' has no unit: write degrees as '90 deg' or '90°', or radians "
                               "as an expression with pi such as 'pi/2' (or '1.57 rad')")


def test_parse_expression_allows_plain_numbers():
    assert parse_expression(90) == 90


# -- syntax errors and positions --------------------------------------------------

@pytest.mark.parametrize("text, reason, position", [
    ("1 + $", "syntax", 4), ("2x", "syntax", 1), ("2 pi", "syntax", 2), ("x y", "syntax", 2),
    ("2(3)", "syntax", 1), ("(1", "syntax", 0), ("1)", "syntax", 1), ("1+", "syntax", 2), ("1 *", "syntax", 3),
    ("x.y", "syntax", 1), ("a[0]", "syntax", 1), ("1,2", "syntax", 1), ("a = 1", "syntax", 2),
    ("a == 1", "syntax", 2), ("a; b", "syntax", 1), ("a @ b", "syntax", 2), ("7 % 2", "syntax", 2),
    ("7 // 2", "syntax", 3), ("3!", "syntax", 1), ("a & b", "syntax", 2), ("a | b", "syntax", 2),
    ("~a", "syntax", 0), ("a < b", "syntax", 2), ("a\\b", "syntax", 1), ("'a'", "syntax", 0),
    ("lambda: 1", "syntax", 6), ("import os", "syntax", 7), ("", "syntax", 0), ("  \n\t", "syntax", 0),
    ("()", "syntax", 1), ("* 2", "syntax", 0), ("1/0", "division_by_zero", 1),
    ("x/(2-2)", "division_by_zero", 1), ("0^-1", "division_by_zero", 1), ("log(0)", "not_finite", 0),
    ("tan(pi/2)", "not_finite", 0), ("atan2(0, 0)", "not_finite", 0), ("1.2.3", "syntax", 3),
])
def test_errors_and_positions(text, reason, position):
    err = error_of(text, {"x": x, "a": a1, "b": y, "os": x, "lambda": x, "import": x})
    assert (err.reason, err.position) == (reason, position)
    assert "\n" not in str(err)


def test_unexpected_character_message():
    assert "unexpected character '$' at position 3" in str(error_of("1 +$"))


def test_long_text_is_truncated_in_messages():
    err = error_of("1+" * 400 + "$")
    assert len(str(err)) < 200 and "$" in str(err)


# -- budgets -----------------------------------------------------------------------

def test_depth_limit():
    assert parse_expression("(" * 40 + "1" + ")" * 40) == 1
    assert error_of("(" * 51 + "1" + ")" * 51).reason == "too_deep"
    assert error_of("-" * 51 + "1").reason == "too_deep"
    assert error_of("sin(" * 51 + "1" + ")" * 51).reason == "too_deep"
    assert error_of("2^" * 60 + "1").reason in ("too_deep", "too_large")


def test_huge_limits_never_leak_recursion_error():
    big = Limits(max_length=10 ** 6, max_nodes=10 ** 6, max_depth=10 ** 6)
    assert error_of("(" * 20000 + "1" + ")" * 20000, limits=big).reason == "too_deep"
    assert parse_expression("-" * 20001 + "1", limits=big) == -1


def test_long_flat_sum_uses_no_recursion():
    big = Limits(max_length=10 ** 6, max_nodes=10 ** 6)
    assert parse_expression("1+" * 30000 + "1", limits=big) == 30001
    assert parse_expression("x+" * 30000 + "1", {"x": x}, limits=big) == 30000 * x + 1


def test_token_and_length_limits():
    assert error_of("1+" * 600 + "1").reason == "too_big"
    assert error_of("1+" * 1500 + "1").reason == "too_long"
    assert error_of("x", {"x": x}, limits=Limits(max_length=0)).reason == "too_long"
    assert DEFAULT_LIMITS == Limits()


@pytest.mark.parametrize("text", ["10^3000", "(10^1000)*(10^1000)*10", "exp(log(9)*10^10)", "sqrt(10^1999 + 1)",
                                  "(sqrt(2)^999)^999", "(x^3)^999", "x^1001", "x^(-1001)"])
def test_result_size_limits(text):
    assert error_of(text, NAMES).reason == "too_large"


def test_moderate_powers_are_fine():
    assert parse_expression("2^1000") == 2 ** 1000
    assert parse_expression("x^1000", NAMES) == x ** 1000
    assert parse_expression("(1/3)^50") == sympy.Rational(1, 3 ** 50)


def test_symbolic_huge_exponent_is_refused():
    assert error_of("x^(10^10)", NAMES).reason == "too_large"


# -- hostile inputs ----------------------------------------------------------------

HOSTILE = [
    ("__import__('os').system('touch {tmp}/pwned')", None),
    ("__import__(os)", "bad_name"),
    ("().__class__.__bases__[0].__subclasses__()", "syntax"),
    ("lambda: 1", "syntax"), ("[x for x in range(9)]", "syntax"), ("'a'+'b'", "syntax"),
    ('"__gl"+"obals__"', "syntax"), ("eval('1')", "syntax"), ("open('/etc/passwd')", "syntax"),
    ("open(x)", "not_callable"), ("eval(x)", "not_callable"), ("x.y", "syntax"), ("a[0]", "syntax"),
    ("9**9**9**9", "too_large"), ("9^9^9", "too_large"), ("((9**9)**9999)**9999", "too_large"),
    ("10^(10^10)", "too_large"), ("x^100000", "too_large"), ("(" * 10000 + "1" + ")" * 10000, "too_long"),
    ("-" * 100000 + "1", "too_long"), ("1+" * 5000 + "1", None), ("x" * 1_000_000, "too_long"),
    ("1\x00", "syntax"), ("\x00", "syntax"), ("1 +\x1b[2J 2", "syntax"), ("1\x7f", "syntax"),
    ("x\u200b", "syntax"), ("１+２", "syntax"), ("x − y", "syntax"), ("2 × 3", "syntax"),
    ("\u0445", "syntax"), ("sіn(x)", "syntax"), ("1\u00a0+ 1", "syntax"), ("1/0", "division_by_zero"),
    ("", "syntax"), ("   ", "syntax"), ("\n\n", "syntax"), ("x if y else 1", "syntax"),
    ("globals()", "not_callable"), ("exec", "unknown_name"), ("{}", "syntax"), ("`1`", "syntax"),
    ("1e5000", "too_large"), ("2^(2^(2^(2^(2^2))))", "too_large"), ("sqrt(sqrt(10^1999+1))", "too_large"),
]


@pytest.mark.parametrize("template, reason", HOSTILE, ids=[repr(t[:30]) for t, _ in HOSTILE])
def test_hostile_inputs(template, reason, tmp_path):
    text = template.replace("{tmp}", str(tmp_path))
    pwned_before = os.path.exists("/tmp/pwned")
    start = time.perf_counter()
    for call in (parse_expression, parse_angle):
        with pytest.raises(ExpressionError) as info:
            call(text, {"x": x, "y": y, "a": a1, "os": x}, joint_angles=JOINTS)
        if reason is not None:
            assert info.value.reason == reason
        assert "\n" not in str(info.value) and len(str(info.value)) < 400
    assert time.perf_counter() - start < 2.0
    assert list(tmp_path.iterdir()) == []
    assert os.path.exists("/tmp/pwned") == pwned_before


def test_sympy_failures_become_expression_errors():
    class Boom(sympy.Symbol):
        @property
        def is_zero(self):
            raise RuntimeError("boom")
    assert error_of("1/q", {"q": Boom("q")}).reason == "evaluation"


def test_no_eval_exec_compile_used(monkeypatch):
    def forbidden(*args, **kwargs):
        raise AssertionError("eval/exec/compile called")
    for name in ("eval", "exec", "compile"):
        monkeypatch.setattr(builtins, name, forbidden)
    assert parse_expression("0.5*sin(c23) + 2^x", {"x": x, "c23": y}) == sympy.sin(y) / 2 + 2 ** x


# -- identifiers -------------------------------------------------------------------

def test_identifiers():
    assert identifiers("a1*cos(theta1) + a2*c12 + a1 - pi") == ("a1", "cos", "theta1", "a2", "c12", "pi")
    assert identifiers("90 deg + π") == ("deg",)
    assert identifiers("1 + 2") == ()
    assert identifiers("x2.5e3") == ("x2",)


@pytest.mark.parametrize("text, reason", [("a $ b", "syntax"), ("x.y", "syntax"), (None, "type"),
                                          (12, "type"), ("x" * 5000, "too_long")])
def test_identifiers_errors(text, reason):
    with pytest.raises(ExpressionError) as info:
        identifiers(text)
    assert info.value.reason == reason


# -- property tests ----------------------------------------------------------------

GRAMMAR_TOKENS = ["0", "1", "2", "9", "12", "0.5", ".5", "1e3", "2E-2", "x", "y", "theta1", "a1", "pi", "π",
                  "s23", "c1", "C4", "s9", "e", "deg", "°", "rad", "+", "-", "*", "/", "^", "**", "(", ")",
                  ",", " ", "sin", "cos", "atan2", "sqrt", "exp", "log", "abs", "tan", "_x", ".", "$", "'"]
token_soup = st.lists(st.sampled_from(GRAMMAR_TOKENS), max_size=40).map("".join)


def parse_anything(text):
    try:
        result = parse_expression(text, NAMES, joint_angles=JOINTS)
    except ExpressionError as err:
        assert isinstance(err.reason, str) and "\n" not in str(err)
        return
    assert isinstance(result, sympy.Expr)
    assert not result.atoms(sympy.Float)
    assert not result.has(sympy.zoo, sympy.nan, sympy.oo)


@settings(max_examples=250, deadline=500, database=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.text())
def test_arbitrary_text_never_crashes(text):
    parse_anything(text)



LEAVES = [("0", 0), ("1", 1), ("2", 2), ("7", 7), ("12", 12), ("0.5", sympy.Rational(1, 2)),
          ("2.5", sympy.Rational(5, 2)), (".75", sympy.Rational(3, 4)), ("1e-2", sympy.Rational(1, 100)),
          ("3E1", 30), ("pi", pi)]
SYMBOL_LEAVES = [("x", x), ("y", y), ("theta1", t1)]
leaf = st.one_of(st.sampled_from(SYMBOL_LEAVES), st.sampled_from(LEAVES)).map(
    lambda pair: ("leaf", pair[0], sympy.S(pair[1])))
tree = st.recursive(leaf, lambda sub: st.one_of(
    st.tuples(st.sampled_from(["+", "-", "*", "/"]), sub, sub),
    st.tuples(st.just("^"), sub, st.integers(-2, 3)),
    st.tuples(st.sampled_from(["neg", "sin", "cos"]), sub)), max_leaves=12)

PREC = {"+": 1, "-": 1, "*": 2, "/": 2, "neg": 3, "^": 4}


def to_text(node, parens: bool, sp: str) -> tuple[str, int]:
    """Print a tree; minimal parentheses (by precedence) unless ``parens``."""
    kind = node[0]
    if kind == "leaf":
        return node[1], 5
    if kind in ("sin", "cos"):
        return f"{kind}({to_text(node[1], parens, sp)[0]})", 5

    def wrap(child, need):
        text, prec = to_text(child, parens, sp)
        return f"({text})" if parens or need(prec) else text
    if kind == "neg":
        return "-" + wrap(node[1], lambda p: p < 3), 3
    if kind == "^":
        return f"{wrap(node[1], lambda p: p <= 4)}{sp}^{sp}{node[2]}", 4
    mine = PREC[kind]
    left = wrap(node[1], lambda p: p < mine)
    right = wrap(node[2], lambda p: p <= mine if kind in "-/" else p < mine)
    return f"{left}{sp}{kind}{sp}{right}", mine


def to_sympy(node):
    """Build the tree directly with sympy; None when a step is not finite."""
    kind = node[0]
    if kind == "leaf":
        return node[2]
    parts = [to_sympy(child) for child in node[1:] if isinstance(child, tuple)]
    if any(p is None for p in parts):
        return None
    ops = {"+": lambda a, b: a + b, "-": lambda a, b: a - b, "*": lambda a, b: a * b,
           "/": lambda a, b: a / b, "^": lambda a: a ** node[2], "neg": lambda a: -a,
           "sin": sympy.sin, "cos": sympy.cos}
    value = ops[kind](*parts)
    return None if value.has(sympy.zoo, sympy.nan, sympy.oo, -sympy.oo) else value


def exponent_product(node) -> int:
    if node[0] == "leaf":
        return 1
    inner = max(exponent_product(c) for c in node[1:] if isinstance(c, tuple))
    return inner * max(1, abs(node[2])) if node[0] == "^" else inner


@st.composite
def near_valid_text(draw):
    """A printed random tree with a few random tokens inserted or characters deleted."""
    text = to_text(draw(tree), draw(st.booleans()), draw(st.sampled_from(["", " "])))[0]
    for _ in range(draw(st.integers(0, 3))):
        at = draw(st.integers(0, len(text)))
        if draw(st.booleans()):
            text = text[:at] + draw(st.sampled_from(GRAMMAR_TOKENS)) + text[at:]
        else:
            text = text[:at] + text[at + 1:]
    return text


@settings(max_examples=300, deadline=500, database=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.one_of(token_soup, near_valid_text()))
def test_grammar_biased_text_never_crashes(text):
    parse_anything(text)
    try:
        parse_angle(text, NAMES, joint_angles=JOINTS)
    except ExpressionError:
        pass


POINTS = [{x: sympy.Rational(3, 10), y: sympy.Rational(-17, 10), t1: sympy.Rational(22, 10)},
          {x: sympy.Rational(11, 7), y: sympy.Rational(2, 5), t1: sympy.Rational(-9, 10)}]


@settings(max_examples=250, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow])
@given(tree, st.booleans(), st.sampled_from(["", " "]))
def test_round_trip(node, parens, sp):
    assume(exponent_product(node) <= 100)
    text = to_text(node, parens, sp)[0]
    direct = to_sympy(node)
    if direct is None:
        with pytest.raises(ExpressionError) as info:
            parse_expression(text, NAMES)
        assert info.value.reason in ("division_by_zero", "not_finite")
        return
    parsed = parse_expression(text, NAMES)
    assert not parsed.atoms(sympy.Float)
    for point in POINTS:
        want = direct.subs(point)
        if want.has(sympy.zoo, sympy.nan, sympy.oo, -sympy.oo):
            continue
        a, b = complex(sympy.N(want, 30)), complex(sympy.N(parsed.subs(point), 30))
        assert abs(a - b) <= 1e-9 * max(1.0, abs(a)), (text, direct, parsed)
