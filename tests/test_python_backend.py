"""The scalar path of the generated Python solver: its printer gives the same bits as the plain printer with
fewer operations, numeric temporaries are folded, and the solutions are wrapped, checked and clipped after the
tree (`_settle`)."""

from __future__ import annotations

import io
import math
import os
import re
import struct
import tokenize

import numpy as np
import pytest
import sympy as sp

from ikgen.codegen.printing import PyPrinter
from ikgen.codegen.python_backend import SolverPrinter, fold_constants
from ikgen.verify import load_module

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
X = sp.symbols("x0:5", real=True)


def _bits(v: float) -> bytes:
    return struct.pack("<d", v)


def _random_expr(rng, depth=0):
    """A random sum of products, with -1 factors placed inside unevaluated products (as the hoisting
    builds them), integer coefficients and sums that begin with a negative term."""
    terms = []
    for _ in range(int(rng.integers(1, 5))):
        factors = [X[int(k)] for k in rng.integers(0, len(X), int(rng.integers(1, 4)))]
        roll = rng.random()
        if roll < 0.3:
            factors.insert(int(rng.integers(1, len(factors) + 1)), sp.S.NegativeOne)
        elif roll < 0.5:
            factors.insert(0, sp.Integer(int(rng.integers(2, 5))))
        elif roll < 0.6:
            factors.append(sp.Float(round(float(rng.normal()), 4)))
        if depth < 1 and rng.random() < 0.3:
            factors.append(_random_expr(rng, depth + 1))
        terms.append(sp.Mul(*factors, evaluate=False) if len(factors) > 1 else factors[0])
    return sp.Add(*terms, evaluate=False) if len(terms) > 1 else terms[0]


def test_solver_printer_gives_the_plain_printers_bits():
    plain = PyPrinter({"fully_qualified_modules": False})
    solver = SolverPrinter({"fully_qualified_modules": False})
    rng = np.random.default_rng(3)
    changed = 0
    for _ in range(300):
        e = _random_expr(rng)
        a, b = plain.doprint(e), solver.doprint(e)
        changed += a != b
        assert "(-1)" not in b and not re.search(r"(?<![\w.])\d+\*", b), b  # no -1 factor, no int coefficient
        for _ in range(5):
            env = {str(s): float(v) for s, v in zip(X, rng.normal(size=len(X)) * 10.0 ** rng.integers(-3, 4))}
            # (the printers' own text, not a robot file's)
            assert _bits(float(eval(a, {}, env))) == _bits(float(eval(b, {}, env))), (a, b)  # noqa: S307
    assert changed > 100  # the rewrites were exercised


@pytest.mark.parametrize("expr", [3 * X[0] / X[1] ** 2, (X[0] + 1) / sp.sin(sp.Rational(16013, 10000)) ** 2,
                                  -X[0] / (X[1] + X[2]) ** 3, X[0] * X[2] / X[1] ** 4, 1 / (X[0] * X[1] ** 2)])
def test_every_printer_keeps_a_lone_squared_denominator_whole(expr):
    """SymPy's Mul printer appends a lone denominator power unparenthesized, and a small power prints as a
    product: x/y**2 came out as x/y*y. Each printer's text, read with its math functions, has the expression's
    value (the operators and parentheses of C and JavaScript read as Python's here)."""
    from types import SimpleNamespace

    from ikgen.codegen.batch_backend import NumpyPrinter
    from ikgen.codegen.printing import CPrinter, JSPrinter

    values = dict(zip((str(x) for x in X), (0.7, -1.3, 0.4, 2.1, 0.9)))
    want = float(expr.subs({x: values[str(x)] for x in X}))
    names = {"_sin": math.sin, "sin": math.sin, "Math": SimpleNamespace(sin=math.sin), "np": np, **values}
    printers = [PyPrinter({"fully_qualified_modules": False}), SolverPrinter({"fully_qualified_modules": False}),
                NumpyPrinter({"fully_qualified_modules": False}), CPrinter(), JSPrinter()]
    for printer in printers:
        text = printer.doprint(expr)
        assert math.isclose(eval(text, {}, names), want, rel_tol=1e-12), (type(printer).__name__, text)  # noqa: S307


def test_solver_printer_keeps_integer_exponents():
    p = SolverPrinter({"fully_qualified_modules": False})
    x = X[0]
    assert p.doprint(x**5) == "x0**5"
    assert p.doprint(x**2 + 1) == "x0*x0 + 1.0"
    assert p.doprint(x**-7) == "1.0/(x0**7)"


def test_fold_constants_substitutes_ones_and_prints_other_numbers():
    r, e, k, q = (sp.Symbol(n, real=True) for n in ("_r2", "_e2", "_k2", "_q2"))
    tree = [("assign", [("_r2", sp.Integer(1)), ("_r5", sp.Float(0.25)), ("_e2", X[0] * X[1])]),
            ("guard", sp.Symbol("_e2", real=True) * e >= -r,
             [("assign", [("c5", -e / r), ("s5", -k * q / r), ("_a", sp.Symbol("_r5", real=True) * X[2])])])]
    folded, literals = fold_constants(tree)
    assert literals == {"_r5": "0.25"}
    assert folded[0] == ("assign", [("_e2", X[0] * X[1])])
    _, cond, body = folded[1]
    assert r not in cond.free_symbols
    names = dict(body[0][1])
    assert names["c5"] == -e and names["s5"] == -k * q
    p = SolverPrinter({"fully_qualified_modules": False})
    p.literals = literals
    assert p.doprint(names["_a"]) == "0.25*x2"


def test_fold_constants_leaves_names_assigned_twice():
    tree = [("assign", [("_r2", sp.Integer(1))]), ("assign", [("_r2", sp.Integer(2))])]
    assert fold_constants(tree) == (tree, {})


def _module(name):
    return load_module(os.path.join(ROOT, "generated", name, f"{name}_ik.py"), f"pyb_{name}")


def _int_operands(text: str) -> list[str]:
    """Integer literals next to a * or / (not **) in Python source."""
    toks = [t for t in tokenize.generate_tokens(io.StringIO(text).readline)
            if t.type not in (tokenize.NL, tokenize.NEWLINE, tokenize.COMMENT, tokenize.INDENT, tokenize.DEDENT)]
    bad = []
    for i, t in enumerate(toks):
        if t.type == tokenize.NUMBER and t.string.isdigit():
            near = [toks[k].string for k in (i - 1, i + 1) if 0 <= k < len(toks)]
            if "*" in near or "/" in near:
                bad.append(t.line.strip())
    return bad


def _scalar_path(name) -> str:
    with open(os.path.join(ROOT, "generated", name, f"{name}_ik.py")) as fh:
        text = fh.read()
    return text[text.index("def _solve_raw("):text.index("def _novel(")]


@pytest.mark.parametrize("name", ["puma560", "ur5", "stanford"])
def test_scalar_path_has_no_int_arithmetic(name):
    body = _scalar_path(name)
    assert "(-1)" not in body
    assert not _int_operands(body)  # 2*x, x/1: an int operand of a product or quotient
    # one statement per solution outside the free loops
    assert re.search(r"^ +_out \+= \(_qa1, _qa2, \w+, _qa4, _qa5, _qa6, 0\)$", body, re.M)


def test_settle_wraps_checks_and_keeps_the_masks():
    m = _module("ur5")
    q = [0.3, -0.4, 0.5, 1.0, -1.2, 0.7]
    tgt = m.fk(q).tolist()[:3]
    other = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]  # not a solution of the pose
    flat = [-math.pi, *other[1:], 4, *other, 0]
    assert m._settle(flat, tgt, False, False) == [math.pi, *other[1:], 4, *other, 0]
    assert m._settle([*other, 2, *q, 0], tgt, True, False) == [*q, 0]  # the FK check drops the other


def test_settle_leaves_prismatic_values_and_clips_to_limits():
    m = _module("stanford")  # q3 is prismatic
    assert not m.REVOLUTE[2]
    flat = [-math.pi, 0.1, -math.pi, 0.2, 0.3, 0.4, 0]
    out = m._settle(flat, None, False, False)
    assert out[0] == math.pi and out[2] == -math.pi
    m2 = _module("iiwa14")  # joint limits
    j = next(i for i, lim in enumerate(m2.LIMITS) if lim is not None and lim[1] + 0.5 - 2 * math.pi < lim[0])
    sol = [0.0] * m2.N_JOINTS
    sol[j] = m2.LIMITS[j][1] + 0.5
    assert m2._settle(sol + [0], None, False, True) == []
    assert m2._settle(sol + [0], None, False, False) == sol + [0]
    sol[j] = m2.LIMITS[j][1] - 0.5
    assert m2._settle(sol + [0], None, False, True) == sol + [0]


def test_solutions_stay_in_the_half_open_interval():
    m = _module("ur5")
    rng = np.random.default_rng(5)
    seen_pi = 0
    for _ in range(300):
        q = rng.uniform(-np.pi, np.pi, 6)
        q[rng.integers(0, 6)] = np.pi * rng.choice([-1.0, 1.0])
        Q = m.solve(m.fk(q), limits=False)
        assert np.all(Q > -np.pi) and np.all(Q <= np.pi)
        seen_pi += int(np.any(Q == np.pi))
    assert seen_pi > 0  # the cut was reached
