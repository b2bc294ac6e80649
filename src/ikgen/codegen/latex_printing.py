"""Typesetting helpers of the derivation document: notation, trig simplification, CSE, escaping.

Plan expressions are polynomials in c<j>, s<j> (cos/sin of DH angles), pose entries, parameters
and constants, expanded and reduced with s^2 -> 1 - c^2. For reading they are rewritten by exact
identities only:
    1. angle addition: A c_J c_K + B c_J s_K + C s_J c_K + D s_J s_K becomes P c_{JK} + Q s_{JK}
       (or a difference angle) wherever the coefficients allow it,
    2. c^2 + s^2 = 1: each cos/sin pair takes the power form with fewer terms,
    3. nesting: the cos/sin symbol shared by most terms is factored out, recursively
       (c_1 (a_2 c_2 + a_3 c_{23}) + d_3 s_1 instead of five products).
Long results are split into named intermediate quantities (u_1, u_2, ...) and broken over lines.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import sympy as sp
from sympy.printing.latex import LatexPrinter

from ..symbolic import as_expr

GREEK = {
    "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa", "lambda", "mu",
    "nu", "xi", "pi", "rho", "sigma", "tau", "upsilon", "phi", "chi", "psi", "omega",
    "Gamma", "Delta", "Theta", "Lambda", "Xi", "Pi", "Sigma", "Upsilon", "Phi", "Psi", "Omega",
}
_TRIG = re.compile(r"^([cs])(\d+)$")
_CONST = re.compile(r"^_(ca|sa|ct|st)(\d+)$")
_KCONST = re.compile(r"^_k(\d+)([ad])$")
_TEMP = re.compile(r"^~([a-z])(\d+)$")
_SWIVEL = re.compile(r"^_sw([1-3][1-3]|h[xyz])$")  # an SRS arm's R03 entries (bar r_ij) and reference h
_POSEQ = re.compile(r"^_pq(\d+)$")  # pose quantities of the general 6R path
_PARAM = re.compile(r"^([A-Za-z][A-Za-z_]*?)_?(\d*)$")
_LATEX_SPECIAL = {
    "\\": r"\textbackslash{}", "{": r"\{", "}": r"\}", "$": r"\$", "&": r"\&", "#": r"\#", "^": r"\^{}",
    "_": r"\_", "%": r"\%", "~": r"\textasciitilde{}", "<": r"\textless{}", ">": r"\textgreater{}",
    "|": r"\textbar{}", '"': "''",
}


def escape_text(text: str) -> str:
    """Any string as safe LaTeX text: specials escaped, control and non-ASCII characters replaced by '?'."""
    out = []
    for ch in str(text):
        if ch in _LATEX_SPECIAL:
            out.append(_LATEX_SPECIAL[ch])
        elif " " <= ch <= "~":
            out.append(ch)
        else:
            out.append("?")
    return "".join(out)


def escape_markdown(text: str) -> str:
    """Any string as safe Markdown text (no HTML, no emphasis, no links, no math)."""
    out = []
    for ch in str(text):
        if ch in "\\`*_{}[]<>#|$~&!^":
            out.append("\\" + ch)
        elif " " <= ch <= "~":
            out.append(ch)
        else:
            out.append("?")
    return "".join(out)


def comment_safe(text: str) -> str:
    """A string for a comment line of any output language: letters, digits, '.', '_' and '?' only."""
    return "".join(ch if ch.isascii() and (ch.isalnum() or ch in "._") else "?" for ch in str(text))


def S(name: str) -> sp.Symbol:
    return sp.Symbol(name, real=True)


def param_latex(name: str) -> str:
    """a2 -> a_{2}, d -> d, alpha1 -> \\alpha_{1}, L_arm -> \\mathit{L\\_arm}."""
    m = _PARAM.match(name)
    if not m:
        return r"\mathit{" + escape_text(name) + "}"
    letters, digits = m.groups()
    if len(letters) == 1:
        base = letters
    elif letters in GREEK:
        base = "\\" + letters
    else:
        base = r"\mathit{" + escape_text(letters) + "}"
    return base + (f"_{{{digits}}}" if digits else "")


@dataclass(frozen=True)
class Angle:
    """A signed sum of DH angles: sum(sign * theta_j); the first sign is +1."""

    joints: tuple[int, ...]
    signs: tuple[int, ...]

    @property
    def digits(self) -> str:
        return "".join(str(j) for j in self.joints)

    @property
    def c(self) -> sp.Symbol:
        return S("c" + self.digits)

    @property
    def s(self) -> sp.Symbol:
        return S("s" + self.digits)

    def latex(self) -> str:
        """theta_2 + theta_3 - theta_4."""
        parts = []
        for k, (j, sg) in enumerate(zip(self.joints, self.signs)):
            parts.append(("" if k == 0 and sg > 0 else (" + " if sg > 0 else " - ")) + rf"\theta_{{{j}}}")
        return "".join(parts).strip()


class Notation:
    """Symbol names of one plan and their LaTeX: angles, pose, parameters, constants, intermediates."""

    def __init__(self, plan):
        robot = plan.robot
        self.robot = robot
        self.free = robot.free
        self.revolute = {j.index for j in robot.joints if j.revolute}
        self.angles: dict[str, Angle] = {}
        for j in sorted(self.revolute):
            self.angles[str(j)] = Angle((j,), (1,))
        for st in _walk(plan.steps):
            if st.is_compound:
                ang = Angle(tuple(st.joints), tuple(st.signs))
                self.angles.setdefault(ang.digits, ang)
        self.plan_compounds = {d for d, a in self.angles.items() if len(a.joints) > 1}
        self.registered = set(self.angles)
        self.params = {}
        for p in robot.parameters:  # distinct names stay distinct (a2 and a_2)
            tex = param_latex(p.name)
            if tex in self.params.values() or tex in ("u", "v", "w", "D"):
                tex = r"\mathit{" + escape_text(p.name) + "}"
            self.params[p.name] = tex
        used = {re.sub(r"[_{}\\]|mathit|\d", "", v) for v in self.params.values()}
        free_letters = [ch for ch in "uvwhgkmn" if ch not in used]
        self.step_letter, self.fk_letter = free_letters[0], free_letters[1]

    def latex(self, name: str) -> str:
        m = _TRIG.match(name)
        if m and m.group(2) in self.angles:
            return f"{m.group(1)}_{{{m.group(2)}}}"
        if name in self.params:
            return self.params[name]
        if re.fullmatch(r"r[1-3][1-3]", name):
            return f"r_{{{name[1:]}}}"
        if name in ("px", "py", "pz"):
            return f"p_{{{name[1]}}}"
        if re.fullmatch(r"q\d+", name):
            return f"q_{{{name[1:]}}}"
        if name == "_fr0" and self.robot.swivel:
            return r"\psi"  # the arm angle: the parameter of the formulas
        m = _SWIVEL.match(name)
        if m:
            return rf"\bar{{r}}_{{{m.group(1)}}}" if m.group(1)[0].isdigit() else f"h_{{{m.group(1)[1]}}}"
        if re.fullmatch(r"_fr\d+", name) and int(name[3:]) < len(self.free):
            return f"q_{{{self.free[int(name[3:])]}}}"  # a free joint's value: a parameter of the formulas
        m = _CONST.match(name)
        if m:
            kind, i = m.groups()
            angle = r"\alpha" if kind[1] == "a" else r"\theta"
            return f"{kind[0]}_{{{angle}_{{{i}}}}}"
        m = _KCONST.match(name)
        if m:
            return rf"\bar{{{m.group(2)}}}_{{{m.group(1)}}}"
        if name == "~D":
            return r"\mathsf{D}"
        m = _POSEQ.match(name)
        if m:
            return rf"\pi_{{{m.group(1)}}}"
        m = _TEMP.match(name)
        if m:
            return f"{m.group(1)}_{{{m.group(2)}}}"
        return r"\mathit{" + escape_text(name) + "}"

    def angle(self, digits: str) -> Angle:
        return self.angles[digits]

    def add_angle(self, ang: Angle) -> bool:
        """Register a combined angle; False when its name is taken by a different signed sum."""
        have = self.angles.get(ang.digits)
        if have is None or ang.digits not in self.registered:
            self.angles[ang.digits] = ang
            self.registered.add(ang.digits)
            return True
        return have == ang

    def trig_pairs(self, expr) -> list[tuple[sp.Symbol, sp.Symbol]]:
        names = {str(s) for s in expr.free_symbols}
        out = []
        for d, ang in self.angles.items():
            if "c" + d in names or "s" + d in names:
                out.append((ang.c, ang.s))
        return out


def _walk(steps):
    for st in steps:
        yield st
        if st.singular is not None:
            yield from _walk(st.singular.rest)


class DocPrinter(LatexPrinter):
    """LaTeX of plan expressions with the document's symbol names and fixed float formatting."""

    def __init__(self, notation: Notation):
        super().__init__({"mul_symbol": None, "inv_trig_style": "abbreviated"})
        self.notation = notation

    def _print_Symbol(self, expr, style="plain"):
        return self.notation.latex(expr.name)

    def doprint(self, expr):
        if isinstance(expr, sp.Basic) and _larger_than(expr, DISPLAY_MAX_NODES):
            # pages of terms teach nothing and take minutes to typeset: the size, and where the formula is
            terms = len(sp.Add.make_args(expr))
            return (rf"\left[\text{{{'a sum of ' + str(terms) + ' terms' if terms > 1 else 'a long product'}, "
                    rf"printed in full in the generated solver}}\right]")
        # constants that are not simple fractions print as decimals (never 66397867/100000000)
        if isinstance(expr, sp.Basic):
            expr = expr.xreplace({r: sp.Float(r, 17) for r in expr.atoms(sp.Rational) if not _simple(r)})
        return super().doprint(expr)

    def _print_Float(self, expr):
        return format_decimal(float(expr))

    def _print_atan2(self, expr):
        return r"\operatorname{atan2}\left(" + self._print(expr.args[0]) + ", " + self._print(expr.args[1]) + r"\right)"


def _simple(r: sp.Rational) -> bool:
    """A rational that reads well as it is: an integer below 10^8, or p/q with a small q of trig tables."""
    if r.q == 1:
        return abs(r.p) < 10 ** 8
    return r.q in (2, 3, 4, 6, 8, 12) and abs(r.p) < 100


def format_decimal(x: float, digits: int = 8) -> str:
    r"""A constant as a decimal of at most `digits` significant digits; tiny or huge ones as m \cdot 10^{k}."""
    if x == 0 or not math.isfinite(x):
        return "0" if x == 0 else str(x)
    k = math.floor(math.log10(abs(x)))
    if -4 <= k < 8:
        text = f"{x:.{min(max(digits - 1 - k, 0), 8)}f}"  # no run of 9 digits, even after the point
        text = text.rstrip("0").rstrip(".") if "." in text else text
        return "0" if text in ("-0", "") else text
    mant = f"{x / 10.0 ** k:.{digits - 1}f}".rstrip("0").rstrip(".")
    return rf"{mant} \cdot 10^{{{k}}}"


def format_float(x: float, digits: int = 6) -> str:
    """Fixed, platform-independent float text: up to `digits` decimals, no trailing zeros, no -0."""
    text = f"{x:.{digits}f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def format_tol(x: float) -> str:
    """10^{-14} for powers of ten, else a short scientific number."""
    if x <= 0:
        return "0"
    import math

    k = round(math.log10(x))
    if abs(x - 10.0 ** k) <= 1e-9 * x:
        return f"10^{{{k}}}"
    mant, exp = f"{x:.2e}".split("e")
    return rf"{mant} \cdot 10^{{{int(exp)}}}"


# ---------------------------------------------------------------------------------- trig algebra
# A trig polynomial is a dict {monomial: coefficient}; a monomial is a sorted tuple of
# (symbol name, exponent) over cos/sin symbols; coefficients are SymPy expressions free of them.


class Trig:
    """Exact rewriting of polynomials in cos/sin symbols (see the module docstring)."""

    def __init__(self, notation: Notation):
        self.nt = notation
        self._memo: dict = {}

    # conversion ---------------------------------------------------------------------------
    def _is_trig(self, name: str) -> bool:
        m = _TRIG.match(name)
        return bool(m) and m.group(2) in self.nt.angles

    def to_poly(self, expr) -> dict:
        terms: dict = {}  # monomial -> its coefficient's terms, summed once (a running sum is quadratic)
        for term in sp.Add.make_args(sp.expand(as_expr(expr))):
            mono, coeff = {}, []
            for f in sp.Mul.make_args(term):
                base, exp = f.as_base_exp()
                if base.is_Symbol and self._is_trig(base.name) and exp.is_Integer and exp > 0:
                    mono[base.name] = mono.get(base.name, 0) + int(exp)
                else:
                    coeff.append(f)
            terms.setdefault(tuple(sorted(mono.items())), []).append(sp.Mul(*coeff))
        return _clean({m: sp.Add(*cs) for m, cs in terms.items()})

    @staticmethod
    def to_expr(poly: dict) -> sp.Expr:
        return sp.Add(*[c * sp.Mul(*[S(n) ** e for n, e in m]) for m, c in sorted(poly.items(), key=_mkey)])

    # identities ----------------------------------------------------------------------------
    def reduce(self, poly: dict) -> dict:
        """Canonical form: s^2 -> 1 - c^2 for every angle."""
        out: dict = {}
        for m, c in poly.items():
            for m2, c2 in _reduce_monomial(dict(m), "s", "c"):
                _add(out, m2, c * c2)
        return _clean(out)

    def shorter_power_form(self, poly: dict) -> dict:
        """For each angle, c^2 -> 1 - s^2 when that leaves fewer terms."""
        for d in sorted(self.nt.angles):
            cname = "c" + d
            if not any(dict(m).get(cname, 0) >= 2 for m in poly):
                continue
            alt: dict = {}
            for m, c in poly.items():
                for m2, c2 in _reduce_monomial(dict(m), "c", "s", only=d):
                    _add(alt, m2, c * c2)
            alt = _clean(alt)
            if len(alt) < len(poly):
                poly = alt
        return poly

    def combine(self, poly: dict) -> dict:
        """Angle addition wherever it holds exactly, repeated while it removes terms."""
        poly = self.reduce(poly)
        for _ in range(16):
            present = sorted({n[1:] for m in poly for n, _ in m}, key=lambda d: (len(d), d))
            best = None
            for i, dj in enumerate(present):
                for dk in present[i + 1:]:
                    cand = self._combine_pair(poly, dj, dk)
                    if cand is not None and len(cand[0]) < len(poly) and (best is None or len(cand[0]) < len(best[0])):
                        best = cand
            if best is None:
                break
            poly = best[0]
            for ang in best[1]:
                self.nt.add_angle(ang)
        return self.shorter_power_form(poly)

    def _combine_pair(self, poly: dict, dj: str, dk: str) -> dict | None:
        aj, ak = self.nt.angle(dj), self.nt.angle(dk)
        if set(aj.joints) & set(ak.joints):
            return None
        names = {"c" + dj, "s" + dj, "c" + dk, "s" + dk}
        groups: dict = {}
        keep: dict = {}
        for m, coeff in poly.items():
            md = dict(m)
            ej = (md.get("c" + dj, 0), md.get("s" + dj, 0))
            ek = (md.get("c" + dk, 0), md.get("s" + dk, 0))
            if sum(ej) == 1 and sum(ek) == 1:
                rest = tuple((n, e) for n, e in m if n not in names)
                groups.setdefault(rest, {})[(ej[0], ek[0])] = coeff
            else:
                _add(keep, m, coeff)
        if not groups:
            return None
        sum_ang = self._joined(aj, ak, 1)
        diff_ang = self._joined(aj, ak, -1)
        changed = False
        used = []
        zero, half = sp.Integer(0), sp.Rational(1, 2)
        out = dict(keep)
        for rest, g in groups.items():
            A, B = g.get((1, 1), zero), g.get((1, 0), zero)  # cj ck, cj sk
            C, D = g.get((0, 1), zero), g.get((0, 0), zero)  # sj ck, sj sk
            P, Q = sp.expand(half * (A - D)), sp.expand(half * (B + C))
            R, Sd = sp.expand(half * (A + D)), sp.expand(half * (C - B))
            if R == 0 and Sd == 0 and sum_ang is not None:
                terms = [(sum_ang.digits, "c", P), (sum_ang.digits, "s", Q)]
                used.append(sum_ang)
            elif P == 0 and Q == 0 and diff_ang is not None:
                ang, flip = diff_ang
                terms = [(ang.digits, "c", R), (ang.digits, "s", flip * Sd)]
                used.append(ang)
            else:
                for (xj, xk), coeff in g.items():
                    mono = dict(rest)
                    mono[("c" if xj else "s") + dj] = 1
                    mono[("c" if xk else "s") + dk] = 1
                    _add(out, tuple(sorted(mono.items())), coeff)
                continue
            changed = True
            for digits, kind, coeff in terms:
                if coeff != 0:
                    mono = dict(rest)
                    mono[kind + digits] = mono.get(kind + digits, 0) + 1
                    _add(out, tuple(sorted(mono.items())), coeff)
        if not changed:
            return None
        for ang in used:
            self.nt.angles.setdefault(ang.digits, ang)  # known to reduce(); dropped again if not chosen
        try:
            return self.reduce(_clean(out)), used
        finally:
            for ang in used:
                if ang.digits not in self.nt.registered:
                    self.nt.angles.pop(ang.digits, None)

    def _joined(self, aj: Angle, ak: Angle, sign: int):
        """The angle aj + sign*ak (and, for differences, the sign of its sine); None on a name clash."""
        items = sorted([(j, s) for j, s in zip(aj.joints, aj.signs)] + [(j, sign * s) for j, s in zip(ak.joints, ak.signs)])
        flip = 1
        if items[0][1] < 0:  # cos(-x) = cos x, sin(-x) = -sin x
            items = [(j, -s) for j, s in items]
            flip = -1
        ang = Angle(tuple(j for j, _ in items), tuple(s for _, s in items))
        have = self.nt.angles.get(ang.digits)
        if have is not None and have != ang:
            return None
        if sign > 0:
            return ang if flip == 1 else None
        return ang, flip

    # display ---------------------------------------------------------------------------------
    def nest(self, poly: dict) -> sp.Expr:
        """Factor out the cos/sin symbol shared by most terms, recursively."""
        if len(poly) < 2:
            return self._leaf(poly)
        counts: dict = {}
        for m in poly:
            for n, _ in m:
                counts[n] = counts.get(n, 0) + 1
        if not counts or max(counts.values()) < 2:
            return self._leaf(poly)
        best = min(counts, key=lambda n: (-counts[n], _name_key(n)))
        inner, outer = {}, {}
        for m, c in poly.items():
            md = dict(m)
            if best in md:
                md[best] -= 1
                if not md[best]:
                    del md[best]
                inner[tuple(sorted(md.items()))] = c
            else:
                outer[m] = c
        inner_e = self.nest(inner)
        args = sp.Add.make_args(inner_e)
        neg = sum(1 for t in args if t.could_extract_minus_sign())
        if len(args) > 1 and 2 * neg > len(args):
            head = sp.Mul(-1, S(best), sp.Add(*[-t for t in args]), evaluate=False)
        else:
            head = S(best) * inner_e
        return sp.Add(head, self.nest(outer)) if outer else head

    def _leaf(self, poly: dict) -> sp.Expr:
        """Terms without a shared cos/sin: common factors pulled out (p_x (a_2 + a_3 c_3) for a_2 p_x + a_3 c_3 p_x)."""
        parts = []
        for m, c in sorted(poly.items(), key=_mkey):
            mono = sp.Mul(*[S(n) ** e for n, e in m])
            parts.append(mono * (_common_factor(c) if isinstance(c, sp.Add) else c))
        e = sp.Add(*parts)
        return _common_factor(e) if len(poly) > 1 else e

    def simplify(self, expr) -> sp.Expr:
        """The display form of a plan expression: combined angles, fewer powers, nested."""
        key = ("simp", expr)
        if key not in self._memo:
            e = as_expr(expr)
            # a very long formula is not made readable by nesting, and factoring it costs minutes: as it is
            self._memo[key] = e if _larger_than(e, SIMPLIFY_MAX_NODES) else self.nest(self._combined(expr))
        return self._memo[key]

    def _combined(self, expr) -> dict:
        key = ("comb", expr)
        if key not in self._memo:
            self._memo[key] = self.combine(self.to_poly(expr))
        return self._memo[key]

    def expanded(self, expr) -> sp.Expr:
        """Combined angles and the shorter power form, expanded (for gcds)."""
        return self.to_expr(self._combined(expr))

    def canonical(self, expr) -> sp.Expr:
        """Expanded, reduced form (for comparisons)."""
        return self.to_expr(self.reduce(self.to_poly(expr)))


SIMPLIFY_MAX_NODES = 600  # expression-tree nodes above which a formula is displayed without re-nesting
DISPLAY_MAX_NODES = 2500  # ... and above which it is not typeset at all (its size is)


def _larger_than(e: sp.Expr, limit: int) -> bool:
    for k, _ in enumerate(sp.preorder_traversal(e)):
        if k >= limit:
            return True
    return False


def _common_factor(e: sp.Expr) -> sp.Expr:
    """A symbolic factor common to all terms, pulled out; numbers and signs alone are left in place."""
    f = sp.factor_terms(e, clear=False)
    if isinstance(f, sp.Add):
        return e
    coeff, rest = f.as_coeff_Mul()
    if isinstance(rest, sp.Add):  # only a number came out
        return e
    return f


def _name_key(name: str):
    return (len(name), name[1:], name[0])


def _mkey(item):
    m, _ = item
    return tuple(_name_key(n) + (e,) for n, e in m)


def _add(out: dict, m, c) -> None:
    out[m] = out[m] + c if m in out else c


def _clean(poly: dict) -> dict:
    out = {}
    for m, c in poly.items():
        c = sp.expand(c)
        if c != 0:
            out[m] = c
    return out


def _reduce_monomial(md: dict, high: str, low: str, only: str | None = None):
    """Yield (monomial, coefficient) of md with high^2 -> 1 - low^2 (high, low in 'c'/'s')."""
    for n, e in sorted(md.items()):
        if n[0] == high and e >= 2 and (only is None or n[1:] == only):
            half, rest = divmod(e, 2)
            other = low + n[1:]
            for t in range(half + 1):
                m2 = dict(md)
                m2[n] = rest
                m2[other] = m2.get(other, 0) + 2 * t
                m2 = {k: v for k, v in m2.items() if v}
                for m3, c3 in _reduce_monomial(m2, high, low, only):
                    yield m3, c3 * sp.binomial(half, t) * (-1) ** t
            return
    yield tuple(sorted(md.items())), sp.Integer(1)


def numeric_values(notation: Notation, symbols, seed: int = 0) -> list[dict]:
    """Three random points where every cos/sin symbol is consistent with random joint angles.

    Pose entries, parameters and other symbols get independent random values: the rewriting in
    this module uses trigonometric identities only, so it must hold at such points.
    """
    import math
    import random

    rng = random.Random(seed)
    points = []
    for _ in range(3):
        theta = {j: rng.uniform(-math.pi, math.pi) for j in range(1, 10)}
        vals = {}
        for sym in symbols:
            name = sym.name
            m = _TRIG.match(name)
            if m and m.group(2) in notation.angles:
                ang = notation.angles[m.group(2)]
                phi = sum(s * theta[j] for j, s in zip(ang.joints, ang.signs))
                vals[sym] = math.cos(phi) if m.group(1) == "c" else math.sin(phi)
                continue
            m = _CONST.match(name)
            if m:
                phi = 0.3 + 0.1 * int(m.group(2))
                vals[sym] = math.cos(phi) if m.group(1)[0] == "c" else math.sin(phi)
                continue
            vals[sym] = rng.uniform(-1.5, 1.5)
        points.append(vals)
    return points


def numeric_equal(notation: Notation, e1, e2, rel: float = 1e-9) -> bool:
    """e1 == e2 at random consistent points (see numeric_values)."""
    e1, e2 = as_expr(e1), as_expr(e2)
    syms = sorted(e1.free_symbols | e2.free_symbols, key=lambda s: s.name)
    for vals in numeric_values(notation, syms):
        v1, v2 = complex(e1.xreplace(vals).evalf()), complex(e2.xreplace(vals).evalf())
        if abs(v1 - v2) > rel * max(1.0, abs(v1), abs(v2)):
            return False
    return True
