"""The derivation document: it compiles, it says what the plan says, it is safe and deterministic.

Plans come from the session cache of conftest (the slow part: about 40 s for all examples).
"""

from __future__ import annotations

import dataclasses
import math
import os
import random
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

from ikgen.codegen.latex_backend import PdfError, compile_pdf, emit_latex, emit_markdown
from ikgen.codegen.latex_printing import escape_markdown, escape_text, param_latex
from ikgen.codegen.python_backend import emit_python
from ikgen.pipeline import build_plan, generate
from ikgen.robot import load_robot

from conftest import ARMS, EXAMPLES, cached_plan  # one derivation per robot file per test session

HERE = os.path.dirname(os.path.abspath(__file__))
IDS = [os.path.basename(p) for p in EXAMPLES]
_DOCS: dict = {}


def docs_of(path):
    """(plan, tex, md) of an example, emitted once."""
    path = os.path.abspath(path)
    if path not in _DOCS:
        plan = cached_plan(next(p for p in EXAMPLES + ARMS if os.path.abspath(p) == path))
        _DOCS[path] = (plan, emit_latex(plan), emit_markdown(plan))
    return _DOCS[path]


@pytest.fixture(scope="module", params=EXAMPLES, ids=IDS)
def doc(request):
    return docs_of(request.param)


# test arms whose main path uses the patterns the examples use least (quadratic, sin)
RARE = [p for p in ARMS if os.path.basename(p) in ("cyl_wrist.yaml", "irb140.yaml")]


@pytest.fixture(scope="module", params=RARE, ids=[os.path.basename(p) for p in RARE])
def rare_doc(request):
    return docs_of(request.param)


def test_there_are_examples():
    assert len(EXAMPLES) >= 5


# ------------------------------------------------------------------------------------ compiling
def _compile(tmp_path, name, tex):
    path = tmp_path / f"{name}_ik.tex"
    path.write_text(tex, encoding="utf-8")
    assert shutil.which("pdflatex"), "pdflatex is not installed: apt-get install texlive-latex-base"
    pdf = compile_pdf(str(path), keep_log=True)
    assert pdf is not None
    log = (tmp_path / f"{name}_ik.log").read_text(encoding="latin-1")
    return pdf, log


def test_pdf_compiles_without_errors_or_undefined_references(doc, tmp_path):
    plan, tex, _ = doc
    pdf, log = _compile(tmp_path, plan.robot.name, tex)
    assert os.path.getsize(pdf) > 10_000
    assert not [ln for ln in log.splitlines() if ln.startswith("!")], log[-2000:]
    assert "undefined" not in log.lower(), [ln for ln in log.splitlines() if "ndefined" in ln]
    assert "Rerun to get cross-references right" not in log
    # a line that runs off the page by more than a few characters is a layout bug
    over = [float(x) for x in re.findall(r"Overfull \\hbox \(([\d.]+)pt too wide\)", log)]
    assert all(x < 15.0 for x in over), over
    for suffix in (".aux", ".out", ".toc"):
        assert not (tmp_path / f"{plan.robot.name}_ik{suffix}").exists()


def test_compile_pdf_reports_errors_and_cleans_up(tmp_path):
    path = tmp_path / "broken_ik.tex"
    path.write_text("\\documentclass{article}\\begin{document}\\undefinedmacro\\end{document}\n", encoding="utf-8")
    with pytest.raises(PdfError, match="Undefined control sequence"):
        compile_pdf(str(path))
    assert sorted(os.listdir(tmp_path)) == ["broken_ik.tex"]


def test_compile_pdf_runs_without_shell_escape(tmp_path):
    marker = tmp_path / "pwned"
    path = tmp_path / "shell_ik.tex"
    path.write_text("\\documentclass{article}\\begin{document}\\immediate\\write18{touch " + str(marker)
                    + "}x\\end{document}\n", encoding="utf-8")
    compile_pdf(str(path))
    assert not marker.exists()


def test_generate_writes_tex_md_and_pdf(tmp_path):
    path = os.path.join(HERE, "..", "examples", "planar_2r.yaml")
    paths = generate(path, str(tmp_path), langs=("python",), latex=True, md=True, verify_n=5)
    names = sorted(os.path.basename(p) for p in paths)
    assert names == ["planar_2r_ik.md", "planar_2r_ik.pdf", "planar_2r_ik.py", "planar_2r_ik.tex"]
    assert sorted(os.listdir(tmp_path)) == names


# ------------------------------------------------------------------------------------ contents
def test_document_has_every_part(doc):
    plan, tex, md = doc
    for title in ("Kinematic model", "Forward kinematics", "Solution", "Singular cases", "Solution branches", "Numeric check"):
        assert f"\\section{{{title}}}" in tex
        assert re.search(rf"^## \d {title}$", md, re.M), title
    n_main = len(plan.steps)
    assert len(re.findall(r"\\subsection\*\{Step \d+:", tex)) == n_main
    assert len(re.findall(r"^### Step \d+:", md, re.M)) == n_main
    for st in plan.steps:
        for eq in st.equations:
            if eq.kind == "distance":  # an SRS arm's |W - S|^2 (ikgen.swivel): no entries
                assert "the squared distance $|W - S|^2$" in tex
            elif plan.task.matrix:
                assert f"({eq.entries[0][0]},{eq.entries[0][1]})" in tex
            else:  # rows of the vector equations A_k^-1..A_1^-1 p = A_{k+1}..A_n t
                assert re.search(rf"rows? [0-9, ]*{eq.entries[0][0]}", tex), eq
    assert md.count("```") % 2 == 0
    assert "@@" not in tex and "@@" not in md
    # the numeric check found the sample configuration and every solution reproduces the pose
    rows = re.findall(r"^\d+( & \$-?\d+\.\d{4}\$)+ & (.*?) & (.*?) & (yes|) ", tex, re.M)
    assert rows
    assert any(r[-1] == "yes" for r in rows)
    assert all(r[1] == "$< 10^{-12}$" and r[2] == "$< 10^{-12}$" for r in rows), rows
    branching = [st for st in plan.steps if st.branches > 1]
    if branching:
        count = math.prod(st.branches for st in branching)
        assert f"$=$ {count}" in tex


def test_the_branch_count_of_puma():
    plan, tex, _ = docs_of(os.path.join(HERE, "..", "examples", "puma560.yaml"))
    assert r"$q_{3}$ (2) $\times$ $q_{1}$ (2) $\times$ $q_{5}$ (2) $=$ 8" in tex
    assert "8 solutions (joint limits not applied)" in tex
    assert r"d_{3} \ne 0" in tex  # the q1 singular case cannot occur with a shoulder offset


# ------------------------------------------------------------------------------------ correspondence
class _Parser:
    """Reads back the subset of LaTeX the document's printer writes into a SymPy expression."""

    def __init__(self, text: str):
        self.t = text.replace(r"\left", "").replace(r"\right", "").replace(r"\,", " ").replace(r"\cdot", "*")
        self.i = 0

    def peek(self, s: str) -> bool:
        self.ws()
        return self.t.startswith(s, self.i)

    def ws(self):
        while self.i < len(self.t) and self.t[self.i] == " ":
            self.i += 1

    def eat(self, s: str):
        assert self.peek(s), (s, self.t[self.i:self.i + 30], self.t)
        self.i += len(s)

    def parse(self) -> sp.Expr:
        e = self.expr()
        self.ws()
        assert self.i == len(self.t), ("trailing", self.t[self.i:])
        return e

    def expr(self):
        sign = 1
        if self.peek("-"):
            self.eat("-")
            sign = -1
        acc = sign * self.term()
        while True:
            if self.peek("+"):
                self.eat("+")
                acc += self.term()
            elif self.peek("-"):
                self.eat("-")
                acc -= self.term()
            else:
                return acc

    def term(self):
        acc = self.factor()
        while True:
            self.ws()
            if self.i >= len(self.t) or self.t[self.i] in "+-)}=,&" or self.peek(r"\quad"):
                return acc
            if self.peek("*"):
                self.eat("*")
            acc = acc * self.factor()

    def factor(self):
        base = self.atom()
        if self.peek("^"):
            self.eat("^")
            base = base ** self.group()
        return base

    def group(self):
        self.ws()
        if self.peek("{"):
            self.eat("{")
            e = self.expr()
            self.eat("}")
            return e
        ch = self.t[self.i]
        self.i += 1
        return sp.Integer(int(ch)) if ch.isdigit() else sp.Symbol(ch)

    def raw_group(self) -> str:
        self.ws()
        if self.t[self.i] != "{":
            self.i += 1
            return self.t[self.i - 1]
        depth, j = 0, self.i
        while True:
            if self.t[j] == "{":
                depth += 1
            elif self.t[j] == "}":
                depth -= 1
                if depth == 0:
                    out = self.t[self.i + 1:j]
                    self.i = j + 1
                    return out
            j += 1

    def atom(self):
        self.ws()
        t, i = self.t, self.i
        m = re.match(r"\d+(\.\d+)?", t[i:])
        if m:
            self.i += m.end()
            return sp.Rational(m.group(0))
        if self.peek("(") or self.peek("{"):
            close = ")" if self.peek("(") else "}"
            self.eat("(" if close == ")" else "{")
            e = self.expr()
            self.eat(close)
            return e
        if self.peek(r"\frac"):
            self.eat(r"\frac")
            return self.group() / self.group()
        if self.peek(r"\sqrt"):
            self.eat(r"\sqrt")
            return sp.sqrt(self.group())
        if self.peek(r"\pi"):
            self.eat(r"\pi")
            return sp.pi
        m = re.match(r"\\bar\{r\}_\{(\d\d)\}", t[i:])  # an SRS arm's R03 entries (ikgen.swivel)
        if m:
            self.i += m.end()
            return sp.Symbol(f"_sw{m.group(1)}")
        m = re.match(r"\\(mathsf|mathit)\{([A-Za-z_\\]+)\}", t[i:])
        if m:
            self.i += m.end()
            name = ("sf_" if m.group(1) == "mathsf" else "") + m.group(2).replace("\\_", "_")
        else:
            m = re.match(r"\\([A-Za-z]+)|[A-Za-z]", t[i:])
            assert m, t[i:]
            self.i += m.end()
            name = m.group(1) or m.group(0)
        if self.t.startswith("_", self.i):
            self.i += 1
            name += self.raw_group().replace("\\alpha_", "alpha").replace("{", "").replace("}", "")
        return sp.Symbol(name)


def _rows(tex_block: str) -> list[tuple[str, str]]:
    """(lhs, rhs) of every definition row `x &= y, \\quad z = w` in the align environments of a block."""
    out = []
    for body in re.findall(r"\\begin\{align\*\}(.*?)\\end\{align\*\}", tex_block, re.S):
        lines = [ln.strip().rstrip("\\").strip() for ln in body.strip().split("\n")]
        joined: list[str] = []
        for ln in lines:
            if ln.startswith(r"&\quad"):
                joined[-1] += " " + ln[len(r"&\quad"):]
            else:
                joined.append(ln)
        for ln in joined:
            if "&=" not in ln:
                continue
            lhs, rhs = ln.split("&=", 1)
            parts = rhs.split(r", \quad ")
            out.append((lhs.strip(), parts[0].strip()))
            for p in parts[1:]:
                if "=" in p:
                    l2, r2 = p.split("=", 1)
                    out.append((l2.strip(), r2.strip()))
    return out


def _angles(tex: str) -> dict[str, list[tuple[int, int]]]:
    """The sums of angles the document defines: c_{23} = cos(theta_2 + theta_3)."""
    out = {}
    for digits, body in re.findall(r"c_\{(\d+)\} = \\cos\(([^)]*)\)", tex):
        terms = re.findall(r"([+-]?)\s*\\theta_\{(\d+)\}", body)
        out[digits] = [(-1 if sg == "-" else 1, int(j)) for sg, j in terms]
    return out


def _point(plan, tex, seed):
    rng = random.Random(seed)
    theta = {j: rng.uniform(-math.pi, math.pi) for j in range(1, plan.robot.n + 1)}
    angles = _angles(tex)
    for st in plan.steps:
        if st.is_compound:  # the document's definition of a plan compound must be the plan's
            d = "".join(map(str, st.joints))
            assert angles[d] == [(sg, j) for sg, j in zip(st.signs, st.joints)], d
    vals = {}

    def value(name):
        if name in vals:
            return vals[name]
        m = re.fullmatch(r"([cs])(\d+)", name)
        if m:
            d = m.group(2)
            phi = theta[int(d)] if len(d) == 1 else sum(sg * theta[j] for sg, j in angles[d])
            v = math.cos(phi) if m.group(1) == "c" else math.sin(phi)
        else:
            v = rng.uniform(-1.5, 1.5)
        vals[name] = v
        return v

    return value


def _evaluate(expr, value, defs, depth=0):
    assert depth < 20
    subs = {}
    for s in expr.free_symbols:
        if s.name in defs:
            subs[s] = _evaluate(defs[s.name], value, defs, depth + 1)
        else:
            subs[s] = value(s.name)
    return complex(sp.sympify(expr.xreplace(subs)).evalf())


def _parsed(rows):
    out = {}
    for lhs, rhs in rows:
        if re.fullmatch(r"[A-Za-z\\{}_0-9]+", lhs) and r"\operatorname" not in rhs and r"\sigma" not in rhs:
            try:
                name = _Parser(lhs).parse()
                if isinstance(name, sp.Symbol):
                    out[name.name] = _Parser(rhs).parse()
            except AssertionError:
                continue
    return out


def _close(a, b):
    return abs(a - b) <= 1e-8 * max(1.0, abs(a), abs(b))


def _step_blocks(tex):
    body = tex.split(r"\section{Solution}")[1].split(r"\section{Singular cases}")[0]
    return re.split(r"\\subsection\*\{Step \d+:", body)[1:]


def test_typeset_formulas_of_rare_patterns(rare_doc):
    plan, _, _ = rare_doc
    assert {"quadratic", "sin"} & {st.method for st in plan.steps}
    test_typeset_formulas_evaluate_to_the_plan(rare_doc)


def test_typeset_formulas_evaluate_to_the_plan(doc):
    """Parse the printed coefficients of every main step back from the .tex and compare them with the plan."""
    plan, tex, _ = doc
    blocks = _step_blocks(tex)
    assert len(blocks) == len(plan.steps)
    # intermediates (u_k, v_k, ...) may be defined anywhere before their use
    all_defs = {k: v for k, v in _parsed(_rows(tex.split(r"\section{Singular cases}")[0])).items()
                if re.fullmatch(r"[uvwhgkmn]\d+", k)}
    names = {"a": "sf_a", "b": "sf_b", "e": "sf_e", "a1": "sf_a1", "b1": "sf_b1", "e1": "sf_e1",
             "a2": "sf_a2", "b2": "sf_b2", "e2": "sf_e2"}
    checked = 0
    for st, block in zip(plan.steps, blocks):
        defs = dict(all_defs)
        defs.update(_parsed(_rows(block.split("Pattern:", 1)[1])))  # not the source equations before it
        if st.method in ("acos_bsin", "cos", "sin", "pair", "quadratic"):
            shown = {"cos": ("a", "e"), "sin": ("b", "e")}.get(st.method, tuple(k for k, _ in st.inputs))
            assert all(names[k] in defs for k in shown), (st.var, sorted(defs))
            pairs = [(names[k], v) for k, v in st.inputs if k in shown]
        elif st.method == "linear":
            pairs = [(f"q{st.joints[0]}", st.input("num") / st.input("den"))]
        elif st.method == "sum_of_angles":
            pairs = [(f"c{st.joints[0]}", st.input("c")), (f"s{st.joints[0]}", st.input("s"))]
        else:
            continue
        for seed in range(2):
            value = _point(plan, tex, seed)
            for name, plan_expr in pairs:
                doc_value = _evaluate(defs[name], value, defs)
                plan_value = _evaluate(sp.sympify(plan_expr), value, {})
                assert _close(doc_value, plan_value), (st.var, name, doc_value, plan_value)
                checked += 1
    assert checked > 0


def test_forward_kinematics_as_typeset_is_the_plans(doc):
    plan, tex, _ = doc
    fk_part = tex.split(r"\section{Forward kinematics}")[1].split(r"\section{Solution}")[0]
    defs = _parsed(_rows(fk_part))
    if "t11" not in defs:  # small arms: the product is shown as one matrix
        m = re.search(r"T_\{0\}\^\{\d\} = A_\{1\} \\cdots A_\{\d\} = \\begin\{bmatrix\}(.*?)\\end\{bmatrix\}", fk_part, re.S)
        cells = [c.strip() for row in m.group(1).split(r"\\") for c in row.split("&")]
        defs.update({f"t{r + 1}{c + 1}": _Parser(cells[4 * r + c]).parse() for r in range(3) for c in range(4)})
    value = _point(plan, tex, 7)
    for r in range(3):
        for c in range(4):
            assert _close(_evaluate(defs[f"t{r + 1}{c + 1}"], value, defs), _evaluate(plan.fk[r][c], value, {})), (r, c)


def test_the_parser_reads_what_it_should():
    e = _Parser(r"- c_{1} \left(a_{2} c_{2} + \frac{d_{4}}{2}\right) + p_{x}^{2} - \mathsf{e}_1 \sqrt{1 - c_{5}^2}").parse()
    c1, a2, c2, d4, px, e1, c5 = sp.symbols("c1 a2 c2 d4 px sf_e1 c5")
    assert sp.expand(e - (-c1 * (a2 * c2 + d4 / 2) + px ** 2 - e1 * sp.sqrt(1 - c5 ** 2))) == 0


ODD_ARM = """name: odd_arm
parameters: {a1: 0.3, d2: 0.1, tw: null}
base: [[1,0,0,0.1],[0,1,0,0],[0,0,1,0.2],[0,0,0,1]]
tool: [[0,-1,0,0],[1,0,0,0],[0,0,1,0.05],[0,0,0,1]]
joints:
  - {type: revolute, a: a1, alpha: pi/6, d: 0, theta: 0}
  - {type: revolute, a: 0, alpha: tw, d: d2, theta: 0.2}
  - {type: prismatic, a: 0, alpha: 0, d: 0.1, theta: pi/3, limits: [0, 1]}
"""


def test_constants_base_tool_and_runtime_parameters(tmp_path):
    """Twists that are not right angles, a symbolic twist, a fixed prismatic angle, base and tool frames."""
    path = tmp_path / "odd.yaml"
    path.write_text(ODD_ARM, encoding="utf-8")
    plan = build_plan(load_robot(str(path)))
    assert plan.constants
    tex, md = emit_latex(plan), emit_markdown(plan)
    for name, _ in plan.constants:
        kind, i = name[1:3], name[3:]
        sym = f"{kind[0]}_{{\\{'alpha' if kind[1] == 'a' else 'theta'}_{{{i}}}}}"
        assert sym in tex, sym
    assert "B = " in tex and "E = " in tex and "runtime argument" in tex
    assert "runtime argument" in md
    _, log = _compile(tmp_path, "odd_arm", tex)
    assert not [ln for ln in log.splitlines() if ln.startswith("!")]
    blocks = _step_blocks(tex)
    assert len(blocks) == len(plan.steps)


# ------------------------------------------------------------------------------------ safety
HOSTILE = r"x}\input{/etc/passwd}\write18{rm -rf ~}$^_%#&~\include{y}" + "\n\\end{document}"


def test_escape_text_neutralises_every_special_character():
    out = escape_text(HOSTILE + "é\x00")
    for bad in ("\\input", "\\write18", "\\include", "\\end{", "\n", "\x00"):
        assert bad not in out
    assert re.fullmatch(r"[ -~]*", out)
    assert "{" not in out.replace("\\{", "").replace("{}", "")
    md = escape_markdown("a_b*c`d<e>[f](g)$h")
    assert "_" not in md.replace("\\_", "") and "<" not in md.replace("\\<", "") and "$" not in md.replace("\\$", "")
    assert param_latex("a2") == "a_{2}" and param_latex("link_len") == r"\mathit{link\_len}"


def test_a_hostile_robot_cannot_inject_into_the_document(tmp_path):
    """Names are validated identifiers; even past that check, nothing reaches TeX unescaped."""
    path = tmp_path / "tricky.yaml"
    path.write_text("name: evil_robot__x_\nparameters: {link_len_1: 0.5, L: 0.3}\njoints:\n"
                    "  - {type: revolute, a: link_len_1, alpha: 0, d: 0, theta: 0}\n"
                    "  - {type: revolute, a: L, alpha: 0, d: 0, theta: 0}\n", encoding="utf-8")
    plan = build_plan(load_robot(str(path)))
    robot = dataclasses.replace(plan.robot, source=HOSTILE + ".yaml")
    object.__setattr__(robot, "name", HOSTILE)  # as if validation had failed
    plan = dataclasses.replace(plan, robot=robot)
    tex, md = emit_latex(plan), emit_markdown(plan)
    for bad in ("\\input", "\\include", "\\write18", "\\end{document}\n\\end"):
        assert bad not in tex
    assert tex.count("\\end{document}") == 1 and tex.rstrip().endswith("\\end{document}")
    assert tex.splitlines()[0].startswith("% Generated by ikgen")
    assert escape_text(HOSTILE) in tex and HOSTILE not in tex
    assert escape_markdown(HOSTILE) in md and HOSTILE not in md
    assert "\n\\end{document}" not in md and md.count("<!--") == 1 and md.count("-->") == 1
    assert r"\mathit{link\_len}_{1}" in tex
    _, log = _compile(tmp_path, "hostile", tex)
    assert not [ln for ln in log.splitlines() if ln.startswith("!")]
    assert sorted(p.name for p in tmp_path.iterdir() if p.suffix in (".pdf", ".tex")) == ["hostile_ik.pdf", "hostile_ik.tex"]


# ------------------------------------------------------------------------------------ determinism
def test_output_is_deterministic_within_a_run():
    path = os.path.join(HERE, "..", "examples", "ur5.yaml")
    plan, tex, md = docs_of(path)
    again = dataclasses.replace(plan)  # a different object: no cached context
    assert emit_latex(again) == tex
    assert emit_markdown(again) == md
    assert "/" not in "".join(re.findall(r"\\input|\\include|/work|/tmp|/home", tex))
    assert not re.search(r"20\d\d-\d\d-\d\d|\\today", tex)


_SCRIPT = """
import hashlib, sys
from ikgen.codegen.latex_backend import emit_latex, emit_markdown
from ikgen.pipeline import build_plan
from ikgen.robot import load_robot
plan = build_plan(load_robot(sys.argv[1]))
print(hashlib.sha256((emit_latex(plan) + emit_markdown(plan)).encode()).hexdigest())
"""


def test_output_is_byte_identical_across_processes():
    import hashlib

    path = os.path.join(HERE, "..", "examples", "scara.csv")
    _, tex, md = docs_of(path)
    here = hashlib.sha256((tex + md).encode()).hexdigest()
    for seed in ("1", "12345"):
        env = dict(os.environ, PYTHONHASHSEED=seed)
        out = subprocess.run([sys.executable, "-c", _SCRIPT, path], env=env, capture_output=True, text=True, timeout=300)
        assert out.returncode == 0, out.stderr
        assert out.stdout.strip() == here


def test_pdf_is_reproducible(tmp_path):
    plan, tex, _ = docs_of(os.path.join(HERE, "..", "examples", "planar_3r.yaml"))
    pdfs = []
    for sub in ("a", "b"):
        d = tmp_path / sub
        d.mkdir()
        (d / "p_ik.tex").write_text(tex, encoding="utf-8")
        pdfs.append(open(compile_pdf(str(d / "p_ik.tex")), "rb").read())
    assert pdfs[0] == pdfs[1]


# ------------------------------------------------------------------------------------ numeric tables
UR10_NUMERIC = """name: ur10_numbers
joints:
  - {type: revolute, a: 0,       alpha: 1.5707963267948966,  d: 0.1273,   theta: 0}
  - {type: revolute, a: -0.612,  alpha: 0,                   d: 0,        theta: 0}
  - {type: revolute, a: -0.5723, alpha: 0,                   d: 0,        theta: 0}
  - {type: revolute, a: 0,       alpha: 1.5707963267948966,  d: 0.163941, theta: 0}
  - {type: revolute, a: 0,       alpha: -1.5707963267948966, d: 0.1157,   theta: 0}
  - {type: revolute, a: 0,       alpha: 0,                   d: 0.0922,   theta: 0}
tool: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.066397867], [0, 0, 0, 1]]
"""


def test_a_numeric_table_reads_like_the_textbook(tmp_path):
    """Twists within 1e-12 of k pi/12 are that multiple, numeric lengths are named d1, a2, ... with a table
    of values, constants print as decimals: no integer of 9 or more digits anywhere, and the PDF compiles."""
    path = tmp_path / "ur10_numbers.yaml"
    path.write_text(UR10_NUMERIC)
    robot = load_robot(str(path))
    assert robot.joints[0].alpha == sp.pi / 2 and robot.joints[4].alpha == -sp.pi / 2
    plan = build_plan(robot)
    names = {p.name: float(p.value) for p in plan.robot.parameters}
    assert names == {"d1": 0.1273, "a2": -0.612, "a3": -0.5723, "d4": 0.163941, "d5": 0.1157, "d6": 0.0922}
    tex, md = emit_latex(plan), emit_markdown(plan)
    for text in (tex, md):
        assert not re.search(r"\d{9,}", text), re.search(r".{40}\d{9,}.{20}", text).group(0)
        assert "7853981633974483" not in text and "cos(" not in text.replace("\\cos(", "")
        assert "a_{2} a_{3} c_{3}" in text  # the law of cosines in named lengths
    assert r"\frac{\pi}{2}" in tex
    assert "0.06639787" in tex  # the tool length, as a decimal of 8 digits
    compiled = _compile(tmp_path, "ur10_numbers_ik", tex)
    assert compiled
    # the generated code keeps the numbers: no parameter argument appears
    from ikgen.codegen.python_backend import emit_python

    assert "RUNTIME_PARAMETERS = ()" in emit_python(plan)


def test_modified_dh_lengths_are_named_a_i_minus_1(tmp_path):
    path = tmp_path / "craig.yaml"
    path.write_text("name: craig\nconvention: modified\njoints:\n"
                    "  - {type: revolute, a: 0, alpha: 0, d: 0.3, theta: 0}\n"
                    "  - {type: revolute, a: 0.1, alpha: -pi/2, d: 0, theta: 0}\n"
                    "  - {type: revolute, a: 0.4, alpha: 0, d: 0.05, theta: 0}\n")
    from ikgen.robot import name_lengths

    robot = name_lengths(load_robot(str(path)))
    assert [(p.name, float(p.value)) for p in robot.parameters] == [("d1", 0.3), ("a1", 0.1), ("a2", 0.4), ("d3", 0.05)]
    assert str(robot.joints[1].a) == "a1" and str(robot.joints[2].a) == "a2"


# ------------------------------------------------------------------------------------ Newton-Raphson
def _newton_part(tex: str) -> str:
    return tex.split(r"\section{Numerical solution (Newton--Raphson)}")[1]


def test_newton_section_states_the_iteration_it_ran(doc, tmp_path):
    """The section is there in both formats, and its iteration count is what solve_numeric does from the
    documented start at the document's sample configuration (read back from the text)."""
    from ikgen.pipeline import sample_params
    from ikgen.verify import load_module

    plan, tex, md = doc
    robot = plan.robot
    assert r"\section{Numerical solution (Newton--Raphson)}" in tex
    assert re.search(r"^## 7 Numerical solution \(Newton-Raphson\)$", md, re.M)
    part = _newton_part(tex)
    assert r"q_{n+1} = q_{n} - J^{+}(q_{n})\, F(q_{n})" in part and "Eq.~3.21" in part
    for j in robot.joints:  # one column formula per joint, in terms of z_i and p_i
        k = j.index - 1 if robot.convention == "standard" else j.index
        col = rf"z_{{{k}}} \times (p - p_{{{k}}}) \\ z_{{{k}}}" if j.revolute else rf"z_{{{k}}} \\ 0"
        assert rf"J_{{{j.index}}} = \begin{{bmatrix}} {col} \end{{bmatrix}}" in part
    sample = tex.split(r"\section{Numeric check}")[1].split("the pose is")[0]
    q = np.array([float(v) for v in re.findall(r"q_\{\d+\} = (-?\d+(?:\.\d+)?)", sample)])
    assert len(q) == robot.n
    path = tmp_path / "doc_newton.py"
    path.write_text(emit_python(plan), encoding="utf-8")
    m = load_module(str(path), f"_doc_newton_{robot.name}")
    params = sample_params(plan)
    L = m._LENGTH_SCALE
    signs = [1 if k % 2 == 0 else -1 for k in range(robot.n)]
    q0 = q + 0.05 * np.array(signs) * np.array([1.0 if j.revolute else L for j in robot.joints])
    assert "q^{*} + (" + ", ".join(("+" if s > 0 else "-") + "0.05" for s in signs) + ")" in part
    sol, steps, _ = m.solve_numeric_ex(m.fk(q, **params), q0, restarts=0, limits=False, **params)
    assert sol is not None
    d = (sol - q + np.pi) % (2 * np.pi) - np.pi
    # a redundant arm's minimum-norm steps may stop elsewhere on the self-motion, and the text says so
    where = "the sample configuration" if np.abs(d).max() < 1e-9 or not robot.n_free else "another solution"
    assert re.search(rf"converges in {steps} steps to {where}", part)
    table = part.split(r"step $n$")[1].split(r"\end{tabular}")[0]
    errors = re.findall(r"^(\d+) & (.*?) \\\\$", table, re.M)
    assert [int(k) for k, _ in errors] == list(range(steps + 1))
    assert errors[-1][1] == "$< 10^{-12}$"
    assert "## 7" in md and f"converges in {steps} steps" in md


def test_the_typeset_jacobian_is_the_derivative_of_the_forward_kinematics(doc):
    """Where the document prints J itself, every entry equals the derivative of the plan's FK."""
    plan, tex, _ = doc
    robot = plan.robot
    m = re.search(r"\\\[ J = \\begin\{bmatrix\}(.*?)\\end\{bmatrix\}\. \\\]", _newton_part(tex), re.S)
    if m is None:
        assert robot.n > 3 or robot.base is not None, "a short Jacobian should be printed"
        return
    cells = [c.strip() for row in m.group(1).split(r"\\") for c in row.split("&")]
    assert len(cells) == 6 * robot.n
    J = [[_Parser(cells[robot.n * r + c]).parse() for c in range(robot.n)] for r in range(6)]
    th = {j.index: sp.Symbol(f"th{j.index}") for j in robot.joints if j.revolute}
    subs = {}
    for j, t in th.items():
        subs[sp.Symbol(f"c{j}", real=True)] = sp.cos(t)
        subs[sp.Symbol(f"s{j}", real=True)] = sp.sin(t)
    fk = [[sp.sympify(e).xreplace(subs) for e in row] for row in plan.fk]
    for seed in range(2):
        value = _point(plan, tex, seed)
        names = {s.name for row in fk for e in row for s in e.free_symbols}
        point = {sp.Symbol(nm, real=True): value(nm) for nm in names if not nm.startswith("th")}
        for j, t in th.items():
            point[t] = math.atan2(value(f"s{j}"), value(f"c{j}"))
        R = sp.Matrix([[fk[r][c] for c in range(3)] for r in range(3)]).xreplace(point)
        for c, joint in enumerate(robot.joints):
            var = th[joint.index] if joint.revolute else sp.Symbol(f"q{joint.index}", real=True)
            dF = sp.Matrix([[sp.diff(fk[r][k], var) for k in range(4)] for r in range(3)]).xreplace(point)
            W = dF[:, :3] * R.T
            expect = [dF[0, 3], dF[1, 3], dF[2, 3], W[2, 1], W[0, 2], W[1, 0]]
            for r in range(6):
                got = _evaluate(J[r][c], value, {})
                assert _close(got, complex(sp.N(expect[r]))), (r, c, got, expect[r])
