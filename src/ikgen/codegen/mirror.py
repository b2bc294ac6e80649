"""The second root of a two-root step from the first: a loop2 unrolled into "loop2m" nodes.

A two-root step's loop runs its body with its sign k = +1, then k = -1. Much of the body is *even* in k (it
has the same value for both roots: a radius, a guard, a norm) or *odd* (it changes sign exactly: the wrist's
s5 = -k q, and every sum of products with one odd factor each, since IEEE arithmetic is symmetric under
negation). The second root then needs none of the even statements (their variables still hold the values the
first root computed), only a negation of each odd value something still reads, and no atan2 for a joint whose
cos and sin are even or odd:

    (c, s) -> (c, -s)    the angle negated                 (an elbow's or a wrist's middle joint)
    (c, s) -> (-c, -s)   the angle plus or minus pi        (the wrist flip: q4 + pi, q6 + pi)
    (c, s) -> (-c, s)    pi minus the angle
(for a joint with an offset k, whose angle is q = theta + k: 2k - q, q + pi and pi + 2k - q, wrapped to (-pi, pi]).

Everything else (a statement of neither parity, a nested loop, a guard whose condition is neither) is
computed again as in the first root. `mirror_loops` turns each loop2 whose second root saves an atan2 this way
into ("loop2m", var, merge, body, body2): body with var = +1, then body2 with var = -1 unless merge. Every
scalar backend prints it; the numbers are the first root's to the last bit (negations) or within one rounding
of pi (the shifts).

Printers hold joint j's angle in `_qa<j>`, assigned where c<j> and s<j> are assigned together (`angles`: the
joints for which the printer does so); the mirrored angles are assignments to those names.
"""

from __future__ import annotations

import math

import sympy as sp

from .tree import S, sub_blocks

EVEN, ODD, NEITHER = 1, -1, 0
_LOOPS = ("loop2", "loop2m", "free_loop", "free_all", "roots", "trig_roots")


def mirror_loops(nodes: list, angles: dict) -> list:
    """The tree with every loop2 whose second root saves an atan2 as a loop2m (inner loops first).

    Args:
        nodes: a code tree (tree.TreeBuilder, possibly hoisted).
        angles: {joint j (1-based): its angle in c<j>, s<j>} for the joints whose angle the printer holds in
            _qa<j> (see the module docstring). An angle that is its DH angle plus a constant (atan2(s<j>, c<j>),
            or with a joint offset atan2 of c<j>, s<j> rotated) is mirrored; any other is computed again wherever
            c<j> and s<j> are.
    """
    offsets = {j: k for j, k in ((j, _offset(q, j)) for j, q in angles.items()) if k is not None}
    return _walk(nodes, (set(angles), offsets), frozenset())


def _offset(q, j: int):
    """k where the angle q in c<j>, s<j> is theta + k (mod 2 pi) for every DH angle theta (a joint offset: q =
    atan2(-s, -c) is theta - pi), as an exact multiple of pi/2 where it is one; None where q is not of that form."""
    q = sp.sympify(q)
    c, s = S(f"c{j}"), S(f"s{j}")
    if q.free_symbols - {c, s}:
        return None
    ks = []
    for t in (0.0, 1.0, 2.5, -2.0):
        v = q.xreplace({c: sp.Float(math.cos(t), 30), s: sp.Float(math.sin(t), 30)}).evalf(30)
        if not v.is_Number:
            return None
        ks.append(math.remainder(float(v) - t, 2 * math.pi))
    if any(abs(math.remainder(k - ks[0], 2 * math.pi)) > 1e-12 for k in ks):
        return None
    quarter = round(ks[0] / (math.pi / 2))
    return sp.pi * quarter / 2 if abs(ks[0] - quarter * math.pi / 2) < 1e-12 else sp.Float(ks[0], 17)


def _walk(nodes: list, angles: tuple, after: frozenset) -> list:
    """angles: (the printer's angle joints, their offsets); after: what is read after these nodes."""
    out = []
    for i, node in enumerate(nodes):
        later = after | _reads_all(nodes[i + 1:])
        kind = node[0]
        if kind == "loop2":
            _, var, merge, body = node
            body = _walk(body, angles, later)
            body2 = _Mirror(var, *angles).second(body, later)
            node = ("loop2m", var, merge, body, body2) if body2 is not None else ("loop2", var, merge, body)
        elif kind == "guard":
            node = ("guard", node[1], _walk(node[2], angles, later))
        elif kind == "singular":
            node = ("singular", node[1], _walk(node[2], angles, later), _walk(node[3], angles, later))
        elif kind in ("free_loop", "free_all", "roots", "trig_roots"):
            node = node[:-1] + (_walk(node[-1], angles, later | _reads_all([node])),)
        out.append(node)
    return out


class _Split(Exception):
    """A recomputed angle's cos and sin would be assigned in two nodes."""


class _Mirror:
    """Builds the second root's statements of one loop2 body."""

    def __init__(self, var: str, angles: set[int], offsets: dict):
        self.var = var
        self.angles = angles
        self.offsets = offsets  # joint -> k: its angle is its DH angle plus k (see _offset)
        self.env: dict[str, int] = {var: ODD}  # parity of what the body assigned; names from outside are even
        self.saved = 0  # atan2 calls the second root does not make

    def second(self, body: list, after: frozenset) -> list | None:
        """The second root's nodes, or None when they would save no atan2 (or the body reads a name it
        reassigns, whose first-root value the second root would see)."""
        if not _single_assignment(body):
            return None
        try:
            nodes = self.block(body, frozenset())
        except _Split:
            return None
        if not self.saved:
            return None
        return _prune(nodes, set(after), self.angles)

    # -------------------------------------------------------------- parity
    def parity(self, e) -> int:
        if isinstance(e, (bool, int, float)) or e is None:
            return EVEN
        e = sp.sympify(e)
        if e.is_Number or e.is_NumberSymbol or e in (sp.true, sp.false):
            return EVEN
        if e.is_Symbol:
            return self.env.get(str(e), EVEN)
        args = [self.parity(a) for a in e.args]
        if NEITHER in args:
            return NEITHER
        if e.is_Add:
            return args[0] if all(a == args[0] for a in args) else NEITHER
        if e.is_Mul:
            return math.prod(args)
        if e.is_Pow:
            n = e.exp
            if args[0] == EVEN:
                return EVEN
            return (ODD if int(n) % 2 else EVEN) if n.is_Integer else NEITHER
        if isinstance(e, sp.Abs):
            return EVEN
        return EVEN if all(a == EVEN for a in args) else NEITHER  # functions, comparisons, logic: of even values

    def _flips(self, cond) -> bool:
        """cond is x < 0 or x > 0 (or <=, >=) with x odd: the second root takes the other side. (At x = 0
        both take the same side; the trees only select on the sign of a factor whose zero is a singular case
        or fails the guard that follows.)"""
        if not isinstance(cond, (sp.StrictLessThan, sp.StrictGreaterThan, sp.LessThan, sp.GreaterThan)):
            return False
        lhs, rhs = cond.args
        return rhs == 0 and self.parity(lhs) == ODD

    # -------------------------------------------------------------- blocks
    def block(self, nodes: list, later: frozenset) -> list:
        out = []
        for i, node in enumerate(nodes):
            out += self.node(node, later | _assigned_all(nodes[i + 1:]))
        return out

    def node(self, node: tuple, later: frozenset) -> list:
        kind = node[0]
        if kind == "assign":
            return self.assign(node[1], later)
        if kind == "select":
            return self.select(node, later)
        if kind == "guard":
            if self.parity(node[1]) != EVEN:
                return self.again(node)
            body = self.block(node[2], later)
            return [("guard", node[1], body)] if body else []
        if kind == "singular":
            if self.parity(node[1]) != EVEN:
                return self.again(node)
            case, regular = self.block(node[2], later), self.block(node[3], later)
            return [("singular", node[1], case, regular)] if case or regular else []
        if kind == "near":
            if node[2] is None and self.parity(node[1]) == EVEN:
                return []  # the flag is already set where it holds
            return self.again(node)
        if kind in ("emit", "emit_polish"):
            return [node]
        return self.again(node)  # a nested loop: computed again

    def again(self, node: tuple) -> list:
        """The node as in the first root: everything it assigns holds the second root's value after it."""
        for name in _assigned_all([node]):
            self.env[name] = NEITHER
        return [node]

    def assign(self, pairs: list, later: frozenset) -> list:
        # in order: a pair may read the ones before it in its group
        par = {}
        for n, e in pairs:
            par[n] = self.parity(e) if n not in later else NEITHER
            self.env[n] = par[n]
        names = set(par)
        joints = [j for j in self.angles if f"c{j}" in names and f"s{j}" in names]
        for j in joints:  # an angle from both or from neither: its atan2 is made again when either is recomputed
            c, s = f"c{j}", f"s{j}"
            if NEITHER in (par[c], par[s]) or j not in self.offsets:
                par[c] = par[s] = self.env[c] = self.env[s] = NEITHER
        out, chunk = [], []
        for n, e in pairs:
            if par[n] == NEITHER:
                chunk.append((n, e))
            elif par[n] == ODD:
                out += [("assign", chunk)] if chunk else []
                chunk = []
                out.append(("assign", [(n, -S(n))]))  # (one per node: a printer then makes no angle of it)
        out += [("assign", chunk)] if chunk else []
        for j in joints:
            if par[f"c{j}"] == NEITHER and not any({f"c{j}", f"s{j}"} <= {m for m, _ in node[1]} for node in out):
                raise _Split(j)  # (a negation between the two: the printer would make no angle of them)
            out += self.angle(j)
        return out

    def select(self, node: tuple, later: frozenset) -> list:
        _, cond, then, orelse = node
        names = [n for n, _ in then] + [n for n, _ in orelse if n not in {m for m, _ in then}]
        t, o = dict(then), dict(orelse)
        par = {}
        if self.parity(cond) == EVEN:  # the same side: each name as that side's value
            for n in names:
                pt = self.parity(t.get(n, S(n)))
                po = self.parity(o.get(n, S(n)))
                par[n] = pt if pt == po and n not in later else NEITHER
        elif self._flips(cond):  # the other side: a name whose two sides are opposite is odd if they are even
            for n in names:
                a, b = t.get(n, S(n)), o.get(n, S(n))
                p = self.parity(b)
                par[n] = -p if sp.expand(a + b) == 0 and p != NEITHER and n not in later else NEITHER
        else:
            par = {n: NEITHER for n in names}
        joints = [j for j in self.angles if f"c{j}" in names and f"s{j}" in names]
        if any(p == NEITHER for p in par.values()) or any(j not in self.offsets for j in joints):
            return self.again(node)
        out = []
        for n in names:
            if par[n] == ODD:
                out.append(("assign", [(n, -S(n))]))
            self.env[n] = par[n]
        for j in joints:
            out += self.angle(j)
        return out

    def angle(self, j: int) -> list:
        """_qa<j> of the second root from the first's, by the parities of c<j> and s<j> (q = theta + k: theta ->
        -theta gives 2k - q, theta -> pi - theta gives pi + 2k - q, theta -> theta + pi gives q + pi)."""
        pc, ps = self.env[f"c{j}"], self.env[f"s{j}"]
        if NEITHER in (pc, ps):
            return []  # computed again, and its angle with it
        name, qa = f"_qa{j}", S(f"_qa{j}")
        self.saved += 1
        if (pc, ps) == (EVEN, EVEN):
            return []
        if (pc, ps) == (ODD, ODD):  # (-c, -s): the angle plus or minus pi, in (-pi, pi]
            return [("select", qa > 0, [(name, qa - sp.pi)], [(name, qa + sp.pi)])]
        K = 2 * self.offsets[j] + (sp.pi if (pc, ps) == (ODD, EVEN) else 0)  # q' = K - q
        turns = sp.floor((K + sp.pi) / (2 * sp.pi)) if K.is_number and K.has(sp.pi) else None
        K = K - 2 * sp.pi * turns if turns is not None else sp.Float(math.remainder(float(K), 2 * math.pi), 17)
        if K == 0:
            return [("assign", [(name, -qa)])]
        if K in (sp.pi, -sp.pi):
            return [("select", qa > 0, [(name, sp.pi - qa)], [(name, -sp.pi - qa)])]
        return [("assign", [(name, K - qa)]),
                ("select", qa > sp.pi, [(name, qa - 2 * sp.pi)], []),
                ("select", qa <= -sp.pi, [(name, qa + 2 * sp.pi)], [])]


# ------------------------------------------------------------------ helpers
def _names(e) -> set[str]:
    if e is None or isinstance(e, (bool, int, float, str)):
        return set()
    return {str(x) for x in sp.sympify(e).free_symbols}


def _reads(node: tuple, angles: set[int] | None = None) -> set[str]:
    """Names a node reads at its own level (not in its blocks); an emit reads _qa<j> for the joints in angles
    (None: every joint's _qa<j> and what its expression reads)."""
    kind = node[0]
    if kind == "assign":
        return set().union(*(_names(e) for _, e in node[1]))
    if kind == "select":
        return _names(node[1]).union(*(_names(e) for _, e in node[2] + node[3]))
    if kind in ("guard", "singular"):
        return _names(node[1])
    if kind == "near":
        return _names(node[1]) | (_reads(node[2]) if node[2] is not None else set())
    if kind in ("loop2", "loop2m"):
        return _names(node[2])
    if kind in ("emit", "emit_polish"):
        out = set()
        for j, q in enumerate(node[1], start=1):
            if angles is None or j not in angles:
                out |= _names(q)
            if angles is None or j in angles:
                out.add(f"_qa{j}")
        return out
    if kind == "roots":
        return set().union(*(_names(e) for M in (node[2], node[3]) for row in M for e in row))
    if kind == "trig_roots":
        return set().union(*(_names(c) for c in node[3]))
    return set()


def _reads_all(nodes: list, angles: set[int] | None = None) -> frozenset:
    out: set[str] = set()
    for node in nodes:
        out |= _reads(node, angles)
        for block in sub_blocks(node):
            out |= _reads_all(block, angles)
    return frozenset(out)


def _assigned(node: tuple) -> set[str]:
    kind = node[0]
    if kind == "assign":
        return {n for n, _ in node[1]}
    if kind == "select":
        return {n for n, _ in node[2] + node[3]}
    if kind == "near" and node[2] is not None:
        return _assigned(node[2])
    if kind in ("loop2", "loop2m", "free_loop", "free_all"):
        return {node[1]}
    if kind == "roots":
        return set(node[1])
    if kind == "trig_roots":
        return {node[1], node[2]}
    return set()


def _assigned_all(nodes: list) -> frozenset:
    """Names the nodes assign, in their blocks too; with the angles printers make of c<j>, s<j>."""
    out: set[str] = set()
    for node in nodes:
        out |= _assigned(node)
        for block in sub_blocks(node):
            out |= _assigned_all(block)
    out |= {f"_qa{n[1:]}" for n in out if n[:1] == "c" and n[1:].isdigit() and f"s{n[1:]}" in out}
    return frozenset(out)


def _single_assignment(body: list) -> bool:
    """No name the body assigns is read on a path before the body assigns it there (the second root would see
    the first root's value, not the one from before the loop). Conservative: a name assigned inside a block
    counts as assigned after that block only where it is a loop's variable."""
    mine = {n for n in _assigned_all(body) if not n.startswith("_qa")}

    def walk(nodes, done: frozenset) -> bool:
        for node in nodes:
            if node[0] == "assign":  # in order: a pair may read the ones before it
                for n, e in node[1]:
                    if (_names(e) - done) & mine:
                        return False
                    done = done | {n}
                continue
            if (_reads(node) - done) & mine:
                return False
            inner = done | ({node[1]} if node[0] in ("loop2", "loop2m", "free_loop", "free_all") else set())
            if node[0] in ("roots", "trig_roots"):
                inner = done | _assigned(node)
            if not all(walk(b, inner) for b in sub_blocks(node)):
                return False
            done = done | _assigned(node)
        return True

    return walk(body, frozenset())


def _prune(nodes: list, live: set[str], angles: set[int]) -> list:
    """The second root's nodes without the negations nothing reads (backwards liveness; `live`: what is read
    after them)."""
    out = []
    for node in reversed(nodes):
        kind = node[0]
        if kind == "assign" and len(node[1]) == 1 and node[1][0][1] == -S(node[1][0][0]):
            name = node[1][0][0]
            if name not in live:
                continue
            out.append(node)  # (x = -x reads x: x stays live)
            continue
        if kind == "guard":
            body = _prune(node[2], set(live), angles)
            node = ("guard", node[1], body)
            live |= _reads_all(body, angles)
        elif kind == "singular":
            case, regular = _prune(node[2], set(live), angles), _prune(node[3], set(live), angles)
            node = ("singular", node[1], case, regular)
            live |= _reads_all(case, angles) | _reads_all(regular, angles)
        else:
            for block in sub_blocks(node):
                live |= _reads_all(block, angles)
        if kind == "assign":
            for n, e in reversed(node[1]):
                live.discard(n)
                live |= _names(e)
        else:
            live |= _reads(node, angles)
        out.append(node)
    return out[::-1]
