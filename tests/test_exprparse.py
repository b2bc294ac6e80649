"""The safe expression parser: exact values for good input, ExprSyntaxError for everything else."""

from __future__ import annotations

import pytest
import sympy as sp

from ikgen.exprparse import MAX_DEPTH, MAX_LENGTH, ExprSyntaxError, parse_expr_safe

A2 = sp.Symbol("a2", real=True)
D4 = sp.Symbol("d4", real=True)
SYMS = {"a2": A2, "d4": D4}


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("0", sp.Integer(0)),
        ("0.4318", sp.Rational(2159, 5000)),
        ("1.", sp.Integer(1)),
        (".5", sp.Rational(1, 2)),
        ("1e-3", sp.Rational(1, 1000)),
        ("2.5E+2", sp.Integer(250)),
        ("pi/2", sp.pi / 2),
        ("-pi / 2", -sp.pi / 2),
        ("sqrt(2)/2", sp.sqrt(2) / 2),
        ("2*(a2 + d4)", 2 * A2 + 2 * D4),
        ("-a2*2+1", 1 - 2 * A2),
        ("--1", sp.Integer(1)),
        ("+a2", A2),
        ("1 - 2 - 3", sp.Integer(-4)),  # left associative
        ("8 / 4 / 2", sp.Integer(1)),
        ("1 + 2*3", sp.Integer(7)),  # precedence
        ("  0.1 + 0.2  ", sp.Rational(3, 10)),  # exact, no float rounding
        ("sqrt(a2)", sp.sqrt(A2)),
        ("1e308", sp.Integer(10) ** 308),
    ],
)
def test_valid_text(text, expected):
    value = parse_expr_safe(text, SYMS)
    assert sp.simplify(value - expected) == 0
    assert not value.atoms(sp.Float), "values must stay exact"


@pytest.mark.parametrize(
    ("value", "expected"),
    [(0, sp.Integer(0)), (3, sp.Integer(3)), (-7, sp.Integer(-7)), (0.1, sp.Rational(1, 10)),
     (0.4318, sp.Rational(2159, 5000)), (1e-3, sp.Rational(1, 1000)), (-2.5, sp.Rational(-5, 2))],
)
def test_valid_numbers(value, expected):
    result = parse_expr_safe(value, {})
    assert result == expected
    assert isinstance(result, sp.Rational)


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("__import__('os').system('x')", "unexpected character"),
        ("__import__", "unknown name '__import__'"),
        ("a2.__class__", "unexpected character '.'"),
        ("a2.__class__.__bases__", "unexpected character '.'"),
        ("().__class__", "unexpected"),
        ("lambda: 1", "unexpected character ':'"),
        ("[1]", "unexpected character '['"),
        ("a2; 1", "unexpected character ';'"),
        ("'1'", "unexpected character"),
        ("a2 if 1 else 0", "unexpected 'if'"),
        ("pi**2", "powers"),
        ("2^3", "powers"),
        ("cos(1)", "unknown function 'cos'"),
        ("exp(1)", "unknown function 'exp'"),
        ("eval(1)", "unknown function 'eval'"),
        ("x", "unknown name 'x'"),
        ("e", "unknown name 'e'"),
        ("1/0", "division by zero"),
        ("a2/(2 - 2)", "division by zero"),
        ("1/(a2 - a2)", "division by zero"),
        ("1/((sqrt(2) + 1)*(sqrt(2) - 1) - 1)", "division by zero"),  # zero only after expanding
        ("1/(sqrt(3 + 2*sqrt(2)) - 1 - sqrt(2))", "division by zero"),  # zero only after denesting
        ("sqrt(-1)", "square root of a negative"),
        ("sqrt(1 - 2)", "square root of a negative"),
        ("1e400", "out of range"),
        ("-1e400", "out of range"),
        ("1e-400", "out of range"),
        ("1e999999999", "out of range"),  # must not try to build 10**999999999
        ("1e300*1e300", "not a finite real number"),
        ("9" * 41, "too many digits"),
        ("", "empty expression"),
        ("   ", "empty expression"),
        ("1 2", "unexpected '2'"),
        ("2pi", "unexpected 'pi'"),
        ("1.2.3", "unexpected '.3'"),
        ("(1", "ends too early"),
        ("1)", "unexpected ')'"),
        ("1 +", "ends too early"),
        ("* 2", "unexpected '*'"),
        ("sqrt 2", "expected '('"),
        ("sqrt(2", "ends too early"),
        ("sqrt", "ends too early"),
        ("\u0661\u0662", "unexpected character"),  # Arabic-Indic digits are not numbers here
        ("\u03c0/2", "write pi"),
        ("(" * (MAX_DEPTH + 1) + "1" + ")" * (MAX_DEPTH + 1), "nested too deeply"),
        ("-" * (MAX_DEPTH + 1) + "1", "nested too deeply"),
        ("sqrt(" * (MAX_DEPTH + 1) + "2" + ")" * (MAX_DEPTH + 1), "nested too deeply"),
        ("(" * 5000 + "1" + ")" * 5000, "too long"),
        ("1" + "+1" * MAX_LENGTH, "too long"),
    ],
)
def test_rejected_text(text, needle):
    with pytest.raises(ExprSyntaxError) as info:
        parse_expr_safe(text, SYMS)
    message = str(info.value)
    assert needle in message
    assert "\n" not in message
    assert len(message) < 200


@pytest.mark.parametrize(
    ("value", "needle"),
    [(True, "boolean"), (False, "boolean"), (None, "null"), ([1], "a list"), ({"a": 1}, "a mapping"),
     (float("inf"), "finite"), (float("nan"), "finite"), (10**400, "out of range"), (1e-320, "out of range"),
     (1 + 2j, "complex")],
)
def test_rejected_values(value, needle):
    with pytest.raises(ExprSyntaxError, match=needle):
        parse_expr_safe(value, SYMS)


def test_only_given_symbols_are_names():
    assert parse_expr_safe("a2", SYMS) is A2
    with pytest.raises(ExprSyntaxError, match="unknown name 'a2'"):
        parse_expr_safe("a2", {})


def test_hint_for_unknown_names():
    with pytest.raises(ExprSyntaxError, match="parameters cannot refer"):
        parse_expr_safe("a2", {}, hint="parameters cannot refer to other parameters")


def test_is_a_value_error():
    assert issubclass(ExprSyntaxError, ValueError)


def test_never_evaluates_python(monkeypatch):
    """The parser must not hand file text to eval, exec, sympify or parse_expr."""
    import builtins

    def forbidden(*args, **kwargs):
        raise AssertionError("file text reached an evaluator")

    monkeypatch.setattr(builtins, "eval", forbidden)
    monkeypatch.setattr(builtins, "exec", forbidden)
    monkeypatch.setattr(sp, "sympify", forbidden)
    monkeypatch.setattr(sp, "parse_expr", forbidden)
    assert parse_expr_safe("sqrt(2)*a2 + pi/3 - 0.5", SYMS) == sp.sqrt(2) * A2 + sp.pi / 3 - sp.Rational(1, 2)
