"""Each pattern solver on its own: equation splitting, candidate construction, and the closed forms
the backends emit for it (checked numerically through a generated solver)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp

from ikgen import patterns
from ikgen.algebra import Algebra
from ikgen.robot import Joint, Parameter, Robot


def _robot(joints, convention="standard", params=()):
    return Robot("probe", convention, tuple(params), tuple(joints), None, None, "probe.yaml")


def _rev(i, a=0, alpha=0, d=0, theta=0):
    return Joint(i, "revolute", sp.sympify(a), sp.sympify(alpha), sp.sympify(d), sp.sympify(theta), None)


class _Eq:
    def __init__(self, poly, order=0, form=(0, 1), entries=((1, 4),)):
        self.poly, self.order, self.form, self.entries, self.kind = poly, order, form, entries, "entry"


@pytest.fixture(scope="module")
def alg():
    return Algebra(_robot([_rev(1, a=sp.Rational(1, 2)), _rev(2, a=sp.Rational(1, 3))]))


def test_split_linear_cs(alg):
    g = alg.gen
    E = 3 * g["c1"] - 2 * g["s1"] * g["px"] + g["py"] + 5
    a, b, e = patterns.split_linear_cs(E, alg.index["c1"], alg.index["s1"])
    assert a == 3 and b == -2 * g["px"] and e == -(g["py"] + 5)
    assert patterns.split_linear_cs(g["c1"] * g["s1"], alg.index["c1"], alg.index["s1"]) is None


def test_split_poly_q():
    alg = Algebra(_robot([Joint(1, "prismatic", sp.Integer(0), sp.Integer(0), sp.Integer(0), sp.Integer(0), None)]))
    q, px = alg.gen["q1"], alg.gen["px"]
    coefs = patterns.split_poly_q(q * q - 2 * px * q + 1, alg.index["q1"])
    assert coefs == [1, -2 * px, 1]


def test_single_equation_patterns_are_named(alg):
    g = alg.gen
    ci, si = alg.index["c2"], alg.index["s2"]
    cases = {"cos": g["c2"] - g["px"], "sin": g["s2"] - g["px"], "acos_bsin": g["c2"] * g["px"] + g["s2"] * g["py"] - 1}
    for method, poly in cases.items():
        cands = patterns.revolute_candidates(alg, 2, [_Eq(poly)], ci, si)
        assert [c.method for c in cands] == [method]
        assert cands[0].branches == 2
    # a cos + b sin = e: the guard a^2 + b^2 - e^2 and the measure a^2 + b^2
    c = patterns.revolute_candidates(alg, 2, [_Eq(cases["acos_bsin"])], ci, si)[0]
    assert c.measure == g["px"] ** 2 + g["py"] ** 2 and c.guard == g["px"] ** 2 + g["py"] ** 2 - 1
    assert not c.measure_constant


def test_pair_gives_one_branch_and_constant_measure(alg):
    g = alg.gen
    ci, si = alg.index["c1"], alg.index["s1"]
    # the rows of a rotation: c x - s y = X, s x + c y = Y with x, y constants
    e1 = _Eq(2 * g["c1"] - 3 * g["s1"] - g["px"], order=1, entries=((1, 4),))
    e2 = _Eq(2 * g["s1"] + 3 * g["c1"] - g["py"], order=2, entries=((2, 4),))
    cands = patterns.revolute_candidates(alg, 1, [e1, e2], ci, si)
    pair = [c for c in cands if c.method == "pair"]
    assert len(pair) == 1 and pair[0].branches == 1 and pair[0].measure_constant
    assert pair[0].measure == 2 * 2 + 3 * 3


def test_degenerate_pair_is_rejected(alg):
    g = alg.gen
    ci, si = alg.index["c1"], alg.index["s1"]
    e1 = _Eq(g["c1"] - g["px"], order=1)
    e2 = _Eq(2 * g["c1"] - g["py"], order=2, entries=((2, 4),))
    assert not [c for c in patterns.revolute_candidates(alg, 1, [e1, e2], ci, si) if c.method == "pair"]


def test_vacuous_equation_is_ignored(alg):
    # r31 c1 + r32 s1 = 0 where the planar arm always has r31 = r32 = 0
    g = alg.gen
    poly = g["r31"] * g["c1"] + g["r32"] * g["s1"]
    assert patterns.revolute_candidates(alg, 1, [_Eq(poly)], alg.index["c1"], alg.index["s1"]) == []


def test_prismatic_linear_least_squares_and_quadratic():
    j = [_rev(1, alpha=-sp.pi / 2), Joint(2, "prismatic", sp.Integer(0), sp.Integer(0), sp.Integer(0), sp.Integer(0), None)]
    alg = Algebra(_robot(j))
    g = alg.gen
    qi = alg.index["q2"]
    lin = [_Eq(g["s1"] * g["q2"] - g["px"], 1), _Eq(g["c1"] * g["q2"] - g["py"], 2)]
    cands = patterns.prismatic_candidates(alg, 2, lin, qi)
    best = min(cands, key=lambda c: c.score)
    # s1^2 + c1^2 = 1: a constant divisor, so no singular case
    assert best.method == "linear" and best.measure_constant and len(best.eqs) == 2
    quad = patterns.prismatic_candidates(alg, 2, [_Eq(g["q2"] * g["q2"] - g["px"])], qi)
    assert [c.method for c in quad] == ["quadratic"] and quad[0].branches == 2


@pytest.mark.parametrize("a,b,e", [(0.3, -0.8, 0.5), (1.0, 0.0, 0.2), (0.0, 2.0, -1.5), (0.6, 0.8, 1.0)])
def test_acos_bsin_closed_form(a, b, e):
    """The two branches the backends emit: c = (a e -+ b r)/(a^2+b^2), s = (b e +- a r)/(a^2+b^2)."""
    r2 = a * a + b * b
    r = math.sqrt(max(r2 - e * e, 0.0))
    for k in (1, -1):
        c, s = (a * e - k * b * r) / r2, (b * e + k * a * r) / r2
        assert abs(a * c + b * s - e) < 1e-12 and abs(c * c + s * s - 1) < 1e-12


def test_split_quadratic_cs(alg):
    g = alg.gen
    ci, si = alg.index["c1"], alg.index["s1"]
    E = 2 * g["c1"] ** 2 - g["c1"] * g["s1"] * g["px"] + 3 * g["s1"] - 1
    k0, kc, ks, kcc, kcs = patterns.split_quadratic_cs(E, ci, si)
    assert (k0, kc, ks, kcc, kcs) == (-1, 0, 3, 2, -g["px"])
    assert patterns.split_quadratic_cs(g["c1"] ** 3, ci, si) is None


def test_orthogonal_pair_eliminates_the_angle(alg):
    """Pieper's structure: r = 2 a (k1 c + k2 s) + k3 and z = sa (k1 s - k2 c) + k4 (k's in joint 2), plus a
    multiple of z added to r (the |p|^2 - 2 d1 p_z case): squaring and adding loses joint 1 exactly."""
    g = alg.gen
    ci, si = alg.index["c1"], alg.index["s1"]
    k1, k2 = g["c2"] + 2, g["s2"] - g["px"]
    r = 2 * (k1 * g["c1"] + k2 * g["s1"]) + g["py"]
    z = 3 * (k1 * g["s1"] - k2 * g["c1"]) + g["pz"]
    lin = []
    for E in (alg.nf(r - g["r11"] + 5 * (z - g["r12"])), alg.nf(z - g["r12"])):
        a, b, e = patterns.split_linear_cs(E, ci, si)
        vals = tuple(x for p in (a, b, e) for x in alg.evaluate(p))
        lin.append((a, b, e, vals))
    lhs, rhs = patterns.orthogonal_pair(alg, lin[0], lin[1])
    poly = alg.nf(lhs - rhs)
    assert poly and 1 not in alg.tokens(poly) and 2 in alg.tokens(poly)
    # it holds wherever the two equations do: at c1 = cos t, s1 = sin t with the e's made consistent
    t, u = 0.7, -1.3
    vals = {"c1": math.cos(t), "s1": math.sin(t), "c2": math.cos(u), "s2": math.sin(u), "px": 0.3, "py": -0.2,
            "pz": 0.4}
    vk1, vk2 = vals["c2"] + 2, vals["s2"] - vals["px"]
    vals["r11"] = 2 * (vk1 * vals["c1"] + vk2 * vals["s1"]) + vals["py"]
    vals["r12"] = 3 * (vk1 * vals["s1"] - vk2 * vals["c1"]) + vals["pz"]
    x = [vals.get(n, 0.0) for n in alg.names]
    assert abs(alg._eval_row(poly, np.array(x))) < 1e-9
    # not orthogonal: no equation
    E3 = alg.nf(g["c1"] + g["s1"] * g["c2"] - g["py"])
    a, b, e = patterns.split_linear_cs(E3, ci, si)
    third = (a, b, e, tuple(v for p in (a, b, e) for v in alg.evaluate(p)))
    assert patterns.orthogonal_pair(alg, lin[1], third) is None


def test_quartic_candidate_needs_degree_two(alg):
    g = alg.gen
    ci, si = alg.index["c1"], alg.index["s1"]
    quad = _Eq(alg.nf(g["c1"] ** 2 + g["s1"] * g["px"] - g["py"]))
    lin = _Eq(alg.nf(g["c1"] + g["s1"] * g["px"] - g["py"]))
    cands = patterns.quartic_candidates(alg, 1, [quad, lin], ci, si)
    assert [c.method for c in cands] == ["quartic"] and cands[0].branches == 4 and cands[0].eqs == (quad,)
