"""C backend: a standalone C99 solver, <name>_ik.h and <name>_ik.c.

The solver body is the code tree of `tree.TreeBuilder` (the one the Python backend prints), printed
with `CPrinter`, so both languages take the same branches in the same order. Every symbolic-to-string
step happens here; the templates in templates/c/ only loop over prepared lines.

The generated code allocates nothing, has no mutable globals (only `static const` tables) and
compiles as C99 and as C++.
"""

from __future__ import annotations

import numpy as np
import sympy as sp

from .. import __version__
from ..errors import IkgenError
from ..plan import Plan
from ..symbolic import as_expr
from .branch_code import c_branches
from .python_backend import FREE_SAMPLES, fallback_reach_text, free_ranges
from .linalg import c_linalg
from .mirror import mirror_loops
from .numeric_backend import c_context as numeric_context
from .printing import CPrinter, c_name
from .python_backend import dh_rows, family_summary, urdf_doc
from .render import render
from .task_code import c_target, entry_indices
from .tree import CLIP_ON, S, TreeBuilder, clip_slack, emit_bound, has_kind, sub_blocks

# Identifiers of <math.h> and C++ keywords that a runtime parameter of the same name would shadow
# or break inside the generated functions (robot.py already rejects C keywords and q<j>, c<j>, ...).
_CLASHES = frozenset("""
    acos asin atan atan2 cos sin tan cosh sinh tanh exp log log10 pow sqrt fabs fmod fmax fmin floor
    ceil round hypot copysign isnan isfinite isinf NAN INFINITY HUGE_VAL NULL size_t
    new delete this template typename namespace operator private public protected virtual friend
    catch throw explicit mutable nullptr export decltype alignas alignof constexpr noexcept
    static_assert thread_local wchar_t char16_t char32_t reinterpret_cast static_cast const_cast
    dynamic_cast typeid bitand bitor compl xor xor_eq and_eq or_eq not_eq
""".split())


RR_MAX_ROOTS = 56  # IKGEN_RR_MAXROOTS of templates/c/elim.c.j2: most candidates of the general path per pose
RR_GRID_PER_DEGREE = 4  # grid points of the kernel's root search per unit of the determinant's degree (cells it cannot decide are split)
RR_MAX_JOINTS = 16  # IKGEN_RR_MAXJ of templates/c/elim.c.j2: most joints of a general-path arm (six move)
RR_TOL = 1e-9  # FK residual a polished candidate of the general path must reach (_RR_TOL of the Python module)


class CBackendError(IkgenError):
    """The robot cannot be written as C (e.g. a parameter name that C reserves)."""


def _symbols(expr) -> set[str]:
    return {str(s) for s in as_expr(expr).free_symbols}


class _CTree:
    """Prints a code tree as C statements and records which names it assigns and reads."""

    def __init__(self, printer: CPrinter, prefix: str, n: int, has_limits: bool):
        self.p = printer
        self.prefix = prefix
        self.n = n
        self.has_limits = has_limits
        self.lines: list[str] = []
        self.assigned: list[str] = []  # tree names, in order of first assignment
        self._seen: set[str] = set()
        self.reads: set[str] = set()
        self.loops = 0
        self.starts: list[str] = []  # the enclosing free loops' start counts (innermost last)
        self.emits = 0
        self.angles: dict[int, tuple[set[str], sp.Expr]] = {}  # joint index -> (c/s names, angle)
        self._pairs: list[tuple[str, str, int]] = []  # enclosing loop2s: (sign variable, index, id of the body)
        self.halves = 0

    def add(self, indent: int, text: str) -> None:
        self.lines.append("    " * indent + text)

    def expr(self, e) -> str:
        e = as_expr(e)
        self.reads |= _symbols(e)
        return self.p.doprint(e)

    def write(self, name: str) -> str:
        if name not in self._seen:
            self._seen.add(name)
            self.assigned.append(name)
        return c_name(name)

    def plan_angles(self, nodes: list) -> None:
        """Evaluate atan2 of a joint once per branch instead of once per solution.

        When every emit carries the same joint expressions and the tree always assigns c<j> and s<j>
        together, the angle of joint j is computed right after each such assignment (as "_qa<j>") and
        the emits read it: the same values, with far fewer atan2 calls.
        """
        emits, groups = [], []

        def walk(ns):
            for node in ns:
                if node[0] in ("emit", "emit_polish"):
                    emits.append(node)
                elif node[0] == "assign":
                    groups.append({n for n, _ in node[1]})
                elif node[0] == "select":
                    groups.extend([{n for n, _ in node[2]}, {n for n, _ in node[3]}])
                elif node[0] == "near" and node[2] is not None:
                    groups.extend([{n for n, _ in node[2][2]}, {n for n, _ in node[2][3]}])
                elif node[0] in ("roots", "trig_roots"):
                    groups.append(_bound_names(node))
                for block in sub_blocks(node):
                    walk(block)

        walk(nodes)
        if not emits or any(list(e[1]) != list(emits[0][1]) for e in emits):
            return
        for j, q in enumerate(emits[0][1]):
            cs = {f"c{j + 1}", f"s{j + 1}"}
            q = as_expr(q)
            if not q.has(sp.atan2) or not _symbols(q) <= cs:
                continue
            if all(not (g & cs) or cs <= g for g in groups):
                self.angles[j] = (cs, q)

    def _angle(self, indent: int, j: int, q, values: dict, nodes: list) -> None:
        """_qa<j> = atan2(s<j>, c<j>), once per root pair when it can be: in a loop2 whose sign k enters
        s<j> as a factor and c<j> not at all, the second root's s<j> is the first's negated bit for bit
        (negating a factor negates a product exactly), and so is its atan2 (odd in y)."""
        name = self.write(f"_qa{j + 1}")
        pair = self._pairs[-1] if self._pairs and self._pairs[-1][2] == id(nodes) else None
        if pair is not None and q.func == sp.atan2 and [str(a) for a in q.args] == [f"s{j + 1}", f"c{j + 1}"]:
            k = next((v for v in as_expr(values[f"s{j + 1}"]).free_symbols if str(v) == pair[0]), None)
            c = as_expr(values[f"c{j + 1}"])
            if k is not None and str(k) not in _symbols(c) and as_expr(values[f"s{j + 1}"]).as_independent(
                    k, as_Add=False)[1] == k:
                self.halves += 1
                half = self.write(f"_qh{self.halves}")
                self.reads.add(half)
                self.add(indent, f"if ({pair[1]} == 0) {half} = {self.expr(q)};")
                self.add(indent, f"{name} = {pair[1]} == 0 ? {half} : -{half};  /* the other root: s{j + 1} negated */")
                return
        self.add(indent, f"{name} = {self.expr(q)};")

    def angles_after(self, names: set[str], indent: int) -> None:
        """The planned joint angles whose cos/sin `names` just assigned."""
        for j, (cs, q) in self.angles.items():
            if cs <= names:
                self.add(indent, f"{self.write(f'_qa{j + 1}')} = {self.expr(q)};")

    def tree(self, nodes: list, indent: int) -> None:
        for node in nodes:
            kind = node[0]
            if kind == "assign":
                names = set()
                for name, value in node[1]:
                    rhs = self.expr(value)
                    self.add(indent, f"{self.write(name)} = {rhs};")
                    names.add(name)
                for j, (cs, q) in self.angles.items():
                    if cs <= names:
                        self._angle(indent, j, q, dict(node[1]), nodes)
            elif kind in ("guard", "singular"):
                cond, body, orelse = node[1], node[2], node[3] if kind == "singular" else []
                self.add(indent, f"if ({self.expr(cond)}) {{")
                self.tree(body, indent + 1)
                if not body:
                    self.add(indent + 1, "/* no solution in this case */")
                if orelse:
                    self.add(indent, "} else {")
                    self.tree(orelse, indent + 1)
                self.add(indent, "}")
            elif kind == "select":
                _, cond, then, orelse = node
                self.add(indent, f"if ({self.expr(cond)}) {{")
                self.tree([("assign", then)], indent + 1)
                if orelse:
                    self.add(indent, "} else {")
                    self.tree([("assign", orelse)], indent + 1)
                self.add(indent, "}")
            elif kind == "near":  # the candidates get Newton steps after the tree (_ik_refine_)
                flag = self.write("_near")
                self.reads.add("_near")
                self.add(indent, f"{flag} = 1.0;" if node[1] is None else f"if ({self.expr(node[1])}) {flag} = 1.0;")
                if node[2] is not None:
                    self.tree([node[2]], indent)
            elif kind == "loop2":
                _, var, merge, body = node
                self.loops += 1
                count, idx = f"_ln{self.loops}", f"_li{self.loops}"
                self.add(indent, "{")
                self.add(indent + 1, f"const int {count} = ({self.expr(merge)}) ? 1 : 2;")
                self.add(indent + 1, f"int {idx};")
                self.add(indent + 1, f"for ({idx} = 0; {idx} < {count}; ++{idx}) {{")
                self.add(indent + 2, f"{self.write(var)} = {idx} == 0 ? 1.0 : -1.0;")
                self._pairs.append((var, idx, id(body)))
                self.tree(body, indent + 2)
                self._pairs.pop()
                self.add(indent + 1, "}")
                self.add(indent, "}")
            elif kind == "loop2m":  # the second root from the first's values (mirror.py)
                _, var, merge, body, body2 = node
                self.add(indent, f"{self.write(var)} = 1.0;")
                self.tree(body, indent)
                self.add(indent, f"if (!({self.expr(merge)})) {{")
                self.add(indent + 1, f"{self.write(var)} = -1.0;")
                self.tree(body2, indent + 1)
                self.add(indent, "}")
            elif kind in ("free_loop", "free_all"):  # free_all: every held value (the polish keeps what converges)
                _, var, values, body = node
                stops = kind == "free_loop"
                self.loops += 1
                table, idx, before = f"_lv{self.loops}", f"_li{self.loops}", f"_ln{self.loops}"
                vals = ", ".join(_float(v) for v in values)
                self.add(indent, "{")
                self.add(indent + 1, f"static const double {table}[{len(values)}] = {{{vals}}};")
                if stops:
                    self.add(indent + 1, f"const int {before} = _cnt;")
                self.add(indent + 1, f"int {idx};")
                self.add(indent + 1, f"for ({idx} = 0; {idx} < {len(values)}; ++{idx}) {{")
                self.add(indent + 2, f"{self.write(var)} = {table}[{idx}];")
                if stops:
                    self.starts.append(before)
                self.tree(body, indent + 2)
                if stops:
                    self.starts.pop()
                    self.add(indent + 2, f"if (_cnt - {before} >= {emit_bound(body)}) break;  /* every branch found */")
                self.add(indent + 1, "}")
                self.add(indent, "}")
            elif kind == "emit":
                _, qs, mask = node
                self.emits += 1
                P = self.prefix
                self.add(indent, f"if (_cnt < {P.upper()}_IK_RAW_MAX_) {{")
                self.add(indent + 1, f"double *_sol = _sols + {P.upper()}_IK_N_JOINTS * _cnt;")
                for j, q in enumerate(qs):
                    value = f"_qa{j + 1}" if j in self.angles else self.expr(q)
                    self.reads.add(value)
                    self.add(indent + 1, f"_sol[{j}] = {value};")
                cond = f"{P}_ik_finite_(_sol) && (!_check || {P}_ik_residual_(_sol, _tgt{{parg}}) <= {P.upper()}_IK_CHECK_TOL_)"
                if self.has_limits:
                    cond += f" && (!_limits || {P}_ik_clip_(_sol))"
                if self.starts:  # in a free loop: not another member of a family it already gave
                    cond += f" && {P}_ik_novel_(_sols, _masks, {self.starts[-1]}, _cnt, _sol, {int(mask)}u)"
                self.add(indent + 1, f"if ({cond}) {{")
                family = ", ".join(f"q{j + 1}" for j in range(self.n) if int(mask) >> j & 1)
                note = f"  /* free family: {family} */" if family else ""
                self.add(indent + 2, f"_masks[_cnt] = {int(mask)}u;{note}")
                self.add(indent + 2, "++_cnt;")
                self.add(indent + 1, "}")
                self.add(indent, "}")
            elif kind == "roots":
                self.roots(node, indent)
            elif kind == "trig_roots":
                _, cname, sname, coefs, body = node
                self.loops += 1
                roots, count, idx = f"_trt{self.loops}", f"_trn{self.loops}", f"_tri{self.loops}"
                self.add(indent, "{  /* the quartic pattern: every real root of the trigonometric quadratic */")
                self.add(indent + 1, f"double {roots}[4];")
                self.add(indent + 1, f"int {idx};")
                args = ", ".join(self.expr(c) for c in coefs)
                self.add(indent + 1, f"const int {count} = ikgen_trig_roots2_({args}, {roots});")
                self.add(indent + 1, f"for ({idx} = 0; {idx} < {count}; ++{idx}) {{")
                self.add(indent + 2, f"{self.write(cname)} = cos({roots}[{idx}]);")
                self.add(indent + 2, f"{self.write(sname)} = sin({roots}[{idx}]);")
                self.angles_after({cname, sname}, indent + 2)
                self.tree(body, indent + 2)
                self.add(indent + 1, "}")
                self.add(indent, "}")
            elif kind == "emit_polish":
                _, qs, mask = node
                self.emits += 1
                self.add(indent, f"if (_rrc < {self.prefix.upper()}_IK_RAW_MAX_) {{  /* polished, certified and deduplicated at the end */")
                self.add(indent + 1, f"double *_c = _rrcand + {self.n} * _rrc;")
                for j, q in enumerate(qs):
                    value = f"_qa{j + 1}" if j in self.angles else self.expr(q)
                    self.reads.add(value)
                    self.add(indent + 1, f"_c[{j}] = {value};")
                self.add(indent + 1, f"_rrmask[_rrc++] = {int(mask)}u;")
                self.add(indent, "}")
            else:
                raise CBackendError(f"C backend: unknown code-tree node {kind!r}")

    def roots(self, node: tuple, indent: int) -> None:
        """The general 6R path: P and Q at this pose, the kernel's roots, then the body once per root."""
        _, outs, P, Q, degree, samples, prismatic, _, body = node
        P_ = self.prefix
        self.loops += 1
        res, count, idx = f"_rrr{self.loops}", f"_rrn{self.loops}", f"_rri{self.loops}"
        self.add(indent, "{  /* the general 6R path: the 14 equations P m_uab = Q m_12 at this pose */")
        for name, M in (("_rrP", P), ("_rrQ", Q)):
            flat = [e for row in M for e in row]
            constant = all(as_expr(e).is_number for e in flat)
            items = [_float(e) if as_expr(e).is_number else self.expr(e) for e in flat]
            width = len(M[0])
            self.add(indent + 1, f"{'static const' if constant else 'const'} double {name}[{len(flat)}] = {{")
            for r in range(len(M)):
                tail = "," if r < len(M) - 1 else ""
                self.add(indent + 2, ", ".join(items[r * width:(r + 1) * width]) + tail)
            self.add(indent + 1, "};")
        self.add(indent + 1, f"double {res}[10 * IKGEN_RR_MAXROOTS];")
        self.add(indent + 1, f"int {idx};")
        self.add(indent + 1, f"const int {count} = ikgen_rr_solve_(&{P_}_ik_rr_plan_, _rrP, _rrQ, {res});")
        self.add(indent + 1, f"for ({idx} = 0; {idx} < {count}; ++{idx}) {{")
        bound = set()
        for k, name in enumerate(outs):
            if name.startswith("_rrz"):  # the unused second value of a prismatic joint
                continue
            self.add(indent + 2, f"{self.write(name)} = {res}[10 * {idx} + {k}];")
            bound.add(name)
        self.angles_after(bound, indent + 2)
        self.tree(body, indent + 2)
        self.add(indent + 1, "}")
        self.add(indent, "}")


def _bound_names(node: tuple) -> set[str]:
    """The tree names a roots / trig_roots node binds for its body."""
    if node[0] == "roots":
        return {n for n in node[1] if not n.startswith("_rrz")}
    return {node[1], node[2]}


def _float(value) -> str:
    text = repr(float(value))
    if text in ("inf", "-inf", "nan"):
        raise CBackendError(f"C backend: non-finite constant {text}")
    return text


def _find(nodes: list, kinds: tuple[str, ...]) -> list[tuple]:
    """Every node of these kinds in the tree, in order."""
    out = []
    for node in nodes:
        if node[0] in kinds:
            out.append(node)
        for block in sub_blocks(node):
            out += _find(block, kinds)
    return out


def elim_kernels(kinds) -> list[str]:
    """C text of the kernels for these tree node kinds ("roots": the general path, "roots_eig": its roots as
    eigenvalues, "trig_roots": the quartic pattern): the linear-algebra routines they call, then
    templates/c/elim.c.j2."""
    parts, wanted = [], []
    if "roots" in kinds:
        parts.append("rr")
        wanted += ["finite_", "qr", "qr_qt", "null_right", "lstsq", "eig", "eigvec", "lu", "lu_solve", "norm1", "lu_rcond"]
    if "roots_eig" in kinds:
        parts.append("rr_eig")
    if "trig_roots" in kinds:
        parts.append("trig2")
        wanted.append("trig_roots")
    return [c_linalg(wanted), render("c/elim.c.j2", dict(parts=frozenset(parts)))]


def rr_plan_table(prefix: str, degree: int, samples: int, prismatic, eig: bool = False) -> str:
    """C text of the general path's plan (ikgen_rr_plan_ <prefix>_ik_rr_plan_): the determinant's trigonometric
    degree, its sample angles and the root search's grid (cos and sin of 2 pi n / count), which joints are
    prismatic, and whether the roots are eigenvalues of M's linearization (eig)."""
    grid = RR_GRID_PER_DEGREE * degree
    lines = []
    for tag, n in (("s", samples), ("g", grid)):
        th = np.arange(n) * (2.0 * np.pi / n)
        for fn, label in ((np.cos, "cos"), (np.sin, "sin")):
            vals = [_float(v) for v in fn(th)]
            lines.append(f"static const double {prefix}_ik_rr_{tag}{label}_[{n}] = {{")
            lines += ["    " + ", ".join(vals[k:k + 4]) + ("," if k + 4 < n else "") for k in range(0, n, 4)]
            lines.append("};")
    flags = ", ".join("1" if f else "0" for f in prismatic)
    how = "roots as eigenvalues of M's linearization" if eig else f"roots searched from {grid} grid points"
    lines.append(f"/* the determinant: trigonometric degree {degree}, {samples} samples; {how}; "
                 f"prismatic a, b, pair: {flags} */")
    lines.append(f"static const ikgen_rr_plan_ {prefix}_ik_rr_plan_ = {{{degree}, {samples}, {grid}, {prefix}_ik_rr_scos_, "
                 f"{prefix}_ik_rr_ssin_, {prefix}_ik_rr_gcos_, {prefix}_ik_rr_gsin_, {{{flags}}}, {int(eig)}}};")
    return "\n".join(lines) + "\n"


def _bound(nodes: list) -> int:
    """Most candidates one run of the tree can emit."""
    total = 0
    for node in nodes:
        kind = node[0]
        if kind == "singular":
            total += max(_bound(node[2]), _bound(node[3]))
        elif kind == "guard":
            total += _bound(node[2])
        elif kind == "loop2":
            total += 2 * _bound(node[3])
        elif kind == "loop2m":
            total += _bound(node[3]) + _bound(node[4])
        elif kind == "free_loop":
            total += _bound(node[3])  # stops after the first value that added solutions
        elif kind == "free_all":
            total += len(node[2]) * _bound(node[3])
        elif kind == "roots":
            total += RR_MAX_ROOTS * _bound(node[-1])
        elif kind == "trig_roots":
            total += 4 * _bound(node[-1])
        elif kind in ("emit", "emit_polish"):
            total += 1
    return total


def _inv(M):
    return np.linalg.inv(np.array(M, dtype=float)).round(15).tolist()


def _matrix_init(M) -> str:
    return ", ".join(_float(v) for row in M for v in row)


def _wrap_decls(kind: str, names: list[str], width: int = 96) -> list[str]:
    """`double a = 0.0, b = 0.0, ...;` lines no wider than `width`."""
    out, cur = [], ""
    for name in names:
        item = f"{name} = 0.0"
        if cur and len(cur) + len(item) + 2 > width:
            out.append(cur + ";")
            cur = ""
        cur = f"{kind} {item}" if not cur else f"{cur}, {item}"
    if cur:
        out.append(cur + ";")
    return out


def _comment(text: str) -> str:
    return text.replace("*/", "* /")


def _c_string(text: str) -> str:
    """A C string literal of any text: printable ASCII as is (backslash, double quote and question
    mark escaped: no trigraphs), every other byte of its UTF-8 as a three-digit octal escape."""
    out = []
    for byte in text.encode("utf-8"):
        ch = chr(byte)
        if ch in '\\"?':
            out.append("\\" + ch)
        elif 0x20 <= byte < 0x7F:
            out.append(ch)
        else:
            out.append(f"\\{byte:03o}")
    return '"' + "".join(out) + '"'


class _Context:
    """Everything the templates need, as strings and lists of lines."""

    def __init__(self, plan: Plan):
        robot = plan.robot
        self.plan = plan
        self.robot = robot
        self.name = robot.name
        self.NAME = robot.name.upper()
        self.printer = CPrinter()
        self.builder = TreeBuilder(plan)
        self.free = [p.name for p in robot.free_parameters]
        self._check_names()
        self.has_limits = any(j.limits is not None for j in robot.joints)
        self.runtime_constants = [(n, self.builder.fold(e)) for n, e in self.builder.runtime_constants]
        self.rr_nodes: list[tuple] = []  # the tree's roots / trig_roots nodes (set by solver())

    def _check_names(self) -> None:
        for p in self.free:
            if p in _CLASHES or p.startswith(self.name + "_") or p.upper().startswith(("IKGEN_", self.NAME + "_IK")):
                raise CBackendError(f"{self.robot.source}: parameters.{p}: the name clashes with an identifier of the "
                                    f"generated C code; rename the parameter")

    # ---------------------------------------------------------------- prologues
    def _param_lines(self, reads: set[str], arg: str) -> tuple[list[str], set[str]]:
        """Locals for runtime parameters and the constants derived from them that `reads` needs."""
        consts = [(n, e) for n, e in self.runtime_constants if n in reads]
        need = set(reads)
        for _, e in consts:
            need |= _symbols(e)
        lines = [f"const double {p} = {arg}[{i}];" for i, p in enumerate(self.free) if p in need]
        lines += [f"const double {c_name(n)} = {self.printer.doprint(e)};" for n, e in consts]
        if self.free and not any(p in need for p in self.free):
            lines.append(f"(void){arg};")
        return lines, need

    # ---------------------------------------------------------------- solver body
    def solver(self) -> dict:
        if self.plan.numeric:  # no closed form: the multi-start Newton solver (numeric.c.j2) fills _sols
            P, NAME, parg = self.name, self.NAME, ", _params" if self.free else ""
            body = [f"    const int _found = {P}_ik_numeric_all_(_tgt{parg}, _limits, _sols, _masks);",
                    "    int _k, _j;",
                    "    for (_k = 0; _k < _found; ++_k) {",
                    f"        const double *_sol = _sols + {NAME}_IK_N_JOINTS * _k;",
                    f"        if ({P}_ik_finite_(_sol) && (!_check || {P}_ik_residual_(_sol, _tgt{parg}) <= {NAME}_IK_CHECK_TOL_)) {{",
                    f"            for (_j = 0; _j < {NAME}_IK_N_JOINTS; ++_j) _sols[{NAME}_IK_N_JOINTS * _cnt + _j] = _sol[_j];",
                    "            _masks[_cnt] = 0u;",
                    "            ++_cnt;",
                    "        }",
                    "    }"]
            return dict(body=body, prologue=["(void)ikgen_atan2_;  /* a numeric plan takes no closed-form angle */"],
                        raw_max=max(self.plan.max_solutions, 1), free_loops=False, near=False)
        tree = _CTree(self.printer, self.name, self.robot.n, self.has_limits)
        nodes = self.builder.build()
        tree.plan_angles(nodes)
        tree.tree(mirror_loops(nodes, {j + 1: q for j, (_, q) in tree.angles.items()}), 1)
        parg = ", _params" if self.free else ""
        body = [line.replace("{parg}", parg) for line in tree.lines]
        if self.builder.polish:
            body += self._rr_finish_lines(tree)
        if has_kind(nodes, "near"):  # a pose near a double root or a singularity: Newton steps on every candidate
            body.append(f"    if (_near != 0.0) _cnt = {self.name}_ik_refine_(_pose{parg}, _limits, _sols, _cnt);")
        reads = tree.reads
        prologue, _ = self._param_lines(reads, "_params")
        pose = ["r11", "r12", "r13", "px", "r21", "r22", "r23", "py", "r31", "r32", "r33", "pz"]
        prologue += [f"const double {v} = _tgt[{i}];" for i, v in enumerate(pose) if v in reads]
        nf = self.robot.n_free
        prologue += [f"const double {c_name(f'_fr{k}')} = _free[{k}];" for k in range(nf) if f"_fr{k}" in reads]
        if nf and not any(f"_fr{k}" in reads for k in range(nf)):
            prologue.append("(void)_free;")
        declared = [c_name(n) for n in tree.assigned]
        prologue += _wrap_decls("double", declared)
        prologue += [f"(void){c_name(n)};  /* assigned, never read */" for n in tree.assigned if n not in reads]
        if self.builder.polish:  # candidates of the general path, polished by _rr_finish_lines
            prologue += [f"double _rrcand[{self.NAME}_IK_N_JOINTS * {self.NAME}_IK_RAW_MAX_];", f"unsigned _rrmask[{self.NAME}_IK_RAW_MAX_];",
                         "int _rrc = 0;", "(void)_check;  /* every candidate is certified by its FK residual */",
                         f"(void){self.name}_ik_residual_;", f"(void){self.name}_ik_finite_;"]
        if tree.emits == 0:
            prologue += ["(void)_check;", "(void)_limits;", "(void)_sols;", "(void)_masks;"]
        elif not self.has_limits:
            prologue.append("(void)_limits;  /* the robot has no joint limits */")
        self.rr_nodes = _find(nodes, ("roots", "trig_roots"))
        return dict(body=body, prologue=prologue, raw_max=max(_bound(nodes), self.plan.max_solutions, 1),
                    free_loops=has_kind(nodes, "free_loop"), near=has_kind(nodes, "near"))

    def _rr_finish_lines(self, tree: _CTree) -> list[str]:
        """After the tree of the general path: polish, certify and deduplicate its candidates (as the Python
        module's _rr_finish), then apply the joint limits."""
        P, NAME, b = self.name, self.NAME, self.builder
        rows, offsets = [], []
        for j in self.robot.joints:
            rows.append([b.fold(v) for v in (j.a, sp.cos(j.alpha), sp.sin(j.alpha), j.d)])
            offsets.append(b.fold(j.theta))
        values = [v for r in rows for v in r] + offsets
        constant = all(v.is_number for v in values)

        def num(v):
            return _float(sp.N(v, 17)) if v.is_number else tree.expr(v)

        joints = self.robot.joints
        init = (f"{{{len(joints)}, {{" + ", ".join("{" + ", ".join(num(v) for v in r) + "}" for r in rows) + "}, {"
                + ", ".join(num(v) for v in offsets) + "}, {" + ", ".join("1" if j.revolute else "0" for j in joints)
                + "}, {" + ", ".join("0" if j.index in self.robot.free else "1" for j in joints)  # free joints stay
                + "}, " + ("1" if self.robot.convention == "standard" else "0") + "}")
        clip = f"(!_limits || {P}_ik_clip_(_sol))" if self.has_limits else "1"
        bounds = "_limits ? &_bounds : NULL" if self.has_limits else "NULL"
        return [
            "    {  /* polish every candidate on the FK, certify it by its residual, drop duplicates; then the limits */",
            f"        {'static const' if constant else 'const'} ikgen_rr_arm_ _arm = {init};",
            *([f"        static const ikgen_rr_bounds_ _bounds = {{{P}_ik_limited_, {P}_ik_lo_, {P}_ik_hi_}};"]
              if self.has_limits else []),
            f"        double _kept[{NAME}_IK_N_JOINTS * {NAME}_IK_RAW_MAX_];",
            f"        unsigned _kmask[{NAME}_IK_RAW_MAX_];",
            "        int _k, _j;",
            f"        const int _nk = ikgen_rr_finish_(&_arm, {bounds}, _rrcand, _rrmask, _rrc, _tgt, "
            f"{NAME}_IK_LENGTH_SCALE_, {_float(RR_TOL)}, _kept, _kmask, {NAME}_IK_RAW_MAX_);",
            "        for (_k = 0; _k < _nk; ++_k) {",
            f"            double *_sol = _sols + {NAME}_IK_N_JOINTS * _cnt;",
            f"            for (_j = 0; _j < {NAME}_IK_N_JOINTS; ++_j) _sol[_j] = _kept[{NAME}_IK_N_JOINTS * _k + _j];",
            f"            if ({clip}) _masks[_cnt++] = _kmask[_k];",
            "        }",
            "    }",
        ]

    def simd(self) -> dict:
        """The vectorised batch kernel (c_simd): its lane loop, or simd=False when the plan is not covered."""
        from .c_simd import LANES, SimdPrinter, SimdUnsupported, check_calls, simd_tree_class

        plan, robot = self.plan, self.robot
        off = dict(simd=False, simd_lanes=0)
        if plan.numeric or plan.general or robot.n_free or robot.exact is not None:
            return off
        tree = simd_tree_class(_CTree)(SimdPrinter(), self.name, robot.n, self.has_limits)
        nodes = self.builder.build()
        tree.plan_angles(nodes)
        try:
            tree.tree(mirror_loops(nodes, {j + 1: q for j, (_, q) in tree.angles.items()}), 2)
            check_calls(tree.lines)
        except SimdUnsupported:
            return off
        if not tree.branch_masks or len(tree.branch_masks) > max(_bound(nodes), plan.max_solutions, 1):
            return off  # (no emit; or more branches than RAW_MAX_ rows, which the tree's bound rules out)
        reads = tree.reads
        outer, _ = self._param_lines(reads, "_params")
        pose = ["r11", "r12", "r13", "px", "r21", "r22", "r23", "py", "r31", "r32", "r33", "pz"]
        lane = [f"const double {v} = _tg[{i} * {self.NAME}_IK_SIMD_LANES_ + _l];" for i, v in enumerate(pose) if v in reads]
        lane += _wrap_decls("double", [c_name(n) for n in tree.assigned])
        lane += [f"(void){c_name(n)};" for n in tree.assigned if n not in reads]
        return dict(simd=True, simd_lanes=LANES, simd_branches=len(tree.branch_masks),
                    simd_masks=", ".join(f"{m}u" for m in tree.branch_masks), simd_outer=outer, simd_lane=lane,
                    simd_body=tree.lines)

    def kernels(self) -> list[str]:
        """The C kernels the general path and the quartic pattern call, and the general path's plan table."""
        kinds = {node[0] for node in self.rr_nodes}
        if not kinds:
            return []
        kinds |= {"roots_eig" for node in self.rr_nodes if node[0] == "roots" and node[7]}
        out = elim_kernels(kinds)
        roots = [node for node in self.rr_nodes if node[0] == "roots"]
        if len(roots) > 1:  # (one elimination step per plan: its tables are named after the robot)
            raise CBackendError(f"C backend: {len(roots)} general-path roots nodes in one plan")
        for node in roots:
            _, _, _, _, degree, samples, prismatic, eig, _ = node
            out.append(rr_plan_table(self.name, degree, samples, prismatic, eig))
        return out

    # ---------------------------------------------------------------- forward kinematics
    def dh_product(self) -> list[str]:
        robot, plan, b, pr = self.robot, self.plan, self.builder, self.printer
        fk = b.fk_assignments()
        reads: set[str] = set()
        for _, e in fk:
            reads |= _symbols(e)
        cs = []
        for joint, off in zip(robot.joints, plan.offsets):
            j = joint.index
            if joint.revolute:
                th = b.fold(S(f"q{j}") + off)
                for fn, nm in ((sp.cos, f"c{j}"), (sp.sin, f"s{j}")):
                    if nm in reads:
                        cs.append((nm, fn(th)))
        for _, e in cs:
            reads |= _symbols(e)
        lines, _ = self._param_lines(reads, "_params")
        lines += [f"const double q{j.index} = _q[{i}];" for i, j in enumerate(robot.joints) if f"q{j.index}" in reads]
        if not any(f"q{j.index}" in reads for j in robot.joints):
            lines.append("(void)_q;")
        lines += [f"const double {n} = {pr.doprint(e)};" for n, e in cs]
        lines += [f"const double {c_name(n)} = {pr.doprint(e)};" for n, e in fk]
        lines += [f"_f[{4 * r + c}] = _f{r}{c};" for r in range(3) for c in range(4)]
        return lines

    def free_value_lines(self) -> list[str]:
        """The body of _ik_free_values(q, v): the free joints' values, or a swivel plan's arm angle psi(q)
        from the DH product of q (Plan.arm_angle)."""
        robot, plan, b, pr = self.robot, self.plan, self.builder, self.printer
        if not robot.swivel:
            return [f"for (k = 0; k < {self.NAME}_IK_N_FREE; ++k) v[k] = q[{self.name}_ik_free_joints_[k] - 1];"]
        from ..swivel import H_NAMES, VERTICAL

        e = {k: pr.doprint(b.fold(x)) for k, x in plan.arm_angle}
        reads = set().union(*(_symbols(b.fold(x)) for _, x in plan.arm_angle))
        pose = ["r11", "r12", "r13", "px", "r21", "r22", "r23", "py", "r31", "r32", "r33", "pz"]
        lines = ["double _f[12], " + ", ".join(H_NAMES) + ";", f"{self.name}_ik_dh_product_(q{', params' if self.free else ''}, _f);"]
        lines += [f"const double {v} = _f[{i}];" for i, v in enumerate(pose) if v in reads]
        for joint, off in zip(robot.joints[:3], plan.offsets):
            j = joint.index
            th = b.fold(S(f"q{j}") + off)
            lines += [f"const double q{j} = q[{j - 1}];"]
            lines += [f"const double {v}{j} = {fn}({pr.doprint(th)});" for v, fn in (("c", "cos"), ("s", "sin"))
                      if f"{v}{j}" in reads]
        lines += ["(void)k;", f"if ({e['h2']} > {_float(VERTICAL)} * ({e['L2']})) {{",
                  *(f"    {n} = {e[k]};" for n, k in zip(H_NAMES, ("hx", "hy", "hz"))), "} else {",
                  *(f"    {n} = {e[k]};" for n, k in zip(H_NAMES, ("gx", "gy", "gz"))), "}",
                  f"v[0] = atan2({e['num']}, {e['den']});"]
        return lines

    # ---------------------------------------------------------------- base and tool frames
    def frames(self) -> dict:
        robot, P = self.robot, self.name
        tables, pose, fk_out = [], [], []
        pose_task = self.plan.task.kind == "pose"  # the other tasks read the pose by task_code.c_target
        # (a URDF's closed form: the FK is the exact chain's, and the snapped frames only enter inverted)
        fk_frames = robot.exact is None or self.plan.numeric
        if robot.base is not None:
            if fk_frames:
                tables.append(f"static const double {P}_ik_base_[16] = {{{_matrix_init(robot.base)}}};")
            if pose_task:
                tables.append(f"static const double {P}_ik_base_inv_[16] = {{{_matrix_init(_inv(robot.base))}}};")
        if robot.tool is not None:
            if fk_frames:
                tables.append(f"static const double {P}_ik_tool_[16] = {{{_matrix_init(robot.tool)}}};")
            if pose_task:
                tables.append(f"static const double {P}_ik_tool_inv_[16] = {{{_matrix_init(_inv(robot.tool))}}};")
        # IK: T_dh = base^-1 T tool^-1, the 3x4 top into _tgt
        src = "_pose"
        if robot.base is not None and pose_task:
            pose.append("double _pb[16];")
            pose.append(f"{P}_ik_mul4_({P}_ik_base_inv_, {src}, _pb);")
            src = "_pb"
        if robot.tool is not None and pose_task:
            pose.append("double _pt[16];")
            pose.append(f"{P}_ik_mul4_({src}, {P}_ik_tool_inv_, _pt);")
            src = "_pt"
        if self.plan.task.kind != "pose":  # the task's entries of base^-1 T (or of T_dh), from the pose itself
            pose = c_target(self.plan, P, "_pose")
        else:
            pose.append(f"for (_i = 0; _i < 12; ++_i) _tgt[_i] = {src}[_i];")
        # FK: T = base A1..An tool
        fk_out.append("double _a[16];")
        fk_out.append("for (_i = 0; _i < 12; ++_i) _a[_i] = _f[_i];")
        fk_out.append("_a[12] = 0.0; _a[13] = 0.0; _a[14] = 0.0; _a[15] = 1.0;")
        cur = "_a"
        steps = []
        if robot.base is not None:
            steps.append((f"{P}_ik_base_", "L"))
        if robot.tool is not None:
            steps.append((f"{P}_ik_tool_", "R"))
        for k, (mat, side) in enumerate(steps):
            last = k == len(steps) - 1
            dst = "T" if last else "_b"
            if not last:
                fk_out.append("double _b[16];")
            fk_out.append(f"{P}_ik_mul4_({mat}, {cur}, {dst});" if side == "L" else f"{P}_ik_mul4_({cur}, {mat}, {dst});")
            cur = dst
        if not steps:
            fk_out.append("for (_i = 0; _i < 16; ++_i) T[_i] = _a[_i];")
        helpers = []
        if steps:
            helpers.append(render("c/mul4.c.j2", dict(name=P)))
        return dict(frame_tables=tables, pose_lines=pose, fk_out=fk_out, helpers=helpers, **self.task_tables())

    def task_tables(self) -> dict:
        """The entries the FK check compares, and the tool columns for the vector tasks."""
        task, robot = self.plan.task, self.robot
        if task.kind == "pose":
            return dict(task_entries="", task_count=0, task_tool="")
        entries = ", ".join(f"{{{i}, {k}}}" for i, k in entry_indices(task))
        tool = ""
        if not task.matrix and robot.tool is not None:
            tool = ", ".join(_float(robot.tool[i][k]) for i in range(3) for k in range(4))
        return dict(task_entries=entries, task_count=len(task.entries), task_tool=tool)

    # ---------------------------------------------------------------- tables and docs
    def tables(self) -> dict:
        robot, P = self.robot, self.name
        n = robot.n
        rev = ", ".join("1" if j.revolute else "0" for j in robot.joints)
        out = [f"static const int {P}_ik_revolute_[{n}] = {{{rev}}};"]
        clip = []
        if self.has_limits:
            lim = [j.limits for j in robot.joints]
            out.append(f"static const int {P}_ik_limited_[{n}] = {{{', '.join('0' if l is None else '1' for l in lim)}}};")
            out.append(f"static const double {P}_ik_lo_[{n}] = {{{', '.join('0.0' if l is None else _float(l[0]) for l in lim)}}};")
            out.append(f"static const double {P}_ik_hi_[{n}] = {{{', '.join('0.0' if l is None else _float(l[1]) for l in lim)}}};")
            clip.append(render("c/clip.c.j2", dict(name=P, NAME=self.NAME, slack=_float(clip_slack(self.plan)),
                                                      on=_float(CLIP_ON))))
        if self.free:
            names = ", ".join(f'"{p}"' for p in self.free)
            param_name = [f"static const char *const names[{len(self.free)}] = {{{names}}};",
                          f"return (i >= 0 && i < {len(self.free)}) ? names[i] : NULL;"]
        else:
            param_name = ["(void)i;", "return NULL;"]
        if robot.joint_names:
            names = ", ".join(_c_string(v) for v in robot.joint_names)
            joint_name = [f"static const char *const names[{n}] = {{{names}}};",
                          f"return (i >= 0 && i < {n}) ? names[i] : NULL;"]
        else:
            joint_name = [f'return (i >= 0 && i < {n}) ? "" : NULL;']
        return dict(static_tables=out, clip=clip, param_name_body=param_name, joint_name_body=joint_name,
                    base_link=_c_string(robot.base_link), tip_link=_c_string(robot.tip_link))

    def doc(self) -> dict:
        robot, plan = self.robot, self.plan
        rows = [_comment(r) for r in dh_rows(robot)]
        fams = [_comment(f) for f in family_summary(plan)]
        param_defines = [f"#define {self.NAME}_IK_PARAM_{p} {i}" for i, p in enumerate(self.free)]
        param_doc = []
        if self.free:
            param_doc = ["     params       the robot parameters without a value in the robot file, in this order:",
                         *(f"                  params[{i}] = {p}  ({self.NAME}_IK_PARAM_{p})" for i, p in enumerate(self.free))]
        if fams:
            fams = [" Singular cases (the free joint is held at q = 0, or at the next tried value when that gives",
                    " no solution):", *(f"     {f}" for f in fams), ""]
        base = [] if robot.base is None else ["base " + _comment(str([list(r) for r in robot.base]))]
        tool = [] if robot.tool is None else ["tool " + _comment(str([list(r) for r in robot.tool]))]
        known = [f"{p.name} = {float(p.value)!r}" for p in robot.parameters if p.value is not None]
        return dict(dh_rows=rows, families=fams, param_defines=param_defines, param_doc=param_doc,
                    frame_doc=base + tool, known_params=known, urdf_doc=urdf_doc(robot))

    def _free_ranges(self) -> list[tuple[float, float]]:
        return [r for r in free_ranges(self.plan)[0]]

    def _free_periodic(self) -> list[bool]:
        return free_ranges(self.plan)[1]

    def build(self) -> dict:
        plan, robot = self.plan, self.robot
        pdecl = ", const double *params" if self.free else ""
        parg = ", params" if self.free else ""
        ctx = dict(
            version=__version__,
            source=_comment(robot.source),
            name=self.name,
            NAME=self.NAME,
            convention=robot.convention,
            n=robot.n,
            n_params=len(self.free),
            max_solutions=plan.max_solutions,
            check_default=1 if plan.needs_check else 0,
            check_tol=_float(plan.check_tol),
            guard_rel=_float(self.builder.guard_rel),
            length_scale=_float(plan.length_scale),
            task=plan.task.kind,
            n_free=robot.n_free,
            general=self.builder.polish,
            reach=fallback_reach_text(plan, _float) if self.builder.polish else None,
            free_decl=", const double *_free" if robot.n_free else "",
            free_arg=", _free" if robot.n_free else "",
            sort_max=max(min(plan.max_solutions * FREE_SAMPLES.get(robot.n_free, 6) ** robot.n_free, 1024), 1)
            if robot.n_free else None,
            free_joints=", ".join(str(j) for j in robot.free) if not robot.swivel else "0",
            swivel=robot.swivel,
            free_value_lines=self.free_value_lines(),
            free_lo=", ".join(_float(v) for v, _ in self._free_ranges()),
            free_hi=", ".join(_float(v) for _, v in self._free_ranges()),
            free_periodic=", ".join("1" if p else "0" for p in self._free_periodic()),
            free_samples=FREE_SAMPLES.get(robot.n_free, 6),
            has_limits=self.has_limits,
            exact=robot.exact is not None and not plan.numeric,
            linalg=c_linalg(["null_right"]) if robot.exact is not None and not plan.numeric else "",
            pdecl=pdecl,
            parg=parg,
            pdecl_i=", const double *_params" if self.free else "",
            parg_i=", _params" if self.free else "",
            params_or_null="params" if self.free else "NULL",
            dh_product=self.dh_product(),
        )
        ctx.update(self.solver())
        ctx["sort_max"] = max(ctx["sort_max"] or 0, ctx["raw_max"])
        ctx.update(self.frames())
        ctx.update(self.tables())
        ctx.update(self.doc())
        ctx["helpers"] = ctx["helpers"] + ctx.pop("clip") + self.kernels()
        ctx.update(numeric_context(plan, self.printer))
        ctx.update(c_branches(plan, self.printer, self.name, lambda reads: self._param_lines(reads, "_params")[0]))
        ctx.update(self.simd())
        return ctx


def unsupported(plan: Plan) -> str:
    """Why the C backend cannot print this plan ("" when it can)."""
    if plan.general and plan.robot.n > RR_MAX_JOINTS:
        return f"the C general path's polish takes at most {RR_MAX_JOINTS} joints"
    return ""


def emit_c(plan: Plan) -> dict[str, str]:
    """Source text of <name>_ik.h and <name>_ik.c.

    Raises:
        CBackendError: for a plan the C backend does not print yet (see `unsupported`).
    """
    why = unsupported(plan)
    if why:
        raise CBackendError(f"{plan.robot.name}: {why}; generate the Python solver with --lang python")
    ctx = _Context(plan).build()
    name = plan.robot.name
    return {f"{name}_ik.h": render("c/solver.h.j2", ctx), f"{name}_ik.c": render("c/solver.c.j2", ctx)}
