"""C backend, vectorised batch: the code tree printed once more as a structure-of-arrays kernel.

The kernel solves LANES poses at once in one loop over the lanes that the compiler vectorises
(`#pragma omp simd`, on under -fopenmp-simd -DIKGEN_OMP_SIMD or -fopenmp; without it gcc's cost model
keeps this large loop scalar): every quantity is a scalar of one lane, every branch is computed
unconditionally and the branch tree is flattened:
    * each loop2 is unrolled (k = +1, then k = -1), so the emits come in the scalar solver's order;
    * a guard selects the lane's mask `_ok<i>` (1.0 live, 0.0 not: doubles, which vectorise with the
      double comparisons) down to 0 where it fails; a loop2 drops its -1 copy where the merge
      condition (a double root) holds;
    * a "select" (conditional assignment) is a selection, `x = c ? new : x`, both values computed first
      (gcc does not speculate a sqrt or a division out of one side of a selection);
    * a singular case that gives solutions flags the pose (`_fbl`): the driver solves it with the
      scalar solver; one that gives none just drops those branches; so does a "near" node where its
      condition holds (the scalar solver refines those candidates by Newton steps);
    * an emit stores the joint values of its branch and its mask (0 where a value is not finite, the
      scalar emit's test).
The scalar solver's expressions are printed by the same printer, so a live branch's values are the
scalar solver's bits; atan2 is `ikgen_atan2v_`, the branch-free atan2 of solver.c.j2 with its octant
table replaced by selections (no gather), which gives the same bits. Plans whose regular path needs a
free loop, the general 6R path, the quartic pattern or a libm call other than sqrt/fabs are not
printed (the batch keeps the scalar loop).
"""

from __future__ import annotations

import re

from .printing import CPrinter
from .tree import sub_blocks

LANES = 8  # poses per kernel call (4, 16 and 32 measured the same; benchmarks/PROFILE.md)
# what the kernel may call: vectorisable functions, and `if` (only on the constant copy index of an unrolled loop2)
_VECTOR_CALLS = frozenset({"sqrt", "fabs", "ikgen_atan2v_", "if"})


class SimdUnsupported(Exception):
    """The regular path of the tree has a node or a call the vectorised kernel does not print."""


class SimdPrinter(CPrinter):
    """CPrinter with the branch-free, table-free atan2."""

    def _print_atan2(self, expr):
        return f"ikgen_atan2v_({self._print(expr.args[0])}, {self._print(expr.args[1])})"


def _has_emit(nodes: list) -> bool:
    return any(node[0] in ("emit", "emit_polish") or any(_has_emit(b) for b in sub_blocks(node)) for node in nodes)


def simd_tree_class(base):
    """The lane printer, a subclass of c_backend's tree printer `base` (passed in: c_backend imports
    this module)."""

    class SimdTree(base):
        """Prints a code tree as the body of the kernel's loop over lanes."""

        def __init__(self, *args):
            super().__init__(*args)
            self.ok = "_ok0"
            self.oks = 0
            self.branch_masks: list[int] = []  # the free-family mask of each emit, in the scalar order

        def fresh_ok(self, indent: int, value: str) -> str:
            self.oks += 1
            name = f"_ok{self.oks}"
            self.add(indent, f"const double {name} = {value};")
            self.add(indent, f"(void){name};")
            return name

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
                elif kind == "guard":
                    _, cond, body = node
                    self.add(indent, "{")
                    outer, self.ok = self.ok, self.fresh_ok(indent + 1, f"({self.expr(cond)}) ? {self.ok} : 0.0")
                    self.tree(body, indent + 1)
                    self.ok = outer
                    self.add(indent, "}")
                elif kind == "singular":
                    _, cond, case, regular = node
                    if _has_emit(case):  # the scalar solver takes these poses
                        self.add(indent, f"_fbl += ({self.expr(cond)}) ? {self.ok} : 0.0;")
                        self.tree(regular, indent)
                    else:  # no solution in this case: drop those branches
                        self.add(indent, "{")
                        outer, self.ok = self.ok, self.fresh_ok(indent + 1, f"({self.expr(cond)}) ? 0.0 : {self.ok}")
                        self.tree(regular, indent + 1)
                        self.ok = outer
                        self.add(indent, "}")
                elif kind == "near":  # near a double root or a singularity: the scalar solver refines the candidates
                    cond = "1" if node[1] is None else self.expr(node[1])
                    self.add(indent, f"_fbl += ({cond}) ? {self.ok} : 0.0;")
                    if node[2] is not None:
                        self.select(node[2], indent)
                elif kind == "select":
                    self.select(node, indent)
                elif kind == "loop2":
                    self.loop2(node, indent)
                elif kind == "loop2m":
                    self.loop2m(node, indent)
                elif kind == "emit":
                    _, qs, mask = node
                    b = len(self.branch_masks)
                    self.branch_masks.append(int(mask))
                    self.emits += 1
                    N = f"{self.prefix.upper()}_IK_N_JOINTS"
                    L = f"{self.prefix.upper()}_IK_SIMD_LANES_"
                    values = []
                    for j, q in enumerate(qs):
                        value = self.value(indent, f"_qa{j + 1}" if j in self.angles else self.expr(q))
                        self.reads.add(value)
                        self.add(indent, f"_out[({b} * {N} + {j}) * {L} + _l] = {value};")
                        values.append(value)
                    # the scalar emit's finiteness test (_ik_finite_: every v - v is 0), in the lanes
                    finite = " + ".join(f"({v} - {v})" for v in values)
                    self.add(indent, f"_ok[{b} * {L} + _l] = {finite} == 0.0 ? {self.ok} : 0.0;")
                else:
                    raise SimdUnsupported(kind)

        def select(self, node: tuple, indent: int) -> None:
            # both values computed unconditionally (into temporaries): a value inside `c ? a : b` is only
            # evaluated on its side, and the vectoriser does not speculate what could trap (sqrt, /)
            _, cond, then, orelse = node
            self.oks += 1
            c = f"_sel{self.oks}"
            self.add(indent, "{")
            self.add(indent + 1, f"const double {c} = ({self.expr(cond)}) ? 1.0 : 0.0;")
            for assigns, keep in ((then, False), (orelse, True)):
                names = set()
                for name, value in assigns:
                    new = self.value(indent + 1, self.expr(value))
                    old = self.write(name)
                    self.add(indent + 1, f"{old} = {c} != 0.0 ? {old if keep else new} : {new if keep else old};")
                    names.add(name)
                for j, (cs, q) in self.angles.items():
                    if cs <= names:
                        new = self.value(indent + 1, self.expr(q))
                        qa = self.write(f"_qa{j + 1}")
                        self.add(indent + 1, f"{qa} = {c} != 0.0 ? {qa if keep else new} : {new if keep else qa};")
            self.add(indent, "}")

        def value(self, indent: int, text: str) -> str:
            """`text` in a fresh constant (unless it is a name or a number)."""
            if re.fullmatch(r"[A-Za-z_]\w*|[-+0-9.e]+", text):
                return text
            self.oks += 1
            self.add(indent, f"const double _sv{self.oks} = {text};")
            return f"_sv{self.oks}"

        def loop2(self, node: tuple, indent: int) -> None:
            _, var, merge, body = node
            self.loops += 1
            idx, mg = f"_li{self.loops}", f"_mg{self.loops}"
            self.add(indent, "{")
            self.add(indent + 1, f"const double {mg} = ({self.expr(merge)}) ? 0.0 : {self.ok};  /* a double root: one copy */")
            loops, halves = self.loops, self.halves
            for copy in (0, 1):
                # both copies use the same names: the second reads the first's _qh (its root pair's atan2)
                self.loops, self.halves = loops, halves
                self.add(indent + 1, "{")
                self.add(indent + 2, f"const int {idx} = {copy};")
                self.add(indent + 2, f"(void){idx};")
                outer, self.ok = self.ok, self.fresh_ok(indent + 2, self.ok if copy == 0 else mg)
                self.add(indent + 2, f"{self.write(var)} = {'1.0' if copy == 0 else '-1.0'};")
                self._pairs.append((var, idx, id(body)))
                self.tree(body, indent + 2)
                self._pairs.pop()
                self.ok = outer
                self.add(indent + 1, "}")
            self.add(indent, "}")

        def loop2m(self, node: tuple, indent: int) -> None:
            # the second root's body2 reads the first's values (mirror.py): every statement runs in every lane,
            # so a value body2 does not compute again is the first copy's
            _, var, merge, body, body2 = node
            self.loops += 1
            mg = f"_mg{self.loops}"
            self.add(indent, "{")
            self.add(indent + 1, f"const double {mg} = ({self.expr(merge)}) ? 0.0 : {self.ok};  /* a double root: one copy */")
            for sign, ok, nodes in (("1.0", self.ok, body), ("-1.0", mg, body2)):
                self.add(indent + 1, "{")
                outer, self.ok = self.ok, self.fresh_ok(indent + 2, ok)
                self.add(indent + 2, f"{self.write(var)} = {sign};")
                self.tree(nodes, indent + 2)
                self.ok = outer
                self.add(indent + 1, "}")
            self.add(indent, "}")

    return SimdTree


def check_calls(lines: list[str]) -> None:
    """Raises SimdUnsupported when the kernel would call a function the vectoriser cannot take."""
    for line in lines:
        for fn in re.findall(r"\b([A-Za-z_]\w*)\s*\(", line):
            if fn not in _VECTOR_CALLS:
                raise SimdUnsupported(f"calls {fn}")
