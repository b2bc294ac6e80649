"""The solution plan: plain data produced by the derivation and consumed by every backend.

A plan is a sequence of `Step`s. Each step determines one quantity (a joint's DH angle, a prismatic
joint value, or a sum of parallel-axis angles) with one named pattern, and may fork into branches.
Steps are nested: step k runs once for every branch of steps 1..k-1. A step with a `Singular` case
runs `singular.rest` instead of itself and everything after it when its measure drops below its
tolerance.

Symbols used in expressions:
    r11..r33, px, py, pz   target pose after removing base and tool (T_dh = base^-1 T tool^-1)
    c<j>, s<j>             cos/sin of the DH angle of revolute joint j (theta_j = q_j + offset_j)
    q<j>                   value of prismatic joint j (DH length d_j = offset_j + q_j)
    c<jk..>, s<jk..>       cos/sin of a signed sum of parallel-axis DH angles (see Step.signs)
    parameter names        robot parameters; those without values are runtime arguments
    names in Plan.constants  derived numeric constants (cos/sin of fixed twist angles, ...)
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from .robot import Robot
from .task import POSE_TASK, Task

# Methods and the inputs they carry (each input is a SymPy expression of already known symbols).
METHODS = {
    "pair": ("a1", "b1", "e1", "a2", "b2", "e2"),  # a_i cos + b_i sin = e_i, i = 1, 2  -> one atan2
    "acos_bsin": ("a", "b", "e"),  # a cos + b sin = e                     -> two atan2 branches
    "cos": ("a", "b", "e"),  # a cos = e (b = 0)                      -> two branches
    "sin": ("a", "b", "e"),  # b sin = e (a = 0)                      -> two branches
    "linear": ("num", "den"),  # q = num / den (least squares over equations a_i q = e_i)
    "quadratic": ("a", "b", "e"),  # a q^2 + b q + e = 0                    -> two roots
    "quartic": ("k0", "kc", "ks", "kcc", "kcs"),  # k0 + kc c + ks s + kcc c^2 + kcs c s = 0 -> up to 4 roots
    "sum_of_angles": ("c", "s"),  # cos/sin of theta_j from known angles by angle addition
    "fixed": ("c", "s"),  # a free joint held at a documented value (singular case)
    "fixed_prismatic": ("value",),
    "free": ("c", "s"),  # a free joint of a redundant arm: cos/sin of its DH angle from the runtime input
    "free_prismatic": ("value",),
    "elimination": (),  # the general 6R path: its data is Step.elimination (an `Elimination`)
    # an SRS arm's R03 (_sw11.._sw33) from its arm angle _fr0 (ikgen.swivel): h2 = |z0 x (W - S)|^2, L2 = |W - S|^2,
    # the reference h = (hx, hy, hz), or (gx, gy, gz) where h2 < 1e-14 L2, bound to _swhx.._swhz; for the documents
    # d = W - S, u3 (W - S in link 3's frame, in c4, s4) and the elbow axis a3; then R03's entries in h
    "swivel": ("h2", "L2", "hx", "hy", "hz", "gx", "gy", "gz", "dx", "dy", "dz", "ux", "uy", "uz", "ax", "ay", "az",
               "11", "12", "13", "21", "22", "23", "31", "32", "33"),
}


@dataclass(frozen=True)
class Equation:
    """Where a step's equation comes from.

    form: (k, m) means  A_k^-1 ... A_1^-1 T A_n^-1 ... A_{m+1}^-1 = A_{k+1} ... A_m. For the vector
        tasks (position, position+direction, planar) m = n and column c of the form is
        A_k^-1 ... A_1^-1 M e_c = A_{k+1} ... A_n tool e_c, with M = base^-1 T.
    entries: 1-based (row, column) entries of that matrix equation.
    kind: "entry" (one entry), "sum_of_squares" (squares of the entries added, so that the
        rotation of a joint drops out), or "pair_squares" (two equations whose coefficient vectors in
        another joint's cos/sin are orthogonal, squared and added with the constant weights that
        eliminate that joint), or "distance" (an SRS arm's |W - S|^2 from the pose and from the elbow:
        ikgen.swivel; no entries).
    lhs, rhs: the equation as typeset: lhs == rhs.
    """

    form: tuple[int, int]
    entries: tuple[tuple[int, int], ...]
    kind: str
    lhs: sp.Expr
    rhs: sp.Expr
    combo: tuple[int, sp.Expr] | None = None  # vector tasks: (d, mu), the tool origin minus mu times column d
    target: str = ""  # the matrix the form starts from, as typeset: "" for the target T; R_{03} for an SRS arm's shoulder
    chain: int = 0  # the joints of that form's chain (A_1..A_chain); 0: all of the arm's


@dataclass(frozen=True)
class Singular:
    """A degenerate case of a step: when `measure` < `tol`, the step's variable is not determined.

    free_joint is held at q = free_value and `rest` replaces this step and all steps after it.
    family lists the joints whose values depend on that choice (the free family). Some choices can
    leave the rest of the arm without a solution (or outside its limits), so the solvers try
    free_values in order (free_value first) and keep the first that yields a solution.
    """

    measure: sp.Expr
    tol: float
    free_joint: int
    free_value: float
    family: tuple[int, ...]
    rest: tuple["Step", ...]
    inconsistent: sp.Expr | None = None  # for acos_bsin/cos/sin: e; |e| > tol means no solution
    free_var: str = ""  # "q4", or "phi234" when a sum of angles is held at 0
    free_values: tuple[float, ...] = ()  # values tried in order; the first giving a solution is kept


# The 14 Raghavan-Roth equations of a line (p, l), in the row order of Elimination.lhs/rhs
EQUATION_NAMES = ("p_x", "p_y", "p_z", "l_x", "l_y", "l_z", "p.p", "p.l", "(p x l)_x", "(p x l)_y", "(p x l)_z",
                  "((p.p) l - 2 (p.l) p)_x", "((p.p) l - 2 (p.l) p)_y", "((p.p) l - 2 (p.l) p)_z")
MONOMIALS = ("1", "c", "s")  # (1, cos, sin) of one joint; a column is the mixed-radix index of these


@dataclass(frozen=True)
class Arrangement:
    """Which joint closes the loop (eliminated), in which direction the loop is read, and the roles.

    The loop holds the six joints that are not free; a free joint's screw, at its given value, is part
    of a fixed link.

    pair: the two joints eliminated linearly (then solved from the linear system);
    univariate: the joint of the determinant; others: the two joints taken from its null vector.
    """

    eliminated: int
    reverse: bool
    joints: tuple[int, ...] = (1, 2, 3, 4, 5, 6)  # the loop's six joints in chain order (not the free ones)

    @property
    def order(self) -> tuple[int, ...]:
        """The five other joints in loop order after the eliminated one."""
        step = -1 if self.reverse else 1
        at = self.joints.index(self.eliminated)
        return tuple(self.joints[(at + step * k) % 6] for k in range(1, 6))

    @property
    def pair(self) -> tuple[int, int]:
        return self.order[0], self.order[1]

    @property
    def univariate(self) -> int:
        return self.order[2]

    @property
    def others(self) -> tuple[int, int]:
        return self.order[3], self.order[4]

    def describe(self) -> str:
        p1, p2 = self.pair
        a, b = self.others
        return (f"the axis of q{self.eliminated} closes the loop ({'tip to base' if self.reverse else 'base to tip'}); "
                f"q{p1}, q{p2} are eliminated linearly; the determinant is in q{self.univariate}; "
                f"q{a}, q{b} come from its null vector")


@dataclass(frozen=True)
class Elimination:
    """The plain data of the general path for one arm (the plan's `Step.elimination`).

    lhs: 14 x 27 coefficients (rows EQUATION_NAMES; column 9 m_u + 3 m_a + m_b, m in MONOMIALS of
        the univariate joint and the others), SymPy expressions in the pose, parameters, constants.
    rhs: 14 x 9 coefficients on the pair's side (column 3 m_p1 + m_p2).
    quantities: (name, expression) of the pose quantities `_pq<k>` the entries are linear in: the
        coefficients of the 14 line quantities right after the link that holds the pose.
    degree: trigonometric degree of the determinant in theta_u (at most 2 degree real solutions).
    samples: determinants sampled per pose (2 degree + 1).
    trials: (arrangement, verdict) for every arrangement tried, in order.
    eig: the real roots theta_u as eigenvalues of the 24 x 24 linearization of M(theta_u) (Manocha-Canny),
        not from the determinant's polynomial: chosen where the determinant's roots lose configurations
        (an arm whose determinant has clusters of roots at every pose).
    """

    arrangement: Arrangement
    lhs: tuple[tuple[sp.Expr, ...], ...]
    rhs: tuple[tuple[sp.Expr, ...], ...]
    quantities: tuple[tuple[str, sp.Expr], ...]
    degree: int
    samples: int
    trials: tuple[tuple[Arrangement, str], ...] = ()
    eig: bool = False

    @property
    def max_solutions(self) -> int:
        return 2 * self.degree

    def report(self) -> str:
        roots = "; its roots as eigenvalues of a 24 x 24 companion matrix" if self.eig else ""
        return (f"{self.arrangement.describe()}; degree {2 * self.degree} in tan(q{self.arrangement.univariate}/2)"
                f"{roots}")


@dataclass(frozen=True)
class Step:
    """One solved quantity.

    var: the name of what is solved: "q3" for joint 3, "phi234" for a sum of angles.
    joints: joints it determines (one, or the members of a sum of angles).
    signs: for sums of angles, phi = sum(sign_k * theta_k) over `joints`.
    method: a key of METHODS.
    inputs: (name, expression) pairs in the order of METHODS[method].
    equations: the source equations.
    branches: how many branches this step can produce.
    guard: the expression that must be >= 0 for a real solution (None if always solvable); the
        backends accept it down to -1e-10 of its scale (a pose just outside a reach boundary).
    measure/tol: for methods that divide, the quantity whose smallness means the singular case.
    singular: the degenerate case, if any.
    """

    var: str
    joints: tuple[int, ...]
    method: str
    inputs: tuple[tuple[str, sp.Expr], ...]
    equations: tuple[Equation, ...] = ()
    signs: tuple[int, ...] = ()
    branches: int = 1
    guard: sp.Expr | None = None
    measure: sp.Expr | None = None
    tol: float = 0.0
    singular: Singular | None = None
    note: str = ""
    measure_sign: int = 0  # +1/-1 when the measure never changes sign on the arm (sums of squares), else 0
    elimination: Elimination | None = None  # method "elimination": the general 6R path

    @property
    def cos_name(self) -> str:
        return "c" + "".join(str(j) for j in self.joints)

    @property
    def sin_name(self) -> str:
        return "s" + "".join(str(j) for j in self.joints)

    @property
    def is_compound(self) -> bool:
        return len(self.joints) > 1

    def input(self, name: str) -> sp.Expr:
        return dict(self.inputs)[name]


# branch names: kind -> (letter, word) when its criterion is positive, then when it is negative
BRANCH_NAMES = {"shoulder": (("r", "right"), ("l", "left")), "elbow": (("u", "up"), ("d", "down")),
                "wrist": (("f", "flip"), ("n", "no-flip"))}


@dataclass(frozen=True)
class Role:
    """A named choice of roots.

    Attributes:
        kind: "shoulder", "elbow" or "wrist".
        joint: the joint (1-based) of the two-root step it names.
        axes: the joint axes the criterion uses: (1, 2) for the shoulder, (s, e) (shoulder and elbow axes)
            for the elbow, (m - 1, m, m + 1) for the wrist.
        point: the arm point W: ("meet", joints) the point nearest the axes of those joints, ("axis", j)
            a point of axis j, ("tool",) the tool origin; () for the wrist.
        rule: elbow only: "vertical" (up means along the base z axis) or "horizontal".
    """

    kind: str
    joint: int
    axes: tuple[int, ...]
    point: tuple = ()
    rule: str = ""

    @property
    def letters(self) -> tuple[str, str]:
        return BRANCH_NAMES[self.kind][0][0], BRANCH_NAMES[self.kind][1][0]

    @property
    def words(self) -> tuple[str, str]:
        return BRANCH_NAMES[self.kind][0][1], BRANCH_NAMES[self.kind][1][1]


@dataclass(frozen=True)
class BranchNames:
    """The named roles, and the joints of the other two-root steps (named by their root's sign)."""

    roles: tuple[Role, ...] = ()
    signed: tuple[int, ...] = ()

    @property
    def empty(self) -> bool:
        return not self.roles and not self.signed


@dataclass(frozen=True)
class Plan:
    """Everything the backends need to emit a solver for `robot`."""

    robot: Robot
    steps: tuple[Step, ...]
    max_solutions: int
    needs_check: bool
    check_tol: float
    length_scale: float
    fk: tuple[tuple[sp.Expr, ...], ...]  # 3x4 DH product in c<j>, s<j>, q<j> (prismatic) symbols
    constants: tuple[tuple[str, sp.Expr], ...] = ()
    offsets: tuple[sp.Expr, ...] = ()  # per joint: theta offset (revolute) or d offset (prismatic)
    wrist: str = ""  # description of a detected spherical wrist, "" if none
    derivation_seconds: float = 0.0
    sample_parameters: tuple[tuple[str, float], ...] = ()  # generic values for parameters without one
    task: Task = POSE_TASK  # what the solver reads of the target
    branches: BranchNames = BranchNames()  # the names of the solution branches (set by the pipeline)
    guard_rel: float = 0.0  # extra relative slack of the reach guards (a URDF arm's snapped model)
    free_note: str = ""  # how the free joints of a redundant arm were chosen ("" when the file names them)
    numeric: bool = False  # no closed form: steps is empty and solve() runs Newton-Raphson from several starts
    # an SRS arm's arm angle as a function of q (ikgen.swivel): (name, expression) in the DH product r11..pz
    # and c1..s3: h2, L2, the reference h (hx, hy, hz; gx, gy, gz where h2 < 1e-14 L2, bound to _swhx..) and
    # psi = atan2(num, den); () for other plans
    arm_angle: tuple[tuple[str, sp.Expr], ...] = ()

    @property
    def general(self) -> bool:
        """A plan of the general 6R path (a step is an elimination; free joints' steps come before it)."""
        return any(st.method == "elimination" for st in self.steps)
