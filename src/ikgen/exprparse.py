"""A small, safe parser for the numeric expressions allowed in robot files.

Grammar (no names other than declared parameters, `pi` and `sqrt`)::

    expr   := term (('+' | '-') term)*
    term   := unary (('*' | '/') unary)*
    unary  := ('+' | '-') unary | atom
    atom   := NUMBER | NAME | 'sqrt' '(' expr ')' | '(' expr ')'

Numbers become exact SymPy rationals (``0.4318`` is ``2159/5000``), so the derivation decides
"is this zero?" exactly. Nothing here calls `eval`, `sympify` or `parse_expr`.

Robot files may come from anyone, so the input is bounded: at most `MAX_LENGTH` characters,
`MAX_DEPTH` levels of nesting, and literals within the range of a double.
"""

from __future__ import annotations

import re
from collections.abc import Mapping

import sympy as sp

MAX_LENGTH = 256
MAX_DEPTH = 32
# Literals must fit a double: the generated code computes in doubles.
_LARGEST = sp.Integer(10) ** 308
_SMALLEST = sp.Rational(1, 10**307)
_DOUBLE_MAX = sp.Float("1.79e308")

_TOKEN = re.compile(
    r"\s*(?:(?P<num>(?P<mant>\d+\.?\d*|\.\d+)(?:[eE](?P<exp>[+-]?\d+))?)"
    r"|(?P<name>[A-Za-z_][A-Za-z0-9_]*)|(?P<op>\*\*|[-+*/()^]))",
    re.ASCII,
)


class ExprSyntaxError(ValueError):
    """The text is not an allowed expression; the message says why."""


def _show(text: str, limit: int = 40) -> str:
    """repr of text, shortened: messages stay one short line whatever the input."""
    return repr(text if len(text) <= limit else text[:limit] + "...")


def _checked(value: sp.Rational, literal: str) -> sp.Rational:
    if value != 0 and not _SMALLEST <= abs(value) <= _LARGEST:
        raise ExprSyntaxError(f"number {_show(literal)} is out of range (use magnitudes between 1e-307 and 1e308)")
    return value


def _number(mant: str, exp: str | None, literal: str) -> sp.Rational:
    # Reject the exponent before building the rational: 1e999999999 would take forever.
    if exp is not None and abs(int(exp)) > 400:
        raise ExprSyntaxError(f"number {_show(literal)} is out of range (use magnitudes between 1e-307 and 1e308)")
    if len(mant) > 40:
        raise ExprSyntaxError(f"number {_show(literal)} has too many digits (at most 40)")
    value = sp.Rational(mant)
    if exp is not None:
        value *= sp.Integer(10) ** int(exp)
    return _checked(value, literal)


def _tokenize(text: str) -> list[tuple[str, str]]:
    tokens = []
    pos = 0
    text = text.rstrip()
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m:
            bad = text[pos:].strip()[:1]
            hint = " (write pi)" if bad == "\u03c0" else ""
            raise ExprSyntaxError(f"unexpected character {bad!r} in {_show(text)}{hint}")
        if m.group("num") is not None:
            _number(m.group("mant"), m.group("exp"), m.group("num"))  # fail early, before parsing
            tokens.append(("num", m.group("num")))
        elif m.group("name") is not None:
            tokens.append(("name", m.group("name")))
        else:
            op = m.group("op")
            if op in ("**", "^"):
                raise ExprSyntaxError(f"powers ({op!r}) are not allowed in {_show(text)}; write x*x or sqrt(x)")
            tokens.append(("op", op))
        pos = m.end()
    return tokens


def _is_zero(value: sp.Expr) -> bool:
    if value.is_zero:
        return True
    if value.is_number:
        return bool(value.equals(0))
    return sp.expand(value) == 0


class _Parser:
    def __init__(self, text: str, symbols: Mapping[str, sp.Symbol], hint: str):
        self.text = text
        self.tokens = _tokenize(text)
        self.i = 0
        self.depth = 0
        self.symbols = symbols
        self.hint = hint

    def peek(self) -> tuple[str, str] | None:
        return self.tokens[self.i] if self.i < len(self.tokens) else None

    def take(self) -> tuple[str, str]:
        tok = self.peek()
        if tok is None:
            raise ExprSyntaxError(f"expression {_show(self.text)} ends too early")
        self.i += 1
        return tok

    def expect(self, op: str) -> None:
        tok = self.take()
        if tok != ("op", op):
            raise ExprSyntaxError(f"expected {op!r} in {_show(self.text)}, found {tok[1]!r}")

    def enter(self) -> None:
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise ExprSyntaxError(f"expression {_show(self.text)} is nested too deeply (at most {MAX_DEPTH} levels)")

    def parse(self) -> sp.Expr:
        if not self.tokens:
            raise ExprSyntaxError("empty expression")
        value = self.expr()
        if self.peek() is not None:
            raise ExprSyntaxError(f"unexpected {self.peek()[1]!r} in {_show(self.text)}")
        if value.is_number and not (value.is_real and abs(sp.N(value, 20)) <= _DOUBLE_MAX):
            raise ExprSyntaxError(f"{_show(self.text)} is not a finite real number")
        return value

    def expr(self) -> sp.Expr:
        value = self.term()
        while self.peek() in (("op", "+"), ("op", "-")):
            op = self.take()[1]
            rhs = self.term()
            value = value + rhs if op == "+" else value - rhs
        return value

    def term(self) -> sp.Expr:
        value = self.unary()
        while self.peek() in (("op", "*"), ("op", "/")):
            op = self.take()[1]
            rhs = self.unary()
            if op == "/":
                if _is_zero(rhs):
                    raise ExprSyntaxError(f"division by zero in {_show(self.text)}")
                value = value / rhs
            else:
                value = value * rhs
        return value

    def unary(self) -> sp.Expr:
        if self.peek() in (("op", "+"), ("op", "-")):
            op = self.take()[1]
            self.enter()
            value = self.unary()
            self.depth -= 1
            return -value if op == "-" else value
        return self.atom()

    def atom(self) -> sp.Expr:
        kind, tok = self.take()
        if kind == "num":
            m = _TOKEN.match(tok)
            return _number(m.group("mant"), m.group("exp"), tok)
        if kind == "name":
            if tok == "pi":
                return sp.pi
            if tok == "sqrt":
                self.expect("(")
                self.enter()
                inner = self.expr()
                self.depth -= 1
                self.expect(")")
                if inner.is_number and inner.is_negative:
                    raise ExprSyntaxError(f"square root of a negative number in {_show(self.text)}")
                return sp.sqrt(inner)
            if self.peek() == ("op", "("):
                raise ExprSyntaxError(f"unknown function {tok!r} in {_show(self.text)} (only sqrt is allowed)")
            if tok in self.symbols:
                return self.symbols[tok]
            raise ExprSyntaxError(f"unknown name {tok!r} ({self.hint})")
        if tok == "(":
            self.enter()
            value = self.expr()
            self.depth -= 1
            self.expect(")")
            return value
        raise ExprSyntaxError(f"unexpected {tok!r} in {_show(self.text)}")


def _kind(value: object) -> str:
    """The YAML word for a Python value's type, for messages."""
    if value is None:
        return "null"
    return {bool: "a boolean", list: "a list", dict: "a mapping"}.get(type(value), type(value).__name__)


def parse_expr_safe(
    value: object, symbols: Mapping[str, sp.Symbol], *, hint: str = "define it under 'parameters'"
) -> sp.Expr:
    """Turn a YAML/CSV scalar into an exact SymPy expression.

    Args:
        value: an int, a float or a string written in the grammar above.
        symbols: the parameter names that may appear.
        hint: what the message for an unknown name suggests.

    Returns:
        The exact expression; floats become the rational with the same decimal digits.

    Raises:
        ExprSyntaxError: the value is not an allowed expression, or is a number out of range.
    """
    if isinstance(value, bool):
        raise ExprSyntaxError("expected a number or expression, found a boolean")
    if isinstance(value, int):
        if abs(value) > _LARGEST:
            raise ExprSyntaxError("number is out of range (use magnitudes between 1e-307 and 1e308)")
        return sp.Integer(value)
    if isinstance(value, float):
        if value != value or value in (float("inf"), float("-inf")):
            raise ExprSyntaxError("expected a finite number")
        return _checked(sp.Rational(repr(value)), repr(value))
    if isinstance(value, str):
        if len(value) > MAX_LENGTH:
            raise ExprSyntaxError(f"expression {_show(value)} is too long ({len(value)} characters, at most {MAX_LENGTH})")
        return _Parser(value, symbols, hint).parse()
    raise ExprSyntaxError(f"expected a number or expression, found {_kind(value)}")
