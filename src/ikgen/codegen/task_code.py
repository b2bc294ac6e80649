"""The task's target in the generated solvers: reading it (from a 4x4 pose or a vector) and checking it.

Every task reads some entries of one 3x4 matrix in the arm's DH base frame (see ikgen/task.py): the
solver's target rows `_tgt`. This module prints, for the Python module (numpy, scalar and batch at
once) and for C, the code that fills them and the table of entries the FK check compares. The pose
task keeps the solvers' own inline code (T_dh = base^-1 T tool^-1, all 12 entries).
"""

from __future__ import annotations

import numpy as np

from ..plan import Plan
from ..task import Task


def _inv(M) -> np.ndarray:
    return np.linalg.inv(np.array(M, dtype=float)).round(15)


def _vec(values) -> str:
    return "(" + ", ".join(repr(float(v)) for v in values) + ")"


def _mat(M) -> str:
    return "(" + ", ".join(_vec(row) for row in M) + ")"


def entry_indices(task: Task) -> list[tuple[int, int]]:
    """The target entries the FK check compares, 0-based (row, col)."""
    return [(r - 1, c - 1) for r, c in task.entries]


def python_constants(plan: Plan) -> list[str]:
    """Module constants for the task: TASK, and the tables of the FK check."""
    task, robot = plan.task, plan.robot
    lines = [f"TASK = {task.kind!r}"]
    if task.kind == "pose":
        return lines
    lines.append(f"_TASK_ENTRIES = {tuple(entry_indices(task))!r}  # (row, col) of the target rows the task reads")
    if not task.matrix and robot.tool is not None:
        cols = [[float(robot.tool[i][k]) for i in range(3)] for k in range(4)]
        lines.append(f"_TASK_TOOL_COLS = {_mat(cols)}  # the tool frame's columns: the rows are A1..An tool")
    return lines


def python_target(plan: Plan, free_sig: str, free_kw: str) -> list[str]:
    """`def _task_target(T)`: the target rows (..., 3, 4) from poses (..., 4, 4) or vectors (..., K)."""
    task, robot = plan.task, plan.robot
    if task.kind == "pose":
        return []
    base = robot.base is not None
    binv = _inv(robot.base) if base else None
    shapes = {"rotation": "a (3, 3) or (4, 4) rotation", "position": "(x, y, z)" + (" or (x, y)" if task.plane_z is not None else ""),
              "position+direction": "(x, y, z, ux, uy, uz)", "planar": "(x, y, phi)"}[task.kind]
    L = [f"def _task_target(T{free_sig}):",
         f'    """The {task.kind} target in the DH base frame: rows (..., 3, 4) holding the entries the solver',
         f'    reads, from poses (..., 4, 4) or vectors {shapes}."""',
         "    A = np.asarray(T, dtype=float)",
         "    pose = A.ndim >= 2 and A.shape[-2:] " + ("in ((4, 4), (3, 3))" if task.kind == "rotation" else "== (4, 4)")]
    if task.kind == "rotation":
        L += ["    if not pose:",
              f'        raise ValueError(f"T must be {shapes}, not shape {{A.shape}}")',
              "    M = np.zeros(A.shape[:-2] + (3, 4))",
              "    R = A[..., :3, :3]"]
        if base:
            L.append(f"    R = np.asarray({_mat(binv[:3, :3])}) @ R")
        if robot.tool is not None:
            L.append(f"    R = R @ np.asarray({_mat(_inv(robot.tool)[:3, :3])})")
        L += ["    M[..., :, :3] = R"] + _nonfinite_lines("-2")
        return L
    size = task.vector_size
    L += ["    M = np.zeros(A.shape[:-2 if pose else -1] + (3, 4))"]
    vector_ok = [f"A.shape[-1:] == ({size},)"]
    if task.kind == "position" and task.plane_z is not None:
        vector_ok.append("A.shape[-1:] == (3,)")
    L += [f"    if not pose and not ({' or '.join(vector_ok)}):",
          f'        raise ValueError(f"T must be a (4, 4) pose or {shapes}, not shape {{A.shape}}")']
    if task.kind == "position":
        L.append("    p = A[..., :3, 3] if pose else A")
        if task.plane_z is not None:
            L += ["    if p.shape[-1] == 2:  # (x, y): the height of the arm's plane",
                  f"        p = np.concatenate([p, np.full(p.shape[:-1] + (1,), fk((0.0,) * N_JOINTS{free_kw})[2, 3])], axis=-1)"]
        cols = [("p", 3, True)]
    elif task.kind == "position+direction":
        L += ["    p = A[..., :3, 3] if pose else A[..., :3]",
              "    u = A[..., :3, 2] if pose else A[..., 3:6]",
              "    u = u / np.sqrt(np.sum(u * u, axis=-1, keepdims=True))  # a zero direction gives NaN: no solution"]
        cols = [("u", 2, False), ("p", 3, True)]
    else:  # planar: phi is the angle of the tool x axis about the base z axis
        L += ["    if pose:  # phi = math.atan2(r21, r11) for one pose, exactly as a caller would compute it",
              "        x, y = A[..., 0, 3], A[..., 1, 3]",
              "        phi = math.atan2(A[1, 0], A[0, 0]) if A.ndim == 2 else np.arctan2(A[..., 1, 0], A[..., 0, 0])",
              "    else:",
              "        x, y, phi = A[..., 0], A[..., 1], A[..., 2]",
              "    u = np.stack([np.cos(phi), np.sin(phi), np.zeros_like(phi)], axis=-1)",
              "    p = np.stack([x, y, np.zeros_like(x)], axis=-1)"]
        cols = [("u", 0, False), ("p", 3, True)]
    for var, col, point in cols:
        if base:
            expr = f"np.einsum('ij,...j->...i', np.asarray({_mat(binv[:3, :3])}), {var})"
            if point:
                expr += f" + np.asarray({_vec(binv[:3, 3])})"
        else:
            expr = var
        L.append(f"    M[..., :, {col}] = {expr}")
    return L + _nonfinite_lines("-2 if pose else -1")


def _nonfinite_lines(lead: str) -> list[str]:
    """A target with a NaN or infinity anywhere (also in entries the task does not read) has no solution."""
    return [f"    bad = ~np.isfinite(A).reshape(A.shape[:{lead}] + (-1,)).all(axis=-1)",
            "    if bad.any():",
            "        M[bad] = np.nan",
            "    return M"]


def python_as_pose(plan: Plan, free_sig: str, free_kw: str) -> list[str]:
    """`def _as_pose(T)`: one target in any form the task accepts, as a (4, 4) pose in the frame of T
    (the entries the task does not read are those of a plain frame)."""
    task = plan.task
    L = [f"def _as_pose(T{free_sig}):",
         '    """The target as a (4, 4) pose: a 4x4 as it is, a vector form of the task filled in."""',
         "    A = np.asarray(T, dtype=float)",
         "    if A.shape == (4, 4):",
         "        return A"]
    if task.kind == "pose":
        return L + ['    raise ValueError(f"T must be a (4, 4) pose, not an array of shape {A.shape}")']
    L.append("    P = np.eye(4)")
    if task.kind == "rotation":
        L += ["    if A.shape != (3, 3):",
              '        raise ValueError(f"T must be a (3, 3) rotation or a (4, 4) pose, not shape {A.shape}")',
              "    P[:3, :3] = A"]
    elif task.kind == "planar":
        L += ["    if A.shape != (3,):",
              '        raise ValueError(f"T must be (x, y, phi) or a (4, 4) pose, not shape {A.shape}")',
              "    c, s = math.cos(A[2]), math.sin(A[2])",
              "    P[:2, :2] = ((c, -s), (s, c))",
              "    P[:2, 3] = A[:2]"]
    else:
        size = task.vector_size
        ok = f"A.shape == ({size},)" + (" or A.shape == (3,)" if size == 2 else "")
        L += [f"    if not ({ok}):",
              f'        raise ValueError(f"T must be a vector of {size} values or a (4, 4) pose, not shape {{A.shape}}")',
              "    P[:3, 3] = A[:3] if A.shape[0] >= 3 else (A[0], A[1], fk((0.0,) * N_JOINTS" + free_kw + ")[2, 3])"]
        if task.kind == "position+direction":
            L += ["    u = A[3:6] / math.sqrt(float(A[3:6] @ A[3:6]))  # the tool z axis; a plain frame around it",
                  "    x = np.cross((0.0, 1.0, 0.0) if abs(u[0]) > 0.9 else (1.0, 0.0, 0.0), u)",
                  "    x /= math.sqrt(float(x @ x))",
                  "    P[:3, 0], P[:3, 1], P[:3, 2] = x, np.cross(u, x), u"]
    L.append("    return P")
    return L


def c_target(plan: Plan, name: str, src: str) -> list[str]:
    """C statements filling `_tgt[12]` (row-major 3x4 rows) from the 4x4 pose `src` for a non-pose task."""
    task, robot = plan.task, plan.robot
    binv = _inv(robot.base) if robot.base is not None else np.eye(4)

    def rot(var: str, k: int) -> str:
        return " + ".join(f"{float(binv[k, j])!r} * {var}[{j}]" for j in range(3) if binv[k, j] != 0.0) or "0.0"

    L = ["for (_i = 0; _i < 16; ++_i) {  /* a NaN or infinity anywhere in T: no solution */",
         f"    if (!({src}[_i] - {src}[_i] == 0.0)) return 0;",
         "}",
         "for (_i = 0; _i < 12; ++_i) _tgt[_i] = 0.0;"]
    if task.kind == "rotation":
        tinv = _inv(robot.tool) if robot.tool is not None else np.eye(4)
        L.append("{")
        L.append("    double _r[9], _m[9];")
        L.append("    int _a, _b;")
        L.append(f"    for (_a = 0; _a < 3; ++_a) for (_b = 0; _b < 3; ++_b) _r[3 * _a + _b] = {src}[4 * _a + _b];")
        L.append(f"    static const double _bi[9] = {{{', '.join(repr(float(v)) for v in binv[:3, :3].ravel())}}};")
        L.append(f"    static const double _ti[9] = {{{', '.join(repr(float(v)) for v in tinv[:3, :3].ravel())}}};")
        L.append("    for (_a = 0; _a < 3; ++_a) for (_b = 0; _b < 3; ++_b)")
        L.append("        _m[3 * _a + _b] = _bi[3 * _a] * _r[_b] + _bi[3 * _a + 1] * _r[3 + _b] + _bi[3 * _a + 2] * _r[6 + _b];")
        L.append("    for (_a = 0; _a < 3; ++_a) for (_b = 0; _b < 3; ++_b)")
        L.append("        _tgt[4 * _a + _b] = _m[3 * _a] * _ti[_b] + _m[3 * _a + 1] * _ti[3 + _b] + _m[3 * _a + 2] * _ti[6 + _b];")
        L.append("}")
        return L
    L.append("{")
    L.append(f"    const double _p[3] = {{{src}[3], {src}[7], {src}[11]}};")
    cols = [("_p", 3, True)]
    if task.kind == "position+direction":
        L.append(f"    const double _n = sqrt({src}[2] * {src}[2] + {src}[6] * {src}[6] + {src}[10] * {src}[10]);")
        L.append(f"    const double _u[3] = {{{src}[2] / _n, {src}[6] / _n, {src}[10] / _n}};  /* 0 / 0: NaN, no solution */")
        cols = [("_u", 2, False), ("_p", 3, True)]
    elif task.kind == "planar":
        L.append(f"    const double _phi = atan2({src}[4], {src}[0]);")
        L.append("    const double _u[3] = {cos(_phi), sin(_phi), 0.0};")
        cols = [("_u", 0, False), ("_p", 3, True)]
    for var, col, point in cols:
        for k in range(3):
            expr = rot(var, k)
            if point and binv[k, 3] != 0.0:
                expr += f" + {float(binv[k, 3])!r}"
            L.append(f"    _tgt[{4 * k + col}] = {expr};")
    L.append("}")
    return L


# ------------------------------------------------------------------------------------------ JavaScript
def _js_vec(values) -> str:
    from .printing import js_float

    return "[" + ", ".join(js_float(v) for v in values) + "]"


def _js_mat(M) -> str:
    return "[" + ", ".join(_js_vec(row) for row in M) + "]"


def js_constants(plan: Plan) -> list[str]:
    """Module constants of the task in the JavaScript module (as `python_constants`)."""
    task, robot = plan.task, plan.robot
    lines = [f'const TASK = "{task.kind}";']
    if task.kind == "pose":
        return lines
    entries = ", ".join(f"[{i}, {k}]" for i, k in entry_indices(task))
    lines.append(f"const _TASK_ENTRIES = [{entries}];  // [row, col] of the target rows the task reads")
    if not task.matrix and robot.tool is not None:
        cols = [[float(robot.tool[i][k]) for i in range(3)] for k in range(4)]
        lines.append(f"const _TASK_TOOL_COLS = {_js_mat(cols)};  // the tool frame's columns: the rows are A1..An tool")
    return lines


def js_target(plan: Plan, free_sig: str) -> list[str]:
    """`function _task_target(T)`: the target rows (3x4) of one pose or vector, as `python_target`
    computes them for one target (the same operations in the same order)."""
    from .printing import js_float

    task, robot = plan.task, plan.robot
    if task.kind == "pose":
        return []
    base = robot.base is not None
    binv = _inv(robot.base) if base else None
    shapes = {"rotation": "a 3x3 or 4x4 rotation", "position": "[x, y, z]" + (" or [x, y]" if task.plane_z is not None else ""),
              "position+direction": "[x, y, z, ux, uy, uz]", "planar": "[x, y, phi]"}[task.kind]
    L = [f"function _task_target(T{free_sig}) {{",
         f"    // the {task.kind} target in the DH base frame: rows (3x4) holding the entries the solver reads",
         "    const A = _read(T);",
         "    const M = [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]];"]
    if task.kind == "rotation":
        L += ["    if (A.m === null || !((A.rows === 3 && A.cols === 3) || (A.rows === 4 && A.cols === 4))) {",
              f'        throw new TypeError("T must be {shapes}, not " + _shape(A));',
              "    }",
              "    let R = [A.m[0].slice(0, 3), A.m[1].slice(0, 3), A.m[2].slice(0, 3)];"]
        if base:
            L.append(f"    R = _mul3({_js_mat(binv[:3, :3])}, R);")
        if robot.tool is not None:
            L.append(f"    R = _mul3(R, {_js_mat(_inv(robot.tool)[:3, :3])});")
        L += ["    for (let i = 0; i < 3; ++i) for (let k = 0; k < 3; ++k) M[i][k] = R[i][k];"]
    else:
        size = task.vector_size
        ok = [f"A.v.length === {size}"] + (["A.v.length === 3"] if task.kind == "position" and task.plane_z is not None else [])
        L += ["    const pose = A.m !== null && A.rows === 4 && A.cols === 4;",
              f"    if (!pose && !(A.m === null && ({' || '.join(ok)}))) {{",
              f'        throw new TypeError("T must be a 4x4 pose or {shapes}, not " + _shape(A));',
              "    }"]
        if task.kind == "position":
            L.append("    let p = pose ? [A.m[0][3], A.m[1][3], A.m[2][3]] : A.v;")
            if task.plane_z is not None:
                L += ["    if (p.length === 2) p = [p[0], p[1], _fk(_zeros()" + free_sig + ")[2][3]];  // the height of the arm's plane"]
            cols = [("p", 3, True)]
        elif task.kind == "position+direction":
            L += ["    const p = pose ? [A.m[0][3], A.m[1][3], A.m[2][3]] : A.v.slice(0, 3);",
                  "    let u = pose ? [A.m[0][2], A.m[1][2], A.m[2][2]] : A.v.slice(3, 6);",
                  "    const nu = Math.sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);  // zero: NaN, no solution",
                  "    u = [u[0] / nu, u[1] / nu, u[2] / nu];"]
            cols = [("u", 2, False), ("p", 3, True)]
        else:  # planar: phi is the angle of the tool x axis about the base z axis
            L += ["    const x = pose ? A.m[0][3] : A.v[0], y = pose ? A.m[1][3] : A.v[1];",
                  "    const phi = pose ? Math.atan2(A.m[1][0], A.m[0][0]) : A.v[2];",
                  "    const u = [Math.cos(phi), Math.sin(phi), 0];",
                  "    const p = [x, y, 0];"]
            cols = [("u", 0, False), ("p", 3, True)]
        for var, col, point in cols:
            for k in range(3):
                if base:
                    b = [js_float(v) for v in binv[k]]
                    expr = f"({b[0]} * {var}[0] + {b[1]} * {var}[1] + {b[2]} * {var}[2])"
                    if point:
                        expr += f" + {b[3]}"
                else:
                    expr = f"{var}[{k}]"
                L.append(f"    M[{k}][{col}] = {expr};")
    L += ["    if (!A.finite) {  // a NaN or infinity anywhere (also in entries the task does not read): no solution",
          "        for (let i = 0; i < 3; ++i) for (let k = 0; k < 4; ++k) M[i][k] = NaN;",
          "    }",
          "    return M;",
          "}"]
    return L


def js_as_pose(plan: Plan, free_sig: str) -> list[str]:
    """`function _as_pose(T)`: one target in any form the task accepts, as a 4x4 pose (nested rows),
    as `python_as_pose` builds it."""
    task = plan.task
    L = [f"function _as_pose(T{free_sig}) {{",
         "    // the target as a 4x4 pose: a 4x4 as it is, a vector form of the task filled in",
         "    const A = _read(T);",
         "    if (A.m !== null && A.rows === 4 && A.cols === 4) return A.m;"]
    if task.kind == "pose":
        return L + ['    throw new TypeError("T must be a 4x4 pose, not " + _shape(A));', "}"]
    L.append("    const P = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]];")
    if task.kind == "rotation":
        L += ["    if (A.m === null || A.rows !== 3 || A.cols !== 3) {",
              '        throw new TypeError("T must be a 3x3 rotation or a 4x4 pose, not " + _shape(A));',
              "    }",
              "    for (let i = 0; i < 3; ++i) for (let k = 0; k < 3; ++k) P[i][k] = A.m[i][k];"]
    elif task.kind == "planar":
        L += ["    if (A.m !== null || A.v.length !== 3) {",
              '        throw new TypeError("T must be [x, y, phi] or a 4x4 pose, not " + _shape(A));',
              "    }",
              "    const c = Math.cos(A.v[2]), s = Math.sin(A.v[2]);",
              "    P[0][0] = c; P[0][1] = -s; P[1][0] = s; P[1][1] = c;",
              "    P[0][3] = A.v[0]; P[1][3] = A.v[1];"]
    else:
        size = task.vector_size
        ok = f"A.v.length === {size}" + (" || A.v.length === 3" if size == 2 else "")
        L += [f"    if (A.m !== null || !({ok})) {{",
              f'        throw new TypeError("T must be a vector of {size} values or a 4x4 pose, not " + _shape(A));',
              "    }",
              "    P[0][3] = A.v[0]; P[1][3] = A.v[1];",
              f"    P[2][3] = A.v.length >= 3 ? A.v[2] : _fk(_zeros(){free_sig})[2][3];"]
        if task.kind == "position+direction":
            L += ["    const n = Math.sqrt(A.v[3] * A.v[3] + A.v[4] * A.v[4] + A.v[5] * A.v[5]);",
                  "    const u = [A.v[3] / n, A.v[4] / n, A.v[5] / n];  // the tool z axis; a plain frame around it",
                  "    let x = _cross(Math.abs(u[0]) > 0.9 ? [0, 1, 0] : [1, 0, 0], u);",
                  "    const nx = Math.sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);",
                  "    x = [x[0] / nx, x[1] / nx, x[2] / nx];",
                  "    const y = _cross(u, x);",
                  "    for (let i = 0; i < 3; ++i) { P[i][0] = x[i]; P[i][1] = y[i]; P[i][2] = u[i]; }"]
    L += ["    return P;", "}"]
    return L
