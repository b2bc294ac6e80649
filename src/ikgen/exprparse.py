"""A small, safe parser for the numeric expressions allowed in robot files.

Grammar (no names other than declared parameters, `pi` and `sqrt`)::

    expr   := term (('+' | '-') term)*
    term   := unary (('*' | '/') unary)*
    unary  := ('+' | '-') unary | atom
    atom   := NUMBER | NAME | 'sqrt' '(' expr ')' | '(' expr ')'

Numbers become exact SymPy rationals (``0.4318`` is ``2159/5000``), so the derivation decides
"is this zero?" exactly. Nothing here calls `eval`, `sympify` or `parse_expr`.
"""

from __future__ import annotations

import re
from collections.abc import Mapping

import sympy as sp

_TOKEN = re.compile(
    r"\s*(?:(?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)|(?P<name>[A-Za-z_][A-Za-z0-9_]*)|(?P<op>[-+*/()]))"
)


class ExprSyntaxError(ValueError):
    """The text is not an allowed expression; the message says why."""


def _tokenize(text: str) -> list[tuple[str, str]]:
    tokens = []
    pos = 0
    text = text.rstrip()
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m or m.end() == pos:
            raise ExprSyntaxError(f"unexpected character {text[pos:].strip()[:1]!r} in {text!r}")
        kind = m.lastgroup
        tokens.append((kind, m.group(kind)))
        pos = m.end()
    return tokens


class _Parser:
    def __init__(self, text: str, symbols: Mapping[str, sp.Symbol]):
        self.text = text
        self.tokens = _tokenize(text)
        self.i = 0
        self.symbols = symbols
        self.used: set[str] = set()

    def peek(self) -> tuple[str, str] | None:
        return self.tokens[self.i] if self.i < len(self.tokens) else None

    def take(self) -> tuple[str, str]:
        tok = self.peek()
        if tok is None:
            raise ExprSyntaxError(f"expression {self.text!r} ends too early")
        self.i += 1
        return tok

    def expect(self, op: str) -> None:
        tok = self.take()
        if tok != ("op", op):
            raise ExprSyntaxError(f"expected {op!r} in {self.text!r}, found {tok[1]!r}")

    def parse(self) -> sp.Expr:
        if not self.tokens:
            raise ExprSyntaxError("empty expression")
        value = self.expr()
        if self.peek() is not None:
            raise ExprSyntaxError(f"unexpected {self.peek()[1]!r} in {self.text!r}")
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
                if rhs == 0:
                    raise ExprSyntaxError(f"division by zero in {self.text!r}")
                value = value / rhs
            else:
                value = value * rhs
        return value

    def unary(self) -> sp.Expr:
        if self.peek() in (("op", "+"), ("op", "-")):
            op = self.take()[1]
            value = self.unary()
            return -value if op == "-" else value
        return self.atom()

    def atom(self) -> sp.Expr:
        kind, text = self.take()
        if kind == "num":
            return sp.Rational(text)
        if kind == "name":
            if text == "pi":
                return sp.pi
            if text == "sqrt":
                self.expect("(")
                inner = self.expr()
                self.expect(")")
                if inner.is_number and inner < 0:
                    raise ExprSyntaxError(f"square root of a negative number in {self.text!r}")
                return sp.sqrt(inner)
            if text in self.symbols:
                self.used.add(text)
                return self.symbols[text]
            raise ExprSyntaxError(f"unknown name {text!r} (define it under 'parameters')")
        if text == "(":
            value = self.expr()
            self.expect(")")
            return value
        raise ExprSyntaxError(f"unexpected {text!r} in {self.text!r}")


def parse_expr_safe(value: object, symbols: Mapping[str, sp.Symbol]) -> sp.Expr:
    """Turn a YAML/CSV scalar into an exact SymPy expression.

    Args:
        value: an int, a float or a string written in the grammar above.
        symbols: the parameter names that may appear.

    Returns:
        The exact expression; floats become the rational with the same decimal digits.
    """
    if isinstance(value, bool):
        raise ExprSyntaxError("expected a number or expression, found a boolean")
    if isinstance(value, int):
        return sp.Integer(value)
    if isinstance(value, float):
        if value != value or value in (float("inf"), float("-inf")):
            raise ExprSyntaxError("expected a finite number")
        return sp.Rational(repr(value))
    if isinstance(value, str):
        return _Parser(value, symbols).parse()
    raise ExprSyntaxError(f"expected a number or expression, found {type(value).__name__}")
