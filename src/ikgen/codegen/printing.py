"""SymPy printers for the generated code, and CSE into numbered temporaries."""

from __future__ import annotations

import functools
import itertools
import re
from collections import Counter

import sympy as sp
from sympy.printing.c import C99CodePrinter
from sympy.printing.jscode import JavascriptCodePrinter
from sympy.printing.pycode import PythonCodePrinter

from ..symbolic import as_expr


def _float_text(value) -> str:
    text = repr(float(value))
    return text


def _small_power(printer, base, exp) -> str | None:
    if exp.is_Integer and 2 <= int(exp) <= 4:
        b = printer.parenthesize(base, 100)  # always parenthesize compound bases
        if not (base.is_Symbol or base.is_Number):
            b = f"({printer._print(base)})"
        return "*".join([b] * int(exp))
    return None


class _LoneDenominator:
    """SymPy's Mul printer writes a lone denominator factor as `num/` plus the factor's text, unparenthesized when
    the factor is a power (higher precedence than a product); a small power prints as a product (`_small_power`),
    so x/y**2 came out as x/y*y. Such a denominator is put in parentheses (every other product prints as before)."""

    def _print_Mul(self, expr):
        text = super()._print_Mul(expr)
        den = [f for f in expr.args if f.is_Pow and f.exp.is_Rational and f.exp.is_negative]
        if len(den) == 1 and den[0].exp.is_Integer and -4 <= den[0].exp <= -2:
            power = self._print(sp.Pow(den[0].base, -den[0].exp, evaluate=False))
            if text.endswith("/" + power):
                text = text[: len(text) - len(power)] + f"({power})"
        return text


class PyPrinter(_LoneDenominator, PythonCodePrinter):
    """Prints math calls as local aliases (_sqrt, _atan2, ...) and rationals as float literals."""

    def _print_atan2(self, expr):
        return f"_atan2({self._print(expr.args[0])}, {self._print(expr.args[1])})"

    def _print_cos(self, expr):
        return f"_cos({self._print(expr.args[0])})"

    def _print_sin(self, expr):
        return f"_sin({self._print(expr.args[0])})"

    def _print_Max(self, expr):
        return f"max({', '.join(self._print(a) for a in expr.args)})"

    _local = {"sqrt": "_sqrt", "cos": "_cos", "sin": "_sin", "atan2": "_atan2", "Abs": "abs", "acos": "_acos"}

    def _print_Function(self, expr):
        name = type(expr).__name__
        if name in self._local:
            return f"{self._local[name]}({', '.join(self._print(a) for a in expr.args)})"
        return super()._print_Function(expr)

    def _print_Abs(self, expr):
        return f"abs({self._print(expr.args[0])})"

    def _print_Rational(self, expr):
        return _float_text(expr)

    def _print_Integer(self, expr):
        return str(int(expr))

    def _print_Float(self, expr):
        return _float_text(expr)

    def _print_Pi(self, expr):
        return "3.141592653589793"

    def _print_Pow(self, expr, rational=False):
        base, exp = expr.args
        if exp == sp.Rational(1, 2):
            return f"_sqrt({self._print(base)})"
        if exp == -1:
            return f"1.0/({self._print(base)})"
        if exp == -sp.Rational(1, 2):
            return f"1.0/_sqrt({self._print(base)})"
        if exp.is_Integer and exp < 0:
            return f"1.0/({self._print(sp.Pow(base, -exp))})"
        small = _small_power(self, base, exp)
        if small is not None:
            return small
        return super()._print_Pow(expr, rational)


_RESERVED_C_NAME = re.compile(r"^_([A-Z_])")


def c_name(name: str) -> str:
    """A tree name as a C identifier: "_C3" -> "_c_3", "__x" -> "__x" -> "_u_x" (C reserves names
    that begin with "_" and a capital letter or a second "_")."""
    m = _RESERVED_C_NAME.match(name)
    if m is None:
        return name
    head = "u" if m.group(1) == "_" else m.group(1).lower()
    return f"_{head}_{name[2:]}"


class CPrinter(_LoneDenominator, C99CodePrinter):
    """C99 printer: rationals as double literals, pi without M_PI (and no other math.h macros such
    as M_PI_2, which strict C99 lacks), temporaries renamed by `c_name`."""

    math_macros = {}  # never print M_PI_2, M_SQRT2, M_E, ...

    def _print_atan2(self, expr):
        # ikgen's own atan2 (solver.c.j2): a polynomial, about 3x faster than libm's, within 2e-16
        return f"ikgen_atan2_({self._print(expr.args[0])}, {self._print(expr.args[1])})"

    def _print_Symbol(self, expr):
        return c_name(super()._print_Symbol(expr))

    def _print_Exp1(self, expr):
        return "exp(1.0)"

    def _print_BooleanTrue(self, expr):
        return "1"

    def _print_BooleanFalse(self, expr):
        return "0"

    def _print_Rational(self, expr):
        return _float_text(expr)

    def _print_Integer(self, expr):
        return f"{int(expr)}.0"

    def _print_Float(self, expr):
        return _float_text(expr)

    def _print_Pi(self, expr):
        return "IKGEN_PI"

    def _print_Pow(self, expr):
        base, exp = expr.args
        if exp == sp.Rational(1, 2):
            return f"sqrt({self._print(base)})"
        if exp == -1:
            return f"1.0/({self._print(base)})"
        if exp.is_Integer and exp < 0:
            return f"1.0/({self._print(sp.Pow(base, -exp))})"
        small = _small_power(self, base, exp)
        if small is not None:
            return small
        return super()._print_Pow(expr)


def js_float(value) -> str:
    """A double as JavaScript source: Python's shortest repr (the same digits), Infinity and NaN spelled out."""
    text = repr(float(value))
    return {"inf": "Infinity", "-inf": "-Infinity", "nan": "NaN"}.get(text, text)


class JSPrinter(_LoneDenominator, JavascriptCodePrinter):
    """JavaScript printer: the same text as `PyPrinter` with Math.* calls, so that the generated JS
    evaluates the same operations in the same order as the Python module (doubles in both)."""

    def __init__(self, settings=None):
        super().__init__(dict(settings or {}, error_on_reserved=True))

    _math = {"sqrt": "Math.sqrt", "cos": "Math.cos", "sin": "Math.sin", "atan2": "Math.atan2", "Abs": "Math.abs",
             "acos": "Math.acos", "Max": "Math.max", "Min": "Math.min"}

    def _print_Function(self, expr):
        name = type(expr).__name__
        if name in self._math:
            return f"{self._math[name]}({', '.join(self._print(a) for a in expr.args)})"
        raise ValueError(f"JavaScript printer: no function {name}")

    _print_atan2 = _print_cos = _print_sin = _print_Abs = _print_Max = _print_Min = _print_Function

    def _print_Relational(self, expr):
        op = {"==": "===", "!=": "!=="}.get(expr.rel_op, expr.rel_op)
        return f"({self._print(expr.lhs)} {op} {self._print(expr.rhs)})"

    def _print_BooleanTrue(self, expr):
        return "true"

    def _print_BooleanFalse(self, expr):
        return "false"

    def _print_Rational(self, expr):
        return js_float(expr)

    def _print_Integer(self, expr):
        return str(int(expr))

    def _print_Float(self, expr):
        return js_float(expr)

    def _print_Pi(self, expr):
        return "3.141592653589793"

    def _print_Pow(self, expr):
        base, exp = expr.args
        if exp == sp.Rational(1, 2):
            return f"Math.sqrt({self._print(base)})"
        if exp == -1:
            return f"1.0/({self._print(base)})"
        if exp.is_Integer and exp < 0:
            return f"1.0/({self._print(sp.Pow(base, -exp))})"
        small = _small_power(self, base, exp)
        if small is not None:
            return small
        return f"Math.pow({self._print(base)}, {self._print(exp)})"


class Temps:
    """Deterministic names for CSE temporaries, unique across one generated function."""

    def __init__(self, prefix: str = "_t"):
        self.prefix = prefix
        self.count = 0

    def __iter__(self):
        return self

    def __next__(self) -> sp.Symbol:
        sym = sp.Symbol(f"{self.prefix}{self.count}", real=True)
        self.count += 1
        return sym


def cse_assign(names: list[str], exprs: list[sp.Expr], temps: Temps, prefer: tuple = (),
               factor: bool = True) -> list[tuple[str, sp.Expr]]:
    """CSE a group of expressions; returns ordered (name, expression) assignments.

    prefer: symbols to take out of sums first (see `factored`), e.g. the innermost loop's joint quantities.
    factor: False keeps SymPy's expanded sums (the general path's matrix entries, whose rounding at singular poses
    decides which roots its kernels find)."""
    replacements, reduced = _cse(tuple(as_expr(e) for e in exprs), tuple(prefer), factor)
    rename = {ph: sp.Symbol(next(temps).name, real=True) for ph, _ in replacements}
    out = [(rename[ph].name, val.xreplace(rename)) for ph, val in replacements]
    out += [(name, val.xreplace(rename)) for name, val in zip(names, reduced)]  # small powers print as x*x
    return out


_CSE_PLACEHOLDER = "_cse_ph"


@functools.lru_cache(maxsize=4096)
def _cse(exprs: tuple, prefer: tuple = (), factor: bool = True) -> tuple:
    """SymPy's CSE with placeholder temporaries, once per group: every backend and the document's numeric
    check print the same plan, and the CSE of a long polynomial takes seconds."""
    symbols = (sp.Symbol(f"{_CSE_PLACEHOLDER}{k}", real=True) for k in itertools.count())
    rank = {sym: k for k, sym in enumerate(prefer)}
    exprs = [factored(e, rank) for e in exprs] if factor else list(exprs)
    replacements, reduced = sp.cse(exprs, symbols=symbols, order="canonical")
    return tuple(replacements), tuple(reduced)


def factored(expr: sp.Expr, rank: dict | None = None) -> sp.Expr:
    """expr with every sum's common symbols taken out, greedily and recursively: SymPy's expanded products, as
    the rows of R03^T R in a wrist's equations, cost half the multiplications, and CSE then finds the shared
    inner sums (c2*(s3*(c1*r13 + s1*r23) - c3*r33) + s2*(...), not six triple products). The same expression
    for every backend, so they still compute the same bits.

    rank: symbols taken out first when one of them is in two terms or more (the enclosing steps' joint
    quantities, innermost first: the coefficients of the innermost, of outer quantities only, are then lifted
    out of its loop): the one in most terms, and of those the lowest rank; else the symbol in most terms."""
    rank = rank or {}
    if expr.is_Atom:
        return expr
    if expr.is_Add:
        return _factor_terms([_factors(t, rank) for t in expr.args], rank)
    args = tuple(factored(a, rank) for a in expr.args)
    return expr.func(*args) if args != expr.args else expr


def _factors(term: sp.Expr, rank: dict) -> tuple:
    """(numeric coefficient, list of factors) of a product, a positive integer power of a symbol as repeated
    factors."""
    coeff, rest = term.as_coeff_mul()
    out = []
    for f in rest:
        base, exp = f.as_base_exp()
        if base.is_Symbol and exp.is_Integer and exp > 0:
            out += [base] * int(exp)
        else:
            out.append(factored(f, rank))
    return coeff, out


def _factor_terms(terms: list[tuple], rank: dict) -> sp.Expr:
    count = Counter(f for _, fs in terms for f in set(fs) if f.is_Symbol)
    top = max(count.values(), default=0)
    if top < 2:
        return sp.Add(*(sp.Mul(c, *fs) for c, fs in terms))
    ranked = [f for f, n in count.items() if n >= 2 and f in rank]
    if ranked:
        pick = min(ranked, key=lambda f: (-count[f], rank[f]))
    else:
        pick = min((f for f, n in count.items() if n == top), key=sp.default_sort_key)
    inner, outer = [], []
    for c, fs in terms:
        if pick in fs:
            fs = list(fs)
            fs.remove(pick)
            inner.append((c, fs))
        else:
            outer.append((c, fs))
    rest = _factor_terms(outer, rank) if outer else sp.Integer(0)
    return pick * _factor_terms(inner, rank) + rest
