"""LaTeX and Markdown backend: the derivation as a document, and its PDF.

The document follows the plan: the DH table, the link transforms and their product, every step in
solution order (its source equation, its named pattern, the solution with branches and guard), the
singular cases, the branch count, and a numeric check that runs the generated Python solver.

Flow: plan -> `DocBuilder` (all SymPy work and printing) -> a context of plain strings -> the
templates latex/derivation.tex.j2 and latex/derivation.md.j2. Nothing from the robot file reaches
the output unescaped: names go through `escape_text` / `escape_markdown` and symbols through the
notation table, so no robot can inject TeX commands or file names.
"""

from __future__ import annotations

import dataclasses
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np
import sympy as sp

from .. import __version__
from ..errors import IkgenError
from ..kinematics import NumericFK, inverse4, link_matrix, matmul4
from ..plan import BRANCH_NAMES, Plan, Step
from ..symbolic import as_expr
from . import numeric_backend as newton_defaults
from .jacobian import frames_of_links, jacobian_of_frames
from .latex_printing import (Angle, DocPrinter, Notation, S, Trig, comment_safe, escape_markdown, escape_text,
                             format_float, format_tol, numeric_equal)
from .render import render

WIDTH = 62  # visible characters of one display line
REF = re.compile(r" ?@@ref:([A-Za-z0-9]+)@@")

COEF = {"a": r"\mathsf{a}", "b": r"\mathsf{b}", "e": r"\mathsf{e}", "D": r"\mathsf{D}"}  # pattern coefficients


def cf(text: str) -> str:
    """«a» -> the typeset pattern coefficient (sans serif, so it never reads as a DH length a_i)."""
    return re.sub("«([abeD])»", lambda m: COEF[m.group(1)], text)


DEGENERATE = {"acos_bsin": cf("«a»^2 + «b»^2"), "cos": cf("«a»^2"), "sin": cf("«b»^2"), "pair": cf("«D»"),
              "linear": cf(r"\textstyle\sum_i «a»_i^2")}

GENERAL_ONCE = ("acos_bsin", "cos", "sin", "pair", "quadratic")  # general formulas shown at the first use only

PATTERNS = {
    "pair": "sine-cosine pair, solved as a linear system, then atan2",
    "acos_bsin": cf("$«a»\\cos\\vartheta + «b»\\sin\\vartheta = «e»$, solved with two atan2"),
    "cos": cf("$«a»\\cos\\vartheta = «e»$"),
    "sin": cf("$«b»\\sin\\vartheta = «e»$"),
    "linear": "linear in the joint value",
    "quadratic": "quadratic in the joint value",
    "quartic": "quadratic in the cosine and sine of the angle: a quartic in the tangent of its half",
    "sum_of_angles": "sum of angles",
    "fixed": "free joint, held at a fixed value",
    "fixed_prismatic": "free joint, held at a fixed value",
    "free": "a free joint of the redundant arm: its value is an input of the solver",
    "free_prismatic": "a free joint of the redundant arm: its value is an input of the solver",
    "swivel": "the arm angle: the rotation of link 3 that carries the shoulder-wrist line and the elbow axis to "
              "their places (a pair of vectors, one rotation)",
    "elimination": "Raghavan-Roth elimination: 14 equations of a line, 8 monomials eliminated linearly, "
                   "a 12 x 12 determinant in one angle (the general 6R path)",
}


class PdfError(IkgenError):
    """pdflatex failed on a generated document."""


# --------------------------------------------------------------------------------- line layout
def visible_width(tex: str) -> float:
    """Rough width of typeset math in characters: fractions count their wider part."""
    total, i, n = 0.0, 0, len(tex)
    while i < n:
        if tex.startswith(r"\frac", i):
            i += 5
            num, i = _group(tex, i)
            den, i = _group(tex, i)
            total += max(visible_width(num), visible_width(den)) + 1
            continue
        ch = tex[i]
        if ch == "\\":
            j = i + 1
            while j < n and tex[j].isalpha():
                j += 1
            cmd = tex[i + 1:j]
            total += 0 if cmd in ("left", "right", "operatorname", "mathit", "bar", "quad") else (5 if cmd == "operatorname" else 1)
            i = max(j, i + 2) if j == i + 1 else j
            continue
        if ch in "_^":
            grp, i2 = _group(tex, i + 1)
            total += 0.6 * visible_width(grp)
            i = i2
            continue
        if ch in "{} ":
            i += 1
            continue
        total += 1.8 if ch in "+-=," else 1
        i += 1
    return total


def _group(tex: str, i: int) -> tuple[str, int]:
    if i < len(tex) and tex[i] == "{":
        depth, j = 0, i
        while j < len(tex):
            if tex[j] == "{":
                depth += 1
            elif tex[j] == "}":
                depth -= 1
                if depth == 0:
                    return tex[i + 1:j], j + 1
            j += 1
        return tex[i + 1:], len(tex)
    return tex[i:i + 1], i + 1


class Quantities:
    """Prints groups of definitions, naming long or repeated subexpressions u_1, u_2, ... on the way."""

    def __init__(self, printer: DocPrinter, letter: str):
        self.p = printer
        self.letter = letter
        self.count = 0

    def _new(self) -> sp.Symbol:
        self.count += 1
        return S(f"~{self.letter}{self.count}")

    def rows(self, items: list[tuple[str, sp.Expr]], share: bool = True, pack: bool = False) -> list[str]:
        """Aligned rows `lhs &= rhs` of the items, preceded by the intermediates they use.

        pack: put consecutive short definitions on one row.
        """
        exprs = [as_expr(e) for _, e in items]
        defs: list[tuple[sp.Symbol, sp.Expr]] = []
        if share and len(exprs) > 0:
            exprs = self._shared(exprs, defs)
        exprs = [self._extract(e, defs, top=True) for e in exprs]
        out = []
        for sym, val in defs:
            out += self._broken(self.p.doprint(sym), val)
        mine = [self._broken(lhs, e) for (lhs, _), e in zip(items, exprs)]
        return out + (pack_rows(mine) if pack else [r for rows in mine for r in rows])

    def _shared(self, exprs, defs):
        """Common sums that occur at least twice and are not tiny become intermediates."""
        counts: dict = {}
        for e in exprs:
            for sub in sp.preorder_traversal(e):
                if isinstance(sub, sp.Add) and len(sub.args) >= 2:
                    counts[sub] = counts.get(sub, 0) + 1
        top = set(exprs) | {-e for e in exprs}
        shared = [s for s, k in counts.items() if k >= 2 and s not in top and visible_width(self.p.doprint(s)) >= 14]
        if not shared:
            return exprs
        # innermost first, in order of appearance
        order = {s: i for i, s in enumerate(sp.preorder_traversal(sp.Tuple(*exprs)))} if len(shared) < 50 else {}
        shared.sort(key=lambda s: (sp.count_ops(s), order.get(s, 0)))
        subs = {}
        for s in shared:
            s2 = s.xreplace(subs)
            sym = self._new()
            defs.append((sym, s2))
            subs[s] = sym
        return [e.xreplace(subs) for e in exprs]

    def _extract(self, e, defs, top=False):
        if e.is_Atom:
            return e
        args = [self._extract(a, defs) for a in e.args]
        if any(a is not b for a, b in zip(args, e.args)):
            e = e.func(*args, evaluate=False) if isinstance(e, sp.Mul) else e.func(*args)
        if not top and isinstance(e, sp.Add) and visible_width(self.p.doprint(e)) > 0.55 * WIDTH:
            sym = self._new()
            defs.append((sym, e))
            return sym
        return e

    def _broken(self, lhs: str, e) -> list[str]:
        """`lhs &= ...` over as many lines as needed, breaking between terms (inside a long product's
        bracket too: \\Bigl( ... \\Bigr) can span lines where \\left( ... \\right) cannot)."""
        text = self.p.doprint(e)
        if visible_width(text) <= WIDTH or not isinstance(e, (sp.Add, sp.Mul)):
            return [f"{lhs} &= {text}"]
        lines, cur = [], ""
        for piece in self._sum_pieces(e):
            if cur and visible_width(cur + piece) > WIDTH:
                lines.append(cur)
                cur = piece
            else:
                cur = (cur + " " + piece) if cur else piece
        lines.append(cur)
        rows = [f"{lhs} &= {lines[0]}"]
        rows += [rf"&\quad {ln}" for ln in lines[1:]]
        return rows

    def _sum_pieces(self, e) -> list[str]:
        """The printed pieces of a sum (its terms with their signs, long terms split further)."""
        out: list[str] = []
        terms = self.p._as_ordered_terms(e, order=None) if isinstance(e, sp.Add) else [e]
        for k, t in enumerate(terms):
            neg = t.could_extract_minus_sign()
            parts = self._term_pieces(-t if neg else t)
            sign = "- " if neg else ("+ " if k else "")
            out += [sign + parts[0]] + parts[1:]
        return out

    def _term_pieces(self, t) -> list[str]:
        """A term (no leading sign) as pieces: a long product opens its widest sum over several lines."""
        tt = self.p.doprint(t)
        if visible_width(tt) <= WIDTH or not isinstance(t, sp.Mul):
            return [tt]
        sums = [f for f in t.args if isinstance(f, sp.Add)]
        if not sums:
            return [tt]
        widest = max(sums, key=lambda f: visible_width(self.p.doprint(f)))
        rest = sp.Mul(*[f for f in t.args if f is not widest])
        head = "" if rest == 1 else self.p.doprint(rest) + " "
        inner = self._sum_pieces(widest)
        if len(inner) == 1:
            return [tt]
        return [head + r"\Bigl(" + inner[0]] + inner[1:-1] + [inner[-1] + r" \Bigr)"]


def pack_rows(groups: list[list[str]], width: float = WIDTH) -> list[str]:
    """Rows of the groups, with consecutive one-line definitions joined: `x &= y, \\quad z = w`."""
    out: list[str] = []
    cur = None
    for rows in groups:
        if len(rows) == 1 and cur is not None and visible_width(cur + rows[0]) + 4 <= width:
            cur = cur + r", \quad " + rows[0].replace("&=", "=", 1)
            continue
        if cur is not None:
            out.append(cur)
            cur = None
        if len(rows) == 1:
            cur = rows[0]
        else:
            out += rows
    if cur is not None:
        out.append(cur)
    return out


# the target vectors of the vector tasks, by target column, and their images in the last frame
VECTOR_NAMES = {4: ("p", "t"), 3: ("u", "w"), 1: ("u", "w")}


# --------------------------------------------------------------------------------- the document
class DocBuilder:
    """Everything symbolic and numeric of the document; `context()` returns plain strings."""

    def __init__(self, plan: Plan):
        self.plan = plan
        self.robot = plan.robot
        self.n = plan.robot.n
        self.nt = Notation(plan)
        self.tr = Trig(self.nt)
        self.p = DocPrinter(self.nt)
        self.q_steps = Quantities(self.p, self.nt.step_letter)
        self.q_fk = Quantities(self.p, self.nt.fk_letter)
        self.step_ids: dict = {}  # id(step) -> number text of the first place it is typeset
        self.typeset: list = []  # (step, number)
        self.sing_seen: list = []
        self.pattern_first: dict = {}  # method -> number of the step that shows its general formulas
        self.free_values: dict = {}  # id(fixed step) -> the value the singular case holds it at

    # helpers --------------------------------------------------------------------------------
    def tex(self, e) -> str:
        return self.p.doprint(as_expr(e))

    def simp(self, e) -> sp.Expr:
        return self.tr.simplify(e)

    def joint_angle(self, j: int) -> str:
        return rf"\theta_{{{j}}}"

    def var_tex(self, st: Step) -> str:
        if st.method == "swivel":
            return "R_{03}"
        if st.is_compound:
            return rf"\varphi_{{{''.join(map(str, st.joints))}}}"
        j = st.joints[0]
        return self.joint_angle(j) if self.robot.joints[j - 1].revolute else f"q_{{{j}}}"

    def cs_tex(self, st: Step) -> tuple[str, str]:
        d = "".join(map(str, st.joints))
        return f"c_{{{d}}}", f"s_{{{d}}}"

    def form_tex(self, form: tuple[int, int], col: int = 4, combo=None, target: str = "", chain: int = 0) -> str:
        """The matrix equation (pose, rotation) or vector equation (the other tasks) of a form (target, chain: as
        Equation's, another matrix than T and its chain's length)."""
        k, m = form
        if self.plan.task.matrix:
            left = ([f"A_{{{i}}}^{{-1}}" for i in range(k, 0, -1)] + [target or "T"]
                    + [f"A_{{{i}}}^{{-1}}" for i in range(chain or self.n, m, -1)])
            right = [f"A_{{{i}}}" for i in range(k + 1, m + 1)] or ["I"]
            return " ".join(left) + " = " + " ".join(right)
        target, local = VECTOR_NAMES[col]
        if combo is not None:
            d, mu = combo
            mu_t = self.tex(self.simp(mu))
            mu_t = f"({mu_t})" if len(sp.Add.make_args(self.simp(mu))) > 1 else mu_t
            target = rf"({target} - {mu_t}\, {VECTOR_NAMES[d][0]})"
            local = rf"({local} - {mu_t}\, {VECTOR_NAMES[d][1]})"
        left = [f"A_{{{i}}}^{{-1}}" for i in range(k, 0, -1)] + [target]
        right = [f"A_{{{i}}}" for i in range(k + 1, m + 1)] + [local]
        return r"\, ".join(left) + " = " + r"\, ".join(right)

    def target(self) -> dict:
        """What the solver reads of the target, and the general form of the equations."""
        task, robot = self.plan.task, self.robot
        n = self.n
        if task.matrix:
            what = "pose" if task.kind == "pose" else "orientation"
            eq = r"A_k^{-1} \cdots A_1^{-1}\, T\, A_n^{-1} \cdots A_{m+1}^{-1} = A_{k+1} \cdots A_m"
            text = ("Every equation below is one entry of a matrix equation" if task.kind == "pose" else
                    "Only the rotation is a target: every equation below is one entry of the rotation part "
                    "(rows and columns 1 to 3) of a matrix equation")
            return dict(kind=task.kind, what=what, vector=False, equation=eq, text=text, defs=[])
        defs = []
        names = {4: ("p", "the tool position"), 3: ("u", "the direction of the tool $z$ axis"),
                 1: ("u", "the direction of the tool $x$ axis")}
        for c in task.columns:
            sym, words = names[c]
            entries = [f"{'r_{' + str(r) + str(c) + '}' if c != 4 else 'p_{' + 'xyz'[r - 1] + '}'}" for r in (1, 2, 3)]
            hom = "1" if c == 4 else "0"
            col = [float(robot.tool[i][c - 1]) for i in range(4)] if robot.tool is not None else \
                [1.0 if i == c - 1 else 0.0 for i in range(4)]
            local = r"\begin{bmatrix} " + " & ".join(format_float(v, 6) for v in col) + r" \end{bmatrix}^{\mathsf T}"
            defs.append(f"{sym} = \\begin{{bmatrix}} {' & '.join(entries)} & {hom} \\end{{bmatrix}}^{{\\mathsf T}} "
                        f"\\text{{ ({words}, the target)}}, \\quad {VECTOR_NAMES[c][1]} = {local}")
        if task.kind == "planar":
            defs.append(r"r_{11} = \cos\varphi,\quad r_{21} = \sin\varphi,\quad r_{31} = 0 \text{ for the target } "
                        r"(x, y, \varphi) = (p_x, p_y, \varphi)")
        what = {"position": "position", "position+direction": "position and the direction of its $z$ axis",
                "planar": "position in the plane and the angle $\\varphi$ of its $x$ axis"}[task.kind]
        locals_ = " and ".join(f"${VECTOR_NAMES[c][1]}$" for c in sorted(task.columns, reverse=True))
        text = (f"The target is the tool's {what}, not its whole pose. With the vectors (homogeneous "
                f"coordinates; {locals_} in the frame of joint {n}"
                f"{', where the tool frame puts them' if robot.tool is not None else ''})")
        eq = r"A_k^{-1} \cdots A_1^{-1}\, p = A_{k+1} \cdots A_" + str(n) + r"\, t"
        if len(task.columns) > 1:
            eq += r", \qquad A_k^{-1} \cdots A_1^{-1}\, u = A_{k+1} \cdots A_" + str(n) + r"\, w"
        combos = any(e.combo is not None for st in _all_steps(self.plan.steps) for e in st.equations)
        return dict(kind=task.kind, what=what, vector=True, equation=eq, defs=defs, text=text, combos=combos)

    def offset_tex(self, j: int) -> str:
        off = self.plan.offsets[j - 1]
        return self.tex(off)

    # sections ------------------------------------------------------------------------------
    def dh_table(self) -> dict:
        robot = self.robot
        rows = []
        for j in robot.joints:
            i = j.index
            q = S(f"q{i}")
            theta = j.theta + q if j.revolute else j.theta
            d = j.d if j.revolute else j.d + q
            lim = "" if j.limits is None else (
                f"$[{format_float(j.limits[0], 4)}, {format_float(j.limits[1], 4)}]$")
            rows.append(dict(i=str(i), type=j.type, a=self.tex(j.a), alpha=self.tex(j.alpha), d=self.tex(d),
                             theta=self.tex(theta), limits=lim))
        modified = robot.convention == "modified"
        head = dict(a=r"a_{i-1}" if modified else "a_i", alpha=r"\alpha_{i-1}" if modified else r"\alpha_i",
                    d="d_i", theta=r"\theta_i")
        link = (r"A_i = R_x(\alpha_{i-1})\, T_x(a_{i-1})\, R_z(\theta_i)\, T_z(d_i)" if modified else
                r"A_i = R_z(\theta_i)\, T_z(d_i)\, T_x(a_i)\, R_x(\alpha_i)")
        params = []
        sample = dict(self.plan.sample_parameters)
        for p in robot.parameters:
            if p.value is not None:
                params.append(dict(sym=self.nt.params[p.name], value=format_float(float(p.value), 6), note=""))
            else:
                params.append(dict(sym=self.nt.params[p.name], value="runtime argument",
                                   note=f"sample value {format_float(sample.get(p.name, float('nan')), 6)}"))
        consts = []
        for name, expr in self.plan.constants:
            sym, value = self.p.doprint(S(name)), self.tex(expr)
            consts.append(dict(sym=sym, value=value, row=f"{sym} &= {value}"))
        return dict(rows=rows, head=head, link=link, has_limits=any(j.limits is not None for j in robot.joints),
                    params=params, constants=consts)

    def link_matrices(self) -> list[dict]:
        out = []
        consts = {name for name, _ in self.plan.constants}
        for j in self.robot.joints:
            i = j.index
            ca, sa = self._fixed_cs(j.alpha, f"_ca{i}", f"_sa{i}", consts)
            if j.revolute:
                ct, st = S(f"c{i}"), S(f"s{i}")
                d = j.d
            else:
                ct, st = self._fixed_cs(j.theta, f"_ct{i}", f"_st{i}", consts)
                d = j.d + S(f"q{i}")
            M = link_matrix(self.robot.convention, ct, st, ca, sa, j.a, d)
            width = sum(max(visible_width(self.tex(as_expr(M[r][c]))) for r in range(4)) + 2 for c in range(4))
            out.append(dict(name=f"A_{{{i}}}", matrix=self.matrix(M), width=width + 4))
        groups, cur = [], []
        for link in out:
            if cur and sum(l["width"] for l in cur) + link["width"] > 1.3 * WIDTH:
                groups.append(cur)
                cur = []
            cur.append(link)
        groups.append(cur)
        return groups

    def link_symbolic(self) -> list[list[list]]:
        """A_i as nested lists over the plan's symbols (constants where the plan uses them)."""
        if getattr(self, "_links", None) is None:
            consts = {name for name, _ in self.plan.constants}
            mats = []
            for j in self.robot.joints:
                i = j.index
                ca, sa = self._fixed_cs(j.alpha, f"_ca{i}", f"_sa{i}", consts)
                a = S(f"_k{i}a") if f"_k{i}a" in consts else j.a
                d = S(f"_k{i}d") if f"_k{i}d" in consts else j.d
                if j.revolute:
                    ct, st = S(f"c{i}"), S(f"s{i}")
                else:
                    ct, st = self._fixed_cs(j.theta, f"_ct{i}", f"_st{i}", consts)
                    d = d + S(f"q{i}")
                mats.append([[as_expr(v) for v in row] for row in link_matrix(self.robot.convention, ct, st, ca, sa, a, d)])
            self._links = mats
        return self._links

    def form_columns(self, form: tuple[int, int], combo=None):
        """Column 4 (position) of both sides of a form, as lists of 4 expanded expressions."""
        k, m = form
        links = self.link_symbolic()
        T = [[S(n) for n in row] for row in (("r11", "r12", "r13", "px"), ("r21", "r22", "r23", "py"), ("r31", "r32", "r33", "pz"))]
        T.append([sp.Integer(0), sp.Integer(0), sp.Integer(0), sp.Integer(1)])

        def apply(M, v):
            return [sp.expand(sum((M[r][c] * v[c] for c in range(4)), sp.Integer(0))) for r in range(4)]

        one = [sp.Integer(0), sp.Integer(0), sp.Integer(0), sp.Integer(1)]
        if not self.plan.task.matrix:  # A_k^-1..A_1^-1 (p - mu u) = A_{k+1}..A_n tool (e4 - mu e_d)
            tool = self.robot.tool

            def column(c):
                return [sp.Rational(repr(float(tool[i][c - 1]))) if tool is not None else sp.Integer(int(i == c - 1))
                        for i in range(4)]

            v = [T[i][3] for i in range(4)]
            w = column(4)
            if combo is not None:
                d, mu = combo
                v = [a - mu * T[i][d - 1] if i < 3 else a for i, a in enumerate(v)]
                w = [a - mu * b for a, b in zip(w, column(d))]
            for i in range(1, k + 1):
                v = apply(inverse4(links[i - 1]), v)
            for i in range(m, k, -1):
                w = apply(links[i - 1], w)
            return v, w
        v = one
        for i in range(m + 1, self.n + 1):  # A_n^-1 ... A_{m+1}^-1 applied right to left
            v = apply(inverse4(links[i - 1]), v)
        v = apply(T, v)
        for i in range(1, k + 1):
            v = apply(inverse4(links[i - 1]), v)
        w = one
        for i in range(m, k, -1):
            w = apply(links[i - 1], w)
        return v, w

    def sum_of_squares(self, eq, prior: list) -> dict | None:
        """The entries behind a sum-of-squares equation, split into known = unknown parts.

        Returns None when the recomputed entries do not reproduce the plan's equation.
        """
        if any(c != 4 for _, c in eq.entries):
            return None
        Lcol, Rcol = self.form_columns(eq.form, eq.combo)
        known = set()
        subs = {}
        for st in prior:
            if st.is_compound:
                ang = Angle(tuple(st.joints), tuple(st.signs))
                m = ang.joints[-1]
                sm = ang.signs[-1]
                others = [(j, sg) for j, sg in zip(ang.joints[:-1], ang.signs[:-1])]
                psi = sum((sg * sp.Symbol(f"_th{j}") for j, sg in others), sp.Integer(0))
                phi = sp.Symbol("_phi")
                cm = sp.expand_trig(sp.cos(sm * (phi - psi)))
                smv = sp.expand_trig(sp.sin(sm * (phi - psi)))
                rep = {sp.cos(phi): ang.c, sp.sin(phi): ang.s}
                for j, _ in others:
                    rep[sp.cos(sp.Symbol(f"_th{j}"))] = S(f"c{j}")
                    rep[sp.sin(sp.Symbol(f"_th{j}"))] = S(f"s{j}")
                subs[S(f"c{m}")] = sp.expand(cm.xreplace(rep))
                subs[S(f"s{m}")] = sp.expand(smv.xreplace(rep))
                known |= {ang.c.name, ang.s.name}
            else:
                for j in st.joints:
                    known |= {f"c{j}", f"s{j}", f"q{j}"}
        joint_syms = {f"{p}{j.index}" for j in self.robot.joints for p in "csq"}
        K, U = [], []
        for r, c in eq.entries:
            E = self.tr.canonical((Lcol[r - 1] - Rcol[r - 1]).xreplace(subs))
            kn, un = [], []
            for t in sp.Add.make_args(E):
                names = {x.name for x in t.free_symbols}
                (un if (names & joint_syms) - known else kn).append(t)
            K.append(self.tr.canonical(sp.Add(*kn)))
            U.append(self.tr.canonical(-sp.Add(*un)))
        lhs = sum((k * k for k in K), sp.Integer(0))
        rhs = sum((u * u for u in U), sp.Integer(0))
        if not numeric_equal(self.nt, lhs - rhs, eq.lhs - eq.rhs):
            return None
        return dict(K=K, U=U, lhs=lhs)

    @staticmethod
    def _fixed_cs(angle, cname, sname, consts):
        if cname in consts:
            return S(cname), S(sname)
        return sp.cos(angle), sp.sin(angle)

    def matrix(self, M) -> str:
        rows = [" & ".join(self.tex(as_expr(v)) for v in row) for row in M]
        return r"\begin{bmatrix} " + r" \\ ".join(rows) + r" \end{bmatrix}"

    def fk(self) -> dict:
        entries = [[self.simp(e) for e in row] for row in self.plan.fk]
        widths = [visible_width(self.tex(e)) for row in entries for e in row]
        name = f"T_{{0}}^{{{self.n}}}"
        if max(widths) <= 16 and sum(widths) <= 4 * WIDTH:
            full = [list(row) for row in entries] + [[0, 0, 0, 1]]
            return dict(matrix=f"{name} = A_{{1}} \\cdots A_{{{self.n}}} = " + self.matrix(full), rows=[])
        items = [(f"t_{{{r + 1}{c + 1}}}", entries[r][c]) for r in range(3) for c in range(4)]
        return dict(matrix=f"{name} = A_{{1}} \\cdots A_{{{self.n}}} = " + r"\begin{bmatrix} t_{11} & t_{12} & t_{13} & t_{14} \\ "
                    r"t_{21} & t_{22} & t_{23} & t_{24} \\ t_{31} & t_{32} & t_{33} & t_{34} \\ 0 & 0 & 0 & 1 \end{bmatrix}",
                    rows=self.q_fk.rows(items))

    def notation(self) -> list[str]:
        """Definitions of the compound angles that appear (after all steps were typeset)."""
        out = []
        for d, ang in sorted(self.nt.angles.items(), key=lambda kv: (len(kv[0]), kv[0])):
            if len(ang.joints) > 1:
                out.append(rf"c_{{{d}}} = \cos({ang.latex()}),\quad s_{{{d}}} = \sin({ang.latex()})")
        return out

    # steps -----------------------------------------------------------------------------------
    def step_block(self, st: Step, number: str, prior: list) -> dict:
        label = "step" + number.replace(".", "x")
        self.step_ids[id(st)] = (number, label)
        self.typeset.append((st, number))
        var = self.var_tex(st)
        if st.method == "elimination":
            title = "$" + ", ".join(f"q_{{{j}}}" for j in st.joints) + "$ (the general 6R elimination)"
        elif st.method == "swivel":
            title = r"$R_{03}$ from the arm angle $\psi$"
        elif st.is_compound:
            ang = Angle(tuple(st.joints), tuple(st.signs))
            title = f"${var} = {ang.latex()}$"
        elif self.robot.joints[st.joints[0] - 1].revolute:
            title = f"$q_{{{st.joints[0]}}}$ (revolute joint {st.joints[0]})"
        else:
            title = f"$q_{{{st.joints[0]}}}$ (prismatic joint {st.joints[0]})"
        sources, eq_rows, sos_rows = [], [], []
        self.sos = None
        entry_groups: dict = {}
        vector = not self.plan.task.matrix
        for eq in st.equations:
            if eq.kind == "entry":
                key = (eq.form, eq.entries[0][1], eq.combo, "", 0) if vector else (eq.form, 4, None, eq.target, eq.chain)
                entry_groups.setdefault(key, []).extend(eq.entries)
        for (form_key, col, combo, target, chain), entries in entry_groups.items():
            if vector:
                where = ", ".join(str(r) for r, _ in entries)
                sources.append(f"row{'s' if len(entries) > 1 else ''} {where} of ${self.form_tex(form_key, col, combo)}$")
            else:
                where = ", ".join(f"({r},{c})" for r, c in entries)
                sources.append(f"entr{'ies' if len(entries) > 1 else 'y'} {where} of ${self.form_tex(form_key, target=target, chain=chain)}$")
        for eq in st.equations:
            if eq.kind == "distance":  # an SRS arm's elbow (ikgen.swivel)
                sources.append(r"the squared distance $|W - S|^2$ from the shoulder point $S$ to the wrist point $W$, "
                               r"from the pose and from the elbow: $W - S = R_{03} (A_4 w_4 - s_3)$, and $R_{03}$ keeps lengths")
                eq_rows += self.equation_rows(self.simp(eq.lhs), self.simp(eq.rhs))
                continue
            where = ", ".join(str(r) if vector else f"({r},{c})" for r, c in eq.entries)
            form = f"${self.form_tex(eq.form, eq.entries[0][1], eq.combo, eq.target, eq.chain)}$"
            if eq.kind == "sum_of_squares":
                self.sos = self.sum_of_squares(eq, prior)
                if self.sos is not None:
                    sources.append(f"{'rows' if vector else 'entries'} {where} of {form}")
                    syms = []
                    for K, U in zip(self.sos["K"], self.sos["U"]):
                        Ks = self.simp(K)
                        eq_rows += self.equation_rows(Ks, self.simp(U))
                        syms.append((self.q_steps._new(), Ks) if visible_width(self.tex(Ks)) > 8 else (None, Ks))
                    self.sos["syms"] = syms
                    total = sum(((x if x is not None else k) ** 2 for x, k in syms), sp.Integer(0))
                    sos_rows = [f"{self.tex(total)} &= {self.tex(self.simp(eq.rhs))}"]
                    named = [self.tex(x) for x, _ in syms if x is not None]
                    self.sos["text"] = ("Squaring and adding, the unknown rotation drops out"
                                        + (f" (${', '.join(named)}$ are the left-hand sides above):" if named else ":"))
                    continue
                sources.append(f"the sum of the squares of {'rows' if vector else 'entries'} {where} of {form} "
                               "(the rotation of the joints in between drops out)")
            elif eq.kind == "pair_squares":
                sources.append(f"two equations from entries {where} of {form} (the position entries squared and added "
                               "count as one) whose coefficient vectors in the cosine and sine of another joint are "
                               "orthogonal with lengths in a constant ratio: squared and added with constant weights, "
                               "that joint drops out (Pieper's elimination)")
            eq_rows += self.equation_rows(self.simp(eq.lhs), self.simp(eq.rhs))
        if st.method == "elimination":
            sources, eq_rows = self.elimination_equations(st)
        body = getattr(self, "_m_" + st.method)(st)
        pattern = PATTERNS[st.method]
        if st.method in GENERAL_ONCE and body["general"]:
            first = self.pattern_first.setdefault(st.method, number)
            if first != number:
                body["general"] = []
                pattern += f" (formulas in Step @@ref:{'step' + first.replace('.', 'x')}@@)"
        if self.sos is not None and self.sos.get("syms"):
            defs = [(self.tex(x), k) for x, k in self.sos["syms"] if x is not None]
            body["inputs"] = self.q_steps.rows(defs, share=False) + body["inputs"]
        return dict(number=number, label=label, title=title, method=st.method, pattern=pattern,
                    sources=sources, eq_rows=eq_rows, sos_rows=sos_rows,
                    sos_text=self.sos["text"] if self.sos is not None and "text" in self.sos else "", **body)

    def equation_rows(self, lhs, rhs) -> list[str]:
        """`lhs &= rhs` rows; long sides are broken between terms, the left side right-aligned."""
        lt, rt = self.tex(lhs), self.tex(rhs)
        if visible_width(lt) + visible_width(rt) <= WIDTH:
            return [f"{lt} &= {rt}"]
        if visible_width(lt) <= 0.45 * WIDTH:
            return self.q_steps.rows([(lt, rhs)], share=False)
        lines = [r.split("&=", 1)[1].strip() if i == 0 else r.replace(r"&\quad", "").strip()
                 for i, r in enumerate(self.q_steps._broken("", lhs))]
        rows = [ln for ln in lines[:-1]]
        tail = self.q_steps.rows([(lines[-1], rhs)], share=False)
        return rows + tail

    def input_value(self, value) -> sp.Expr:
        """An input for display: in terms of the squared left-hand sides of a sum of squares, when shorter."""
        disp = self.simp(value)
        if self.sos is None or "syms" not in self.sos:
            return disp
        total = sum(((x if x is not None else k) ** 2 for x, k in self.sos["syms"]), sp.Integer(0))
        base = self.tr.canonical(value)
        for sign in (1, -1):
            rem = sp.expand(base - sign * self.tr.canonical(self.sos["lhs"]))
            if len(sp.Add.make_args(rem)) < len(sp.Add.make_args(base)):
                return sign * total + self.simp(rem)
        return disp

    def _finish_angle(self, st: Step) -> list[str]:
        """q_j from the DH angle, when the joint has an offset."""
        if st.is_compound:
            return []
        j = st.joints[0]
        off = self.plan.offsets[j - 1]
        if off == 0 or not self.robot.joints[j - 1].revolute:
            return []
        return [f"q_{{{j}}} &= {self.tex(S('theta_tmp') - off).replace(self.tex(S('theta_tmp')), self.joint_angle(j))}"]

    def _m_acos_bsin(self, st: Step) -> dict:
        var = self.var_tex(st)
        c, s = self.cs_tex(st)
        a, b, e = (self.input_value(st.input(k)) for k in ("a", "b", "e"))
        k = self.branch_sign(st)
        method = st.method
        solution = []
        if method == "acos_bsin":
            general = [cf(f"«a» {c} + «b» {s} &= «e»"),
                       cf(rf"{var} &= \operatorname{{atan2}}(«b», «a») + \operatorname{{atan2}}\left({k} \sqrt{{«a»^2 + «b»^2 - «e»^2}}, «e»\right)")]
            inputs = self.q_steps.rows([(cf("«a»"), a), (cf("«b»"), b), (cf("«e»"), e)], pack=True)
            guard, deg = cf("«a»^2 + «b»^2 - «e»^2 \\ge 0"), cf("«a»^2 + «b»^2")
        else:
            coef, name = (a, "«a»") if method == "cos" else (b, "«b»")
            first, second = (c, s) if method == "cos" else (s, c)
            sign = "" if method == "cos" else "-"
            general = [cf(f"{name} {first} &= «e»"),
                       cf(rf"{first} &= \frac{{«e»}}{{{name}}}, \quad {second} = {sign}{k} \frac{{\sqrt{{{name}^2 - «e»^2}}}}{{{name}}}, \quad "
                          rf"{var} = \operatorname{{atan2}}({s}, {c})")]
            inputs = self.q_steps.rows([(cf(name), coef), (cf("«e»"), e)], pack=True)
            guard, deg = cf(f"{name}^2 - «e»^2 \\ge 0"), cf(f"{name}^2")
            if coef.is_number:
                # with a numeric coefficient the root is sqrt(1 - first^2) up to the coefficient's sign
                sg = (1 if coef > 0 else -1) * (1 if method == "cos" else -1)
                solution = self.q_steps.rows([(first, self.simp(e / coef))], share=False)
                solution.append(f"{second} &= {'-' if sg < 0 else ''}{k} \\sqrt{{1 - {first}^2}}")
            else:  # the textbook's closed form, e.g. c_2 = (x^2 + y^2 - a_1^2 - a_2^2) / (2 a_1 a_2)
                solution = self.q_steps.rows([(first, self._ratio(e, coef))], share=False)
        notes = [f"Reachable when ${guard}$ (at equality the two branches coincide: one solution)."]
        self._degenerate_note(st, notes, deg)
        return dict(general=general, inputs=inputs, solution=solution + self._finish_angle(st), notes=notes,
                    branches=f"two branches, ${k} = \\pm 1$")

    _m_cos = _m_acos_bsin
    _m_sin = _m_acos_bsin

    def _degenerate_note(self, st: Step, notes: list, deg: str) -> None:
        if st.measure is None:
            return
        m = self.simp(st.measure)
        if m.is_number:
            return
        tol = format_tol(st.tol)
        if st.singular is not None:
            notes.append(f"Degenerate when $|{deg}| < {tol}$: see the singular case @@ref:{self._sing_label(st)}@@.")
        else:
            notes.append(f"No solution from this step when ${deg} \\le {tol}$.")

    def _m_pair(self, st: Step) -> dict:
        var = self.var_tex(st)
        c, s = self.cs_tex(st)
        vals = {k: st.input(k) for k in ("a1", "b1", "e1", "a2", "b2", "e2")}
        C = vals["e1"] * vals["b2"] - vals["e2"] * vals["b1"]
        Sn = vals["a1"] * vals["e2"] - vals["a2"] * vals["e1"]
        D = st.measure if st.measure is not None else vals["a1"] * vals["b2"] - vals["a2"] * vals["b1"]
        general = [cf(rf"«a»_1 {c} + «b»_1 {s} &= «e»_1, \quad «a»_2 {c} + «b»_2 {s} = «e»_2"),
                   cf(rf"{c} &= \frac{{«e»_1 «b»_2 - «e»_2 «b»_1}}{{«D»}}, \quad {s} = \frac{{«a»_1 «e»_2 - «a»_2 «e»_1}}{{«D»}}, \quad "
                      r"«D» = «a»_1 «b»_2 - «a»_2 «b»_1"),
                   rf"{var} &= \operatorname{{atan2}}({s}, {c})"]
        items = [(cf(f"«{k[0]}»_{k[1]}"), self.simp(v)) for k, v in vals.items()]
        Cx, Sx, Dx = (self.tr.expanded(x) for x in (C, Sn, D))
        if Dx.is_number:
            sol = [(c, self.simp(sp.expand(Cx / Dx))), (s, self.simp(sp.expand(Sx / Dx)))]
        else:
            g = _monomial_content([Cx, Sx, Dx])
            if g != 1:
                Cx, Sx, Dx = (sp.expand(x / g) for x in (Cx, Sx, Dx))
                sol = [(c, self._ratio(Cx, Dx)), (s, self._ratio(Sx, Dx))]
            else:  # divide by the D defined above
                sol = [(c, self.simp(Cx) / S("~D")), (s, self.simp(Sx) / S("~D"))]
        rows = self.q_steps.rows(items + [(cf("«D»"), self.simp(D))], pack=True)
        if sum(visible_width(self.tex(e)) for _, e in sol) > 2.5 * WIDTH:
            sol = []  # the general formulas above with these coefficients read better than the expanded ones
        solution = self.q_steps.rows(sol) + [rf"{var} &= \operatorname{{atan2}}({s}, {c})"] + self._finish_angle(st)
        notes = []
        self._degenerate_note(st, notes, cf("«D»"))
        return dict(general=general, inputs=rows, solution=solution, notes=notes, branches="one branch")

    # the general 6R path -------------------------------------------------------------------------
    def _monomials(self, joints) -> list:
        """The mixed-radix monomials of the joints: (1, c_j, s_j) or (1, q_j, q_j^2) each."""
        out = [sp.Integer(1)]
        for j in joints:
            if self.robot.joints[j - 1].revolute:
                base = (sp.Integer(1), S(f"c{j}"), S(f"s{j}"))
            else:
                base = (sp.Integer(1), S(f"q{j}"), S(f"q{j}") ** 2)
            out = [m * b for m in out for b in base]
        return out

    def elimination_equations(self, st: Step) -> tuple[list[str], list[str]]:
        """The arranged loop closure and its 14 equations, each side a polynomial in its joints."""
        elim = st.elimination
        arr = elim.arrangement
        e, (p1, p2), u, (a, b) = arr.eliminated, arr.pair, arr.univariate, arr.others
        inv = "^{-1}" if arr.reverse else ""
        prime = "'" if arr.reverse else ""

        def z(j):
            return f"Z_{{{j}}}{inv}"

        def g(j):
            return f"G_{{{j}}}{prime}"

        loop = (rf"{z(u)}\, {g(u)}\, {z(a)}\, {g(a)}\, {z(b)}\, {g(b)} \begin{{bmatrix}} P_{{{e}}} \\ e_z \end{{bmatrix}} "
                rf"&= \left({g(e)}\, {z(p1)}\, {g(p1)}\, {z(p2)}\, {g(p2)}\right)^{{-1}} \begin{{bmatrix}} O \\ e_z \end{{bmatrix}}")
        direction = ("read from the tip to the base (every screw inverted, $G'$ the inverted fixed links)" if arr.reverse
                     else "read from the base to the tip")
        n = self.robot.n
        held = ""
        if self.robot.free:
            merged = []
            for f in self.robot.free:
                prev = max((j for j in arr.joints if j < f), default=arr.joints[-1])
                known = (rf"$c_{{{f}}}, s_{{{f}}}$" if self.robot.joints[f - 1].revolute else rf"$q_{{{f}}}$")
                merged.append(rf"$Z_{{{f}}}$ in $G_{{{prev}}}$, with {known} known")
            held = ("; the screw of each free joint, at its given value, is part of the fixed link before it: "
                    + ", ".join(merged))
        sources = [rf"the loop closure $Z_1 G_1 \cdots Z_{{{n}}} G_{{{n}}} = I$ (screws $Z_j = R_z(\theta_j) T_z(d_j)$, fixed links "
                   rf"$G_j$, the pose in the link after joint {n}{held}), {direction} and started at joint {e}, whose screw "
                   rf"leaves its own axis (a point $P_{{{e}}}$ on it and its direction $e_z$) in place; for the line "
                   rf"$(p, l)$ on each side, the 14 quantities $p$, $l$, $p \cdot p$, $p \cdot l$, $p \times l$ and "
                   rf"$w = (p \cdot p)\, l - 2 (p \cdot l)\, p$ are equal"]
        sources[0] += " (below in the order $p$, $l$, $p \\cdot p$, $p \\cdot l$, $p \\times l$, $w$)"
        rows = [loop]
        lhs_m, rhs_m = self._monomials((u, a, b)), self._monomials((p1, p2))
        for k in range(len(elim.lhs)):
            L = sum((as_expr(c) * m for c, m in zip(elim.lhs[k], lhs_m)), sp.Integer(0))
            R = sum((as_expr(c) * m for c, m in zip(elim.rhs[k], rhs_m)), sp.Integer(0))
            rows += self.equation_rows(_decimal(sp.expand(L)), _decimal(sp.expand(R)))
        return sources, rows

    def _m_elimination(self, st: Step) -> dict:
        elim = st.elimination
        arr = elim.arrangement
        e, (p1, p2), u, (a, b) = arr.eliminated, arr.pair, arr.univariate, arr.others
        xa = f"x_{{{a}}}" if self.robot.joints[a - 1].revolute else f"q_{{{a}}}"
        xb = f"x_{{{b}}}" if self.robot.joints[b - 1].revolute else f"q_{{{b}}}"
        mono = {j: (rf"(1, c_{{{j}}}, s_{{{j}}})" if self.robot.joints[j - 1].revolute else rf"(1, q_{{{j}}}, q_{{{j}}}^2)")
                for j in (u, a, b, p1, p2)}
        general = [
            rf"P\, m_{{{u}{a}{b}}} &= Q\, m_{{{p1}{p2}}}, \quad m_{{{u}{a}{b}}} = {mono[u]} \otimes {mono[a]} \otimes {mono[b]}, "
            rf"\quad m_{{{p1}{p2}}} = {mono[p1]} \otimes {mono[p2]}",
            rf"N\, Q_{{:, 2..9}} &= 0, \quad N \in \mathbb{{R}}^{{6 \times 14}}: \quad N\, (P\, m_{{{u}{a}{b}}} - Q_{{:,1}}) = 0",
            rf"F(\theta_{{{u}}})\, ({xa}^i {xb}^j)_{{i, j \le 2}} &= 0 \quad (6 \times 9; \ "
            + (rf"x_{{{a}}} = \tan(\theta_{{{a}}}/2)" if self.robot.joints[a - 1].revolute else rf"q_{{{a}}}")
            + ", " + (rf"x_{{{b}}} = \tan(\theta_{{{b}}}/2)" if self.robot.joints[b - 1].revolute else rf"q_{{{b}}}") + ")",
            rf"M(\theta_{{{u}}}) &= \begin{{bmatrix}} F \\ {xa} F \end{{bmatrix}} \ (12 \times 12), \quad "
            rf"\det M(\theta_{{{u}}}) = \sum_{{k=-{elim.degree}}}^{{{elim.degree}}} C_k\, e^{{i k \theta_{{{u}}}}}",
        ]
        inputs = self.q_steps.rows([(self.tex(S(name)), _decimal(as_expr(expr))) for name, expr in elim.quantities],
                                   share=False)
        solution = [
            rf"\theta_{{{u}}} &= \arg z, \quad |z| = 1, \quad \textstyle\sum_k C_k z^{{k + {elim.degree}}} = 0",
            rf"v &= \ker M(\theta_{{{u}}}) \propto ({xa}^i {xb}^j): \quad {xa} = v_{{i+1,j}} / v_{{i,j}}, \quad "
            rf"{xb} = v_{{i,j+1}} / v_{{i,j}}",
            rf"m_{{{p1}{p2}}} &= \arg\min \| Q\, m_{{{p1}{p2}}} - P\, m_{{{u}{a}{b}}} \|",
        ]
        u_half = rf"x_{{{u}}} = \tan(\theta_{{{u}}}/2)"
        degree_text = (rf"Why degree {2 * elim.degree}: every row of $M$ is affine in $(c_{{{u}}}, s_{{{u}}})$, so $\det M$ is "
                       rf"a trigonometric polynomial of degree at most 12. With ${u_half}$ it is $(1 + x_{{{u}}}^2)^{{-12}}$ "
                       rf"times a polynomial of degree 24 that has the factor $(1 + x_{{{u}}}^2)^4$ (Raghavan and Roth, "
                       rf"1993): at $x_{{{u}}} = \pm i$ the two rows of each of the four vector equations become "
                       rf"proportional. So $\det M$ has degree {elim.degree} in $e^{{i\theta_{{{u}}}}}$, "
                       rf"{2 * elim.degree} roots on the unit circle at most; ikgen measured the degree on sampled poses.")
        trials = "; ".join(f"$e = {t.eliminated}${' (reversed)' if t.reverse else ''}: {escape_text(v)}"
                           for t, v in elim.trials)
        notes = [
            (r"The pose enters only through the quantities $\pi_k$ above, the coefficients of the 14 quantities right after "
             r"the link that holds the pose; the entries of $P$ and $Q$ are linear in them." if not self.robot.free else
             r"The pose and the free joints' values enter only through the quantities $\pi_k$ above, the coefficients of "
             r"the 14 quantities right after the links that hold them; the entries of $P$ and $Q$ are linear in them."),
            (rf"Per pose the solver samples $\det M$ at {elim.samples} angles and takes its coefficients $C_k$ by an FFT."
             if not elim.eig else
             rf"Per pose the solver takes the real roots $\theta_{{{u}}}$ without expanding $\det M$ (Manocha and Canny): "
             rf"with ${u_half}$, $(1 + x_{{{u}}}^2) M = A_0 + A_1 x_{{{u}}} + A_2 x_{{{u}}}^2$, and the roots are the "
             rf"eigenvalues of the $24 \times 24$ companion matrix $\begin{{pmatrix}} 0 & I \\ -A_2^{{-1}} A_0 & -A_2^{{-1}} A_1 "
             rf"\end{{pmatrix}}$ (the angle turned first where $A_2$ is nearly singular). For this arm the determinant's "
             rf"coefficients lost configurations: its roots crowd in clusters at every pose, and a root's accuracy from "
             rf"the coefficients depends on the others, where an eigenvalue's does not."),
            degree_text,
            rf"Back-substitution: each real root $\theta_{{{u}}}$ gives $\theta_{{{a}}}, \theta_{{{b}}}$ from the null vector "
            rf"of $M$ (at a multiple root, one vector of monomial form per solution, from a small eigenproblem on the null "
            rf"space), the pair $\theta_{{{p1}}}, \theta_{{{p2}}}$ from the linear system, and $q_{{{e}}}$ from the next "
            rf"step. Every candidate is then polished by Gauss-Newton steps on the forward kinematics, kept when its "
            rf"residual is below $10^{{-9}}$, and kept once.",
            f"Arrangement: {escape_text(arr.describe())}. Tried on sampled poses (error of the best candidate before "
            f"polishing): {trials}.",
        ]
        return dict(general=general, inputs=inputs, solution=solution, notes=notes,
                    branches=f"up to {elim.max_solutions} real roots")

    def _ratio(self, num, den):
        num_s, den_s = self.simp(num), self.simp(den)
        if den_s.could_extract_minus_sign():
            num_s, den_s = self.simp(-num), self.simp(-den)
        return num_s / den_s if den_s != 1 else num_s

    def _m_linear(self, st: Step) -> dict:
        j = st.joints[0]
        num, den = st.input("num"), st.input("den")
        numc, denc = self.tr.expanded(num), self.tr.expanded(den)
        g = _monomial_content([numc, denc])
        if g != 1:
            numc, denc = sp.expand(numc / g), sp.expand(denc / g)
        if len(st.equations) > 1:
            general = [cf(rf"«a»_i q_{{{j}}} &= «e»_i \quad (i = 1, \ldots, {len(st.equations)})"),
                       cf(rf"q_{{{j}}} &= \frac{{\sum_i «a»_i «e»_i}}{{\sum_i «a»_i^2}} \quad \text{{(least squares)}}")]
        else:
            general = [cf(rf"«a» q_{{{j}}} &= «e», \quad q_{{{j}}} = \frac{{«e»}}{{«a»}}")]
        solution = self.q_steps.rows([(f"q_{{{j}}}", self._ratio(numc, denc))])
        notes = []
        if st.singular is None and not self.tr.canonical(den).is_number:
            notes.append(f"No solution from this step when $|{self.tex(self.simp(den))}| \\le {format_tol(st.tol)}$.")
        elif st.singular is not None:
            notes.append(f"Degenerate when the denominator vanishes: see the singular case @@ref:{self._sing_label(st)}@@.")
        return dict(general=general, inputs=[], solution=solution, notes=notes, branches="one branch")

    def _m_quadratic(self, st: Step) -> dict:
        j = st.joints[0]
        k = self.branch_sign(st)
        a, b, e = (self.input_value(st.input(x)) for x in ("a", "b", "e"))
        general = [cf(rf"«a» q_{{{j}}}^2 + «b» q_{{{j}}} + «e» &= 0"),
                   cf(rf"q_{{{j}}} &= \frac{{-«b» + {k} \sqrt{{«b»^2 - 4 «a» «e»}}}}{{2 «a»}}")]
        notes = [cf("Reachable when $«b»^2 - 4«a»«e» \\ge 0$ (a double root gives one solution).")]
        return dict(general=general, inputs=self.q_steps.rows([(cf("«a»"), a), (cf("«b»"), b), (cf("«e»"), e)], pack=True),
                    solution=[], notes=notes, branches=f"two roots, ${k} = \\pm 1$")

    def _m_quartic(self, st: Step) -> dict:
        j = st.joints[0]
        c, s = self.cs_tex(st)
        ks = [self.simp(st.input(x)) for x in ("k0", "kc", "ks", "kcc", "kcs")]
        names = [r"k_0", r"k_c", r"k_s", r"k_{cc}", r"k_{cs}"]
        general = [rf"k_0 + k_c {c} + k_s {s} + k_{{cc}} {c}^2 + k_{{cs}} {c} {s} &= 0",
                   rf"x = \tan(\theta_{{{j}}}/2): \quad (k_0 - k_c + k_{{cc}})\, x^4 + 2 (k_s - k_{{cs}})\, x^3 "
                   rf"+ 2 (k_0 - k_{{cc}})\, x^2 + 2 (k_s + k_{{cs}})\, x + k_0 + k_c + k_{{cc}} &= 0"]
        inputs = self.q_steps.rows([(n, _decimal(k)) for n, k in zip(names, ks) if k != 0], pack=True)
        notes = [rf"The solver takes the real roots of the quartic as the roots on the unit circle of $4 z^2$ times "
                 rf"the equation, $z = e^{{i\theta_{{{j}}}}}$ (no trouble at $\theta_{{{j}}} = \pi$), refines each by "
                 rf"Newton steps on the equation, and keeps roots closer than $10^{{-7}}$ once."]
        return dict(general=general, inputs=inputs, solution=self._finish_angle(st), notes=notes,
                    branches="up to four real roots")

    def _m_sum_of_angles(self, st: Step) -> dict:
        j = st.joints[0]
        comp = self._compound_of(st)
        c, s = self.cs_tex(st)
        if comp is None:
            general = []
        else:
            sj = dict(zip(comp.joints, comp.signs))[j]
            terms = [(sj, rf"\varphi_{{{comp.digits}}}")]  # theta_j = sj (phi - sum_k s_k theta_k)
            terms += [(-sj * sg, rf"\theta_{{{m}}}") for m, sg in zip(comp.joints, comp.signs) if m != j]
            terms.sort(key=lambda t: -t[0])
            text = "".join(("" if k == 0 else " + ") + name if sg > 0 else (" - " if k else "-") + name
                           for k, (sg, name) in enumerate(terms))
            general = [rf"\theta_{{{j}}} &= {text}"]
        rows = self.q_steps.rows([(c, self.simp(st.input("c"))), (s, self.simp(st.input("s")))])
        rows.append(rf"\theta_{{{j}}} &= \operatorname{{atan2}}({s}, {c})")
        return dict(general=general, inputs=[], solution=rows + self._finish_angle(st), notes=[], branches="one branch")

    def _compound_of(self, st: Step) -> Angle | None:
        names = set()
        for _, e in st.inputs:
            names |= {str(x) for x in e.free_symbols}
        for d in sorted(self.nt.plan_compounds):
            ang = self.nt.angle(d)
            if ("c" + d in names or "s" + d in names) and st.joints[0] in ang.joints and len(ang.signs) == len(st.signs):
                return ang
        return None

    def _m_swivel(self, st: Step) -> dict:
        """R03 of an SRS arm from its arm angle (ikgen.swivel): the vectors, then the rotation that maps them."""
        vec = lambda p: r"\begin{pmatrix}" + r" \\ ".join(self.tex(self.simp(st.input(p + x))) for x in "xyz") + r"\end{pmatrix}"  # noqa: E731
        general = [r"d &= W - S, \quad u = d / |d|, \quad h = z_0 \times d \ (x_0 \times d \text{ where } |z_0 \times d| \approx 0), "
                   r"\quad r = h / |h|",
                   r"e_1 &= u, \quad e_2 = \cos\psi\, r + \sin\psi\, (u \times r), \quad e_3 = e_1 \times e_2",
                   r"f_1 &= u_3 / |d|, \quad f_2 = \frac{a_3 - (a_3 \cdot f_1) f_1}{|a_3 \times f_1|}, \quad f_3 = f_1 \times f_2",
                   r"R_{03} &= e_1 f_1^T + e_2 f_2^T + e_3 f_3^T = \begin{pmatrix} \bar{r}_{11} & \bar{r}_{12} & \bar{r}_{13} \\ "
                   r"\bar{r}_{21} & \bar{r}_{22} & \bar{r}_{23} \\ \bar{r}_{31} & \bar{r}_{32} & \bar{r}_{33} \end{pmatrix}"]
        inputs = [f"d &= {vec('d')}", f"u_3 &= {vec('u')}", f"a_3 &= {vec('a')}"]
        notes = [r"$W$ is the wrist point (where the axes of $q_5, q_6, q_7$ meet) and $S$ the shoulder point (where those of "
                 r"$q_1, q_2, q_3$ meet); $u_3 = A_4 w_4 - s_3$ is $W - S$ in link 3's frame and $a_3$ the elbow axis (joint 4's) "
                 r"there. $R_{03}$ maps $u_3$ onto $d$ and $a_3$ onto the direction at angle $\psi$ about $d$ from the "
                 r"horizontal $r$: every rotation of link 3 that keeps the wrist point is one of these. The reference $r$ is "
                 r"undefined where $SW$ is vertical (the arm angle's own singularity), where $x_0 \times d$ takes its place."]
        return dict(general=general, inputs=inputs, solution=[], notes=notes, branches="one branch (psi is a parameter)")

    def _m_fixed(self, st: Step) -> dict:
        j = st.joints[0]
        c, s = self.cs_tex(st)
        value = self.free_values.get(id(st))
        rows = [[f"q_{{{j}}} &= {format_float(value, 6) if value is not None else self.tex(st.input('value'))}"]]
        if st.method == "fixed":
            rows += [[f"{c} &= {self.tex(self.simp(st.input('c')))}"], [f"{s} &= {self.tex(self.simp(st.input('s')))}"]]
        return dict(general=[], inputs=[], solution=pack_rows(rows), notes=[], branches="one branch")

    _m_fixed_prismatic = _m_fixed

    def _m_free(self, st: Step) -> dict:
        j = st.joints[0]
        k = self.robot.free.index(j)
        c, s = self.cs_tex(st)
        rows = [f"q_{{{j}}} &= \\text{{free}}[{k}] \\quad \\text{{(an input of the solver)}}"]
        if st.method == "free":
            rows += [f"{c} &= {self.tex(self.simp(st.input('c')))}", f"{s} &= {self.tex(self.simp(st.input('s')))}"]
        return dict(general=[], inputs=[], solution=rows, notes=[], branches="one branch (a parameter)")

    _m_free_prismatic = _m_free

    def branch_sign(self, st: Step) -> str:
        return f"\\sigma_{{{''.join(map(str, st.joints))}}}"

    # singular cases ------------------------------------------------------------------------------
    def _sing_label(self, st: Step) -> str:
        for other, label in self.sing_seen:
            if other is st.singular or other == st.singular:
                return label
        label = f"sing{len(self.sing_seen) + 1}"
        self.sing_seen.append((st.singular, label))
        return label

    def steps(self, steps, prefix: str, blocks: list, pending: list, prior: list) -> None:
        """Typeset `steps` (a path of the plan after the steps `prior`), queueing their singular cases."""
        k = 0
        prior = list(prior)
        for st in steps:
            prev = self._already(st)
            if prev is not None:
                name = self.var_tex(st) if st.is_compound else f"q_{{{st.joints[0]}}}"
                blocks.append(dict(ref=True, number=prev[0], label=prev[1], title=f"${name}$"))
            else:
                k += 1
                blocks.append(dict(ref=False, **self.step_block(st, f"{prefix}{k}", prior)))
            if st.singular is not None:
                label = self._sing_label(st)
                if label not in [p[1] for p in pending] and label not in self.done_sing:
                    pending.append((st, label, tuple(prior)))
            prior.append(st)

    def _already(self, st: Step):
        for other, number in self.typeset:
            if other is st or (other.var == st.var and other.method == st.method and other.inputs == st.inputs
                               and other.equations == st.equations and other.singular == st.singular):
                return self.step_ids[id(other)]
        return None

    def singular_sections(self, pending: list) -> list[dict]:
        out = []
        idx = 0
        while pending:
            st, label, prior = pending.pop(0)
            if label in self.done_sing:
                continue
            self.done_sing.add(label)
            idx += 1
            sg = st.singular
            number, step_label = self.step_ids[id(st)] if id(st) in self.step_ids else ("?", "")
            measure = self.simp(-sg.measure if self.simp(sg.measure).could_extract_minus_sign() else sg.measure)
            free = sg.free_joint
            fam = ", ".join(f"$q_{{{j}}}$" for j in sg.family)
            text = []
            incons_const = None
            if sg.inconsistent is not None:
                folded = as_expr(sg.inconsistent).xreplace(self.robot.values)
                if folded.is_number:
                    incons_const = folded
            blocks: list = []
            incons_rows: list = []  # the equation left over, displayed between text and after
            after: list = []
            if sg.rest and sg.rest[0].method in ("fixed", "fixed_prismatic"):
                self.free_values[id(sg.rest[0])] = sg.free_value
            if incons_const is not None and incons_const != 0:
                text.append(cf(f"Then the equation of the step reads $0 = «e»$ with $«e» = {self.tex(self.simp(sg.inconsistent))} \\ne 0$: "
                               "no configuration is in this case, and the solver returns no solution for it."))
            else:
                lead, target = "Then", text
                if sg.inconsistent is not None and incons_const is None:
                    text.append(cf("The equation of the step then reads $0 = «e»$ with"))
                    incons_rows = self.q_steps.rows([(cf("«e»"), self.simp(sg.inconsistent))], share=False)
                    after.append(cf(f"unless $«e»^2 \\le 100 \\cdot {format_tol(sg.tol)}$ there is no solution."))
                    lead, target = "Otherwise", after
                target.append(f"{lead} $q_{{{free}}}$ is not fixed by the pose: the solver holds it at "
                            f"$q_{{{free}}} = {format_float(sg.free_value, 6)}$ and runs the steps below instead of "
                            f"the rest of the main path. The free family is {fam}: these joints move together without "
                            f"changing the pose, and the solver reports them with each solution of this case.")
                self.steps(sg.rest, f"S{idx}.", blocks, pending, list(prior))
            deg = DEGENERATE.get(st.method, "D")
            out.append(dict(label=label, number=f"S{idx}", step_number=number, step_label=step_label,
                            var=f"${self.var_tex(st) if st.is_compound else f'q_{{{st.joints[0]}}}'}$", measure=deg, tol=format_tol(sg.tol),
                            measure_rows=self.q_steps.rows([(deg, measure)], share=False),
                            free=f"$q_{{{free}}}$", text=text, incons_rows=incons_rows, after=after, blocks=blocks))
        return out

    # branches ----------------------------------------------------------------------------------------
    def branch_line(self) -> str:
        parts = [(f"${self.var_tex(st) if st.is_compound else f'q_{{{st.joints[0]}}}'}$", st.branches)
                 for st in self.plan.steps if st.branches > 1]
        if not parts:
            return "Every step of the main path has one branch"
        prod = 1
        for _, b in parts:
            prod *= b
        return "Branches of the main path: " + " $\\times$ ".join(f"{v} ({b})" for v, b in parts) + f" $=$ {prod}"

    def branch_names(self) -> list[str]:
        """How the solutions' branches are named (the last column of the numeric check)."""
        names = self.plan.branches
        rules = {
            "shoulder": "the arm point $W$ in front of axis 1 along $z_1 \\times z_2$ (right) or behind it (left)",
            "elbow": "the elbow above the line from the shoulder to the arm point (up) or below it (down)",
            "wrist": "$(z_{a} \\times z_{c}) \\cdot z_{b} > 0$ for the wrist axes $a, b, c$ (flip) or $< 0$ (no-flip)",
        }
        out = []
        for role in names.roles:
            (p, pw), (m, mw) = BRANCH_NAMES[role.kind]
            rule = rules[role.kind]
            if role.kind == "elbow" and role.rule == "horizontal":
                rule = "a clockwise turn about the base $z$ axis from the upper arm to the forearm (up) or not (down)"
            if role.kind == "wrist":
                a, b, c = role.axes
                rule = rule.replace("z_{a}", f"z_{{{a}}}").replace("z_{c}", f"z_{{{c}}}").replace("z_{b}", f"z_{{{b}}}")
                rule = rule.replace("axes $a, b, c$", f"axes {a}, {b}, {c}")
            out.append(f"$q_{{{role.joint}}}$: {role.kind} {pw} ({p}) / {mw} ({m}): {rule}")
        for j in names.signed:
            out.append(f"$q_{{{j}}}$: the root of its step, $q_{{{j}}}+$ for $\\sigma_{{{j}}} = +1$, $q_{{{j}}}-$ for $-1$")
        return out

    # numeric check -------------------------------------------------------------------------------------
    def numeric(self) -> dict:
        from ..verify import free_of, load_module, pose_errors, sample_q
        from .python_backend import emit_python

        robot = self.robot
        params = dict(self.plan.sample_parameters)
        values = {p.name: float(p.value) for p in robot.parameters if p.value is not None}
        values.update(params)
        fk = NumericFK(robot, values)
        # the solver of a copy named "doc_check": nothing of the robot's own name reaches a path or a module name
        probe = dataclasses.replace(self.plan, robot=dataclasses.replace(robot, name="doc_check", source="doc_check"))
        with tempfile.TemporaryDirectory() as tmp:
            name = "_ikgen_doc_check"
            path = os.path.join(tmp, name + ".py")
            with open(path, "w", encoding="utf-8") as fh:
                fh.write(emit_python(probe))
            module = load_module(path, name)
            sys.modules.pop(name, None)
        scale = max(float(module._LENGTH_SCALE), 1e-9)
        best = None
        for seed in range(40):
            rng = np.random.default_rng(1000 + seed)
            q = sample_q(robot, rng, scale)
            q = np.array([self._round_in_limits(v, j) for v, j in zip(q, robot.joints)])
            T = fk(q)
            Q, fams = module.solve_ex(T, limits=False, **free_of(module, q), **params)[:2]
            ok = [pose_errors(fk(sol), T, scale, self.plan.task.kind) for sol in Q]
            found = any(float(np.abs(_angle_diff(robot, sol, q)).max()) < 1e-6 for sol in Q)
            score = (found and not any(fams), len(Q))
            if best is None or score > best[0]:
                best = (score, q, T, Q, fams, ok)
            if found and not any(fams) and len(Q) == self.plan.max_solutions:
                break
        _, q, T, Q, fams, errs = best
        self._sample = (module, q, T, params)  # the Newton section iterates on the same pose
        rows = []
        for i, (sol, (pe, re_)) in enumerate(zip(Q, errs), start=1):
            match = float(np.abs(_angle_diff(robot, sol, q)).max()) < 1e-6
            within = all(j.limits is None or j.limits[0] - 1e-9 <= v <= j.limits[1] + 1e-9 for v, j in zip(sol, robot.joints))
            rows.append(dict(i=str(i), q=[_fixed4(v) for v in sol], pos=_err(pe * scale), rot=_err(re_),
                             branch=_branch_code(module.branch_label(sol, **params)),
                             sample="yes" if match else "", limits="yes" if within else "no"))
        pose = self.matrix([[sp.Float(float(v)) for v in row] for row in np.round(T, 6)])
        return dict(q=[f"q_{{{j.index}}} = {format_float(v, 3)}" for v, j in zip(q, robot.joints)],
                    pose=pose, rows=rows, heads=[f"$q_{{{j.index}}}$" for j in robot.joints],
                    params=[f"{self.nt.params[k]} = {format_float(v, 6)}" for k, v in sorted(params.items())],
                    has_limits=any(j.limits is not None for j in robot.joints),
                    font="small" if robot.n <= 6 else "footnotesize",  # seven joints and more: a narrower table
                    colsep="4pt" if robot.n <= 6 else "2.5pt",
                    rot_head="rot." if self.plan.task.matrix else "dir.",
                    count=f"{len(rows)} solution{'s' if len(rows) != 1 else ''}")

    # Newton-Raphson ------------------------------------------------------------------------------------
    def jacobian_section(self) -> dict:
        """The columns of the geometric Jacobian in terms of z_i and p_i, and the whole matrix when short."""
        robot = self.robot
        std = robot.convention == "standard"
        cols = []
        for j in robot.joints:
            k = j.index - 1 if std else j.index
            z, o = f"z_{{{k}}}", f"p_{{{k}}}"
            top, bottom = (rf"{z} \times (p - {o})", z) if j.revolute else (z, "0")
            cols.append(rf"J_{{{j.index}}} = \begin{{bmatrix}} {top} \\ {bottom} \end{{bmatrix}}")
        lines = [r",\quad ".join(cols[i:i + 3]) for i in range(0, len(cols), 3)]
        full = ""
        if robot.n <= 4:  # larger arms give entries far too long to print
            fr = frames_of_links(self.link_symbolic(), robot.convention, robot.base, robot.tool)
            J = [[self.simp(e) for e in row] for row in jacobian_of_frames(fr, [j.revolute for j in robot.joints])]
            widths = [visible_width(self.tex(e)) for row in J for e in row]
            if max(widths) <= 30 and sum(widths) <= 5 * WIDTH:
                full = "J = " + self.matrix(J)
        base = r"B\, " if robot.base is not None else ""
        return dict(columns=lines, full=full,
                    frame=r"T_0^{i} = " + base + r"A_{1} \cdots A_{i}",
                    frame0="B" if base else "I",
                    tool_point=rf"T_0^{{{self.n}}}" + (r"\, E" if robot.tool is not None else ""),
                    axis=f"z_{{{'i-1' if std else 'i'}}}")

    _TASK_F = {
        "pose": (r"F(q) = \begin{bmatrix} (p(q) - p_d) / L \\ w\big(R(q)\, R_d^{T}\big) \end{bmatrix}",
                 r"the position of the tool point and the rotation vector $w$ of $R R_d^T$ ($|w| \le \pi$); "
                 "all six rows of $J$"),
        "position": (r"F(q) = (p(q) - p_d) / L", "the position of the tool point; rows 1--3 of $J$"),
        "position+direction": (
            r"F(q) = \begin{bmatrix} (p(q) - p_d) / L \\ 2\, (u^T t,\ v^T t) / (1 + z_d^T t) \end{bmatrix}",
            "the position of the tool point and its $z$ axis $t$, with $u, v$ unit vectors across the target "
            "axis $z_d$ (zero only at $t = z_d$); rows 1--3 of $J$ and the derivative of the direction rows"),
        "planar": (r"F(q) = \begin{bmatrix} (x(q) - x_d) / L \\ (y(q) - y_d) / L \\ \varphi(q) - \varphi_d \end{bmatrix}",
                   r"$x, y$ of the tool point and the angle $\varphi$ of the tool $x$ axis about the base $z$ axis "
                   r"(wrapped to $(-\pi, \pi]$); rows 1, 2 of $J$ and the derivative of $\varphi$"),
        "rotation": (r"F(q) = w\big(R(q)\, R_d^{T}\big)", "the rotation vector $w$ of $R R_d^T$; rows 4--6 of $J$"),
    }

    def newton(self) -> dict:
        """The iteration on the sample pose of the numeric check, from a documented start."""
        module, q, T, params = self._sample
        robot = self.robot
        L = float(module._LENGTH_SCALE)
        pv = [params[p.name] for p in robot.free_parameters]
        signs = [1.0 if k % 2 == 0 else -1.0 for k in range(robot.n)]
        q0 = [float(v) + 0.05 * sg * (1.0 if j.revolute else L) for v, sg, j in zip(q, signs, robot.joints)]
        sol, steps, _ = module.solve_numeric_ex(T, q0, restarts=0, limits=False, **params)
        tgt = module._target(module._as_pose(T, **params))
        rows = []
        for k in range(steps + 1):
            qk, _, _ = module._newton(q0, tgt, module.NUMERIC_TOL, k, *pv)
            F, _, _ = module._task_error(*module._pose_jacobian(qk, *pv), tgt)
            rows.append(dict(k=str(k), err=_err(module._max_abs(F))))
        to_sample = sol is not None and float(np.abs(_angle_diff(robot, sol, q)).max()) < 1e-9
        sol2, steps2, starts2 = module.solve_numeric_ex(T, None, limits=False, seed=0, **params)
        formula, what = self._TASK_F[robot.task]
        unit = " [rad]" if all(j.revolute for j in robot.joints) else ""
        start = ", ".join(("+" if sg > 0 else "-") + "0.05" for sg in signs)
        return dict(
            start=rf"q^{{(0)}} = q^{{*}} + ({start})",
            start_note="" if all(j.revolute for j in robot.joints) else " (prismatic entries times $L$)",
            unit=unit,
            converged=sol is not None,
            to_sample=to_sample,
            steps=str(steps),
            rows=rows,
            restart_found=sol2 is not None,
            restart_steps=str(steps2),
            restart_starts=str(starts2),
            task=robot.task,
            formula=formula,
            what=what,
            L=format_float(L, 6),
            tol=format_tol(newton_defaults.TOL),
            damp=format_tol(newton_defaults.DAMP),
            max_step=format_float(newton_defaults.MAX_STEP, 3),
            max_iter=str(newton_defaults.MAX_ITER),
            stall=str(newton_defaults.STALL),
            restarts=str(newton_defaults.RESTARTS),
            starts=str(newton_defaults.NUMERIC_STARTS),
        )

    @staticmethod
    def _round_in_limits(v: float, joint) -> float:
        r = round(float(v), 3)
        if joint.limits is not None:
            lo, hi = joint.limits
            r = min(max(r, math.ceil(lo * 1000) / 1000), math.floor(hi * 1000) / 1000)
        return r

    # everything ----------------------------------------------------------------------------------------
    def context(self) -> dict:
        robot = self.robot
        self.done_sing: set = set()
        dh = self.dh_table()
        links = self.link_matrices()
        fk = self.fk()
        blocks: list = []
        pending: list = []
        self.steps(self.plan.steps, "", blocks, pending, [])
        singular = self.singular_sections(pending)
        jacobian = self.jacobian_section()  # before notation(): its sums of angles must be defined
        base_tool = []
        if robot.base is not None:
            base_tool.append(("B", self.matrix([[sp.Float(v) for v in row] for row in robot.base])))
        if robot.tool is not None:
            base_tool.append(("E", self.matrix([[sp.Float(v) for v in row] for row in robot.tool])))
        offsets = []
        for j in robot.joints:
            off = self.plan.offsets[j.index - 1]
            if j.revolute:
                offsets.append(rf"\theta_{{{j.index}}} = {self.tex(S(f'q{j.index}') + off)}")
            else:
                offsets.append(rf"d_{{{j.index}}} = {self.tex(S(f'q{j.index}') + off)}")
        urdf = None
        if robot.joint_names:
            urdf = dict(chain=f"{robot.base_link} to link {robot.tip_link}",
                        joints=[f"q_{{{j.index}}}" for j in robot.joints], names=list(robot.joint_names),
                        snap=robot.snap.summary() if robot.snap is not None else "")
        free_text = ""
        if robot.free:
            names = ", ".join(f"$q_{{{j}}}$" for j in robot.free)
            free_text = (_note_text(self.plan.free_note) + "."
                         if self.plan.free_note else f"The robot file names {names} as free joints.")
            free_text += (" Their values are inputs of the solver and parameters of every formula below; without "
                          "them, solve() sweeps them over their range.")
        if robot.swivel:
            free_text = (r"The robot file names the arm angle as the free input (free: swivel): the axes of $q_1, q_2, q_3$ "
                         r"meet in the shoulder point $S$ and those of $q_5, q_6, q_7$ in the wrist point $W$, so the pose "
                         r"fixes $W$, the elbow $q_4$ alone sets $|W - S|$, and what is left of the arm's self-motion is "
                         r"the turn of the shoulder-elbow-wrist triangle about the line $SW$. Its angle $\psi$ is measured "
                         r"about $d = W - S$ from the horizontal $z_0 \times d$ to the elbow axis (joint 4's); it is an "
                         r"input of the solver and a parameter of the formulas below (solve() without it sweeps one turn). "
                         r"Step 2 turns $\psi$ and $q_4$ into the rotation $R_{03}$ of link 3; $q_1, q_2, q_3$ follow "
                         r"from $R_{03}$ and $q_5, q_6, q_7$ from the pose, as for a spherical wrist.")
        return dict(
            free_text=free_text,
            urdf=urdf,
            target=self.target(),
            version=__version__,
            name=robot.name,
            source=robot.source,
            convention=robot.convention,
            n=str(self.n),
            dh=dh,
            links=links,
            fk=fk,
            offsets=offsets,
            base_tool=base_tool,
            steps=blocks,
            singular=singular,
            notation=self.notation(),
            branch_line=self.branch_line(),
            branch_names=self.branch_names(),
            max_solutions=str(self.plan.max_solutions),
            needs_check=self.plan.needs_check,
            check_tol=format_tol(self.plan.check_tol),
            numeric=self.numeric(),
            jacobian=jacobian,
            newton=self.newton(),  # after numeric(): the same sample pose
            numeric_plan=self.plan.numeric,
            wrist=self.plan.wrist,  # escaped per target in _context
        )


def _all_steps(steps):
    for st in steps:
        yield st
        if st.singular is not None:
            yield from _all_steps(st.singular.rest)


def _decimal(e: sp.Expr) -> sp.Expr:
    """Rational coefficients as decimals (the printer writes floats with fixed digits)."""
    return e.xreplace({r: sp.Float(r, 17) for r in e.atoms(sp.Rational) if not r.is_Integer})


def _monomial_content(exprs) -> sp.Expr:
    """The largest monomial (symbols and rational) dividing every term of every expression."""
    terms = [t for e in exprs for t in sp.Add.make_args(sp.expand(e)) if t != 0]
    if not terms:
        return sp.Integer(1)
    powers = None
    coeffs = []
    for t in terms:
        c, rest = t.as_coeff_Mul()
        coeffs.append(abs(c))
        p = {}
        for f in sp.Mul.make_args(rest):
            b, e = f.as_base_exp()
            if b.is_Symbol and e.is_Integer and e > 0:
                p[b] = int(e)
        powers = p if powers is None else {b: min(e, p[b]) for b, e in powers.items() if b in p}
    num = sp.Integer(1)
    if all(c.is_Rational for c in coeffs):
        num = sp.gcd_list([sp.Rational(c) for c in coeffs]) if len(coeffs) > 1 else sp.Rational(coeffs[0])
    return num * sp.Mul(*[b ** e for b, e in sorted(powers.items(), key=lambda kv: kv[0].name)])


def _angle_diff(robot, a, b):
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    for i, j in enumerate(robot.joints):
        if j.revolute:
            d[i] = (d[i] + math.pi) % (2 * math.pi) - math.pi
    return d


def _branch_code(label: str) -> str:
    """A branch label in the letters of `solve(T, config=...)`: "shoulder right, elbow up" -> "ru"."""
    letters = {word: letter for pair in BRANCH_NAMES.values() for letter, word in pair}
    out = []
    for part in label.split(", ") if label else []:
        kind, _, word = part.partition(" ")
        out.append(letters.get(word, "?") if word else part)
    return " ".join(out)


def _fixed4(x: float) -> str:
    text = f"{x:.4f}"
    return "0.0000" if text == "-0.0000" else text


def _err(x: float) -> str:
    return "$< 10^{-12}$" if x < 1e-12 else f"${format_tol(float(f'{x:.1e}'))}$"


# --------------------------------------------------------------------------------- targets
def _finish(obj, target: str, name_text):
    """Resolve cross references and text escaping for one target, recursively over the context."""
    if isinstance(obj, dict):
        return {k: _finish(v, target, name_text) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finish(v, target, name_text) for v in obj]
    if isinstance(obj, str):
        if target == "tex":
            return REF.sub(lambda m: r"~\ref{" + m.group(1) + "}", obj)
        return REF.sub(lambda m: " " + _label_number(m.group(1)), obj)
    return obj


_LAST: list = []  # [(plan, context)]: emit_latex and emit_markdown of one plan share the symbolic work


def _label_number(label: str) -> str:
    """step3 -> 3, stepS1x2 -> S1.2, sing2 -> S2 (the numbers the Markdown shows)."""
    if label.startswith("sing"):
        return "S" + label[4:]
    return label[4:].replace("x", ".")


def _context(plan: Plan, target: str) -> dict:
    if _LAST and _LAST[0][0] is plan:
        base = _LAST[0][1]
    else:
        base = DocBuilder(plan).context()
        _LAST[:] = [(plan, base)]
    ctx = _finish(base, target, None)
    esc = escape_text if target == "tex" else escape_markdown
    ctx["name_text"] = esc(plan.robot.name)
    ctx["source_text"] = comment_safe(plan.robot.source)
    ctx["name_tex"] = escape_text(plan.robot.name)
    if base.get("urdf"):  # URDF names are any text: escaped for the target
        u = base["urdf"]
        ctx["urdf"] = dict(chain=esc(u["chain"]), joints=u["joints"], names=[esc(n) for n in u["names"]],
                           snap=esc(u["snap"]))
    ctx["wrist"] = esc(plan.wrist)
    return ctx


def emit_latex(plan: Plan) -> str:
    """Text of <name>_ik.tex: the derivation as a LaTeX article (amsmath, amssymb, geometry only)."""
    return render("latex/derivation.tex.j2", _context(plan, "tex"))


def _note_text(note: str) -> str:
    """A plain-text note of the derivation as LaTeX text: specials escaped, joints as $q_{j}$ and powers of ten
    (10^-13.4) as math."""
    text = escape_text(note)
    text = re.sub(r"10\\\^\{\}(-?[0-9.]*[0-9])", r"$10^{\1}$", text)
    return re.sub(r"\bq(\d+)\b", r"$q_{\1}$", text)


def emit_markdown(plan: Plan) -> str:
    """Text of <name>_ik.md: the same derivation in Markdown with LaTeX math."""
    return re.sub(r"\n{3,}", "\n\n", render("latex/derivation.md.j2", _context(plan, "md")))


# --------------------------------------------------------------------------------- pdf
AUX_SUFFIXES = (".aux", ".log", ".out", ".toc")


def compile_pdf(tex_path: str, timeout: float = 120.0, keep_log: bool = False) -> str | None:
    """Run pdflatex on a generated .tex in its own directory; returns the PDF path, or None without pdflatex.

    Runs with -no-shell-escape and halt-on-error, twice when references need it, with a fixed
    SOURCE_DATE_EPOCH so the PDF is reproducible. Removes the aux and log files afterwards.

    Raises:
        PdfError: pdflatex failed or ran past the timeout; the message quotes the first error lines.
    """
    exe = shutil.which("pdflatex")
    if exe is None:
        return None
    out_dir = os.path.dirname(os.path.abspath(tex_path))
    base = os.path.basename(tex_path)
    stem = os.path.splitext(base)[0]
    env = dict(os.environ, SOURCE_DATE_EPOCH="0", FORCE_SOURCE_DATE="1")
    cmd = [exe, "-interaction=nonstopmode", "-halt-on-error", "-no-shell-escape", base]
    log_path = os.path.join(out_dir, stem + ".log")
    try:
        for run in range(3):
            try:
                proc = subprocess.run(cmd, cwd=out_dir, env=env, stdin=subprocess.DEVNULL, capture_output=True,
                                      timeout=timeout)
            except subprocess.TimeoutExpired:
                raise PdfError(f"{base}: pdflatex ran past {timeout:g} s") from None
            log = _read(log_path)
            if proc.returncode != 0:
                errors = [ln for ln in log.splitlines() if ln.startswith("!")][:3]
                raise PdfError(f"{base}: pdflatex failed: {' '.join(errors) or proc.stdout.decode(errors='replace')[-300:]}")
            if "Rerun to get cross-references right" not in log and "Label(s) may have changed" not in log:
                break
    finally:
        for suffix in AUX_SUFFIXES:
            if keep_log and suffix == ".log":
                continue
            try:
                os.remove(os.path.join(out_dir, stem + suffix))
            except FileNotFoundError:
                pass
    return os.path.join(out_dir, stem + ".pdf")


def _read(path: str) -> str:
    try:
        with open(path, encoding="latin-1") as fh:
            return fh.read()
    except FileNotFoundError:
        return ""
