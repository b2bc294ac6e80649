"""Small SymPy helpers shared by the stages."""

from __future__ import annotations

import numbers

import sympy as sp


def as_expr(x) -> sp.Basic:
    """A SymPy object from a SymPy object or a Python number.

    Deliberately not `sympify`: nothing here ever parses text (robot files go through exprparse).
    """
    if isinstance(x, sp.Basic):
        return x
    if isinstance(x, bool):
        return sp.true if x else sp.false
    if isinstance(x, numbers.Integral):
        return sp.Integer(int(x))
    if isinstance(x, numbers.Rational):
        return sp.Rational(int(x.numerator), int(x.denominator))
    if isinstance(x, numbers.Real):
        return sp.Float(float(x))
    raise TypeError(f"not a SymPy expression or a number: {type(x).__name__}")
