"""Fuzz ikgen with random DH tables: derive, then check the generated Python and C independently.

    python benchmarks/fuzz_dh.py gen  --seed 1 --out /tmp/fuzz/tables        # write YAML + JSON spec per table
    python benchmarks/fuzz_dh.py run  /tmp/fuzz/tables --work /tmp/fuzz/work --jobs 2
    python benchmarks/fuzz_dh.py neg  --out /tmp/fuzz/neg                     # malformed files: one-line errors
    python benchmarks/fuzz_dh.py report /tmp/fuzz/work/results.jsonl

Every table is written twice: as ikgen's YAML and as a JSON spec holding the same numbers, from which this
script computes its own FK with numpy (independent of ikgen's parser and kinematics). Deterministic for a seed.

The check (per table, in a subprocess): ~N random configurations within the limits and ~N structured ones
(joints at multiples of pi/2 within the limits, and singular ones found by bisection of the task Jacobian's
determinant along one joint); for each, the target is the FK of the configuration, and the generated Python
(`solve_ex(limits=True)`) and C (`ikgen.load`) solutions are compared with it:

- wrong: a solution whose FK misses the target by more than 1e-9 relative (lengths divided by the arm length);
- missed: the generating configuration not within 1e-5 rad (1e-5 relative for prismatic) of any solution,
  modulo 2 pi, unless a solution with a non-empty free family agrees with it outside the family;
- c_py: the C and the Python solution sets differ (beyond 1e-6);
- dup: two solutions of one pose within 1e-6 of each other; over_max: more solutions than the theoretical bound.
"""
from __future__ import annotations

import argparse
import fcntl
import importlib.util
import json
import math
import os
import re
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

PI = math.pi
HALF = PI / 2
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


# ---------------------------------------------------------------------------------------------------
# Independent kinematics (numpy, from the JSON spec's numbers)

def _rz(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _rx(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _tz(d):
    T = np.eye(4)
    T[2, 3] = d
    return T


def _tx(a):
    T = np.eye(4)
    T[0, 3] = a
    return T


def frames(spec, q):
    """[F_0 .. F_n] (F_0 = base), and the tool pose, of configuration q."""
    F = [np.array(spec["base"], float)]
    for j, qi in zip(spec["joints"], q):
        th = j["theta"] + (qi if j["type"] == "revolute" else 0.0)
        d = j["d"] + (qi if j["type"] == "prismatic" else 0.0)
        if spec["convention"] == "standard":
            A = _rz(th) @ _tz(d) @ _tx(j["a"]) @ _rx(j["alpha"])
        else:
            A = _rx(j["alpha"]) @ _tx(j["a"]) @ _rz(th) @ _tz(d)
        F.append(F[-1] @ A)
    return F, F[-1] @ np.array(spec["tool"], float)


def fk(spec, q):
    return frames(spec, q)[1]


def axes(spec, q):
    """(points, directions) of the joint axes at q."""
    F, T = frames(spec, q)
    pts, dirs = [], []
    for i in range(len(spec["joints"])):
        if spec["convention"] == "standard":
            G = F[i]
        else:  # the axis of joint i is z_i, through the origin of frame i (before theta/d move along it)
            G = F[i + 1]
        pts.append(G[:3, 3].copy())
        dirs.append(G[:3, 2].copy())
    return pts, dirs, T


def task_jacobian(spec, q):
    pts, dirs, T = axes(spec, q)
    p = T[:3, 3]
    cols = []
    for j, o, z in zip(spec["joints"], pts, dirs):
        if j["type"] == "revolute":
            cols.append(np.concatenate([np.cross(z, p - o), z]))
        else:
            cols.append(np.concatenate([z, np.zeros(3)]))
    J = np.array(cols).T
    task = spec["task"]
    if task == "pose":
        return J
    if task == "position":
        return J[:3]
    if task == "rotation":
        return J[3:]
    if task == "planar":
        return J[[0, 1, 5]]
    if task == "position+direction":
        u = T[:3, 2]
        e1 = np.cross(u, [1.0, 0, 0]) if abs(u[0]) < 0.9 else np.cross(u, [0, 1.0, 0])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(u, e1)
        du = np.cross(J[3:].T, u).T  # (3, n): du/dq = w x u
        return np.vstack([J[:3], e1 @ du, e2 @ du])
    raise ValueError(task)


def task_error(spec, T, target):
    """Relative task error of pose T against target (lengths over the arm length)."""
    L = spec["length"]
    dp = np.abs(T[:3, 3] - target[:3, 3]).max() / L
    dR = np.abs(T[:3, :3] - target[:3, :3]).max()
    task = spec["task"]
    if task == "pose":
        return max(dp, dR)
    if task == "position":
        return dp
    if task == "rotation":
        return dR
    if task == "position+direction":
        return max(dp, np.abs(T[:3, 2] - target[:3, 2]).max())
    if task == "planar":
        dphi = abs((math.atan2(T[1, 0], T[0, 0]) - math.atan2(target[1, 0], target[0, 0]) + PI) % (2 * PI) - PI)
        return max(np.abs(T[:2, 3] - target[:2, 3]).max() / L, dphi)
    raise ValueError(task)


def joint_distance(spec, q1, q2):
    d = np.asarray(q1, float) - np.asarray(q2, float)
    for i, j in enumerate(spec["joints"]):
        if j["type"] == "revolute":
            d[i] = (d[i] + PI) % (2 * PI) - PI
        else:
            d[i] /= spec["length"]
    return np.abs(d)


# ---------------------------------------------------------------------------------------------------
# Random tables

def _fmt(x):
    if isinstance(x, str):
        return x
    return repr(float(x))


def _angle_value(x):
    if isinstance(x, str):
        table = {"0": 0.0, "pi": PI, "-pi": -PI, "pi/2": HALF, "-pi/2": -HALF, "pi/3": PI / 3, "-pi/3": -PI / 3,
                 "pi/4": PI / 4, "-pi/4": -PI / 4, "pi/6": PI / 6, "-pi/6": -PI / 6, "2*pi/3": 2 * PI / 3}
        return table[x]
    return float(x)


class Gen:
    def __init__(self, seed):
        self.rng = np.random.default_rng(seed)
        self.tables = []

    def length(self, lo=0.05, hi=0.6, zero=0.3):
        r = self.rng
        if r.random() < zero:
            return 0.0
        return float(np.round(r.choice([-1, 1]) * r.uniform(lo, hi), 4))

    def pos_length(self, lo=0.1, hi=0.6):
        return float(np.round(self.rng.uniform(lo, hi), 4))

    def twist(self, p_random=0.25, allow_zero=True):
        r = self.rng
        u = r.random()
        if u < p_random:
            return float(np.round(r.choice([-1, 1]) * r.uniform(0.2, 2.9), 4))
        choices = ["pi/2", "-pi/2"] + (["0"] if allow_zero else [])
        return str(r.choice(choices))

    def wrist_twist(self, p_random=0.15):
        r = self.rng
        if r.random() < p_random:
            return float(np.round(r.choice([-1, 1]) * r.uniform(0.5, 2.6), 4))
        return str(r.choice(["pi/2", "-pi/2"]))

    def add(self, family, name, convention, joints, task="pose", base=None, tool=None, free=None, note="",
            extra_yaml="", angle_unit="rad", scale=1.0, max_solutions=None):
        """joints: list of dicts (type, a, alpha, d, theta, limits) with alpha/theta as str or float [rad]."""
        spec_joints = []
        for j in joints:
            lim = j.get("limits")
            spec_joints.append({
                "type": j.get("type", "revolute"), "a": float(j["a"]) * scale,
                "alpha": _angle_value(j["alpha"]), "d": float(j["d"]) * scale,
                "theta": _angle_value(j.get("theta", 0)),
                "limits": None if lim is None else [
                    _angle_value(v) * (scale if j.get("type") == "prismatic" else 1.0) for v in lim]})
        base = np.eye(4) if base is None else np.asarray(base, float)
        tool = np.eye(4) if tool is None else np.asarray(tool, float)
        length = sum(abs(j["a"]) + abs(j["d"]) + (max(abs(v) for v in j["limits"]) if j["type"] == "prismatic"
                     and j["limits"] else 0.0) for j in spec_joints) + np.linalg.norm(tool[:3, 3])
        spec = {"family": family, "name": name, "convention": convention, "task": task, "joints": spec_joints,
                "base": base.tolist(), "tool": tool.tolist(), "free": free, "note": note,
                "length": float(max(length, 1e-300)), "max_solutions": max_solutions}
        lines = [f"# fuzz_dh.py family {family}: {note}", f"name: {name}", f"convention: {convention}"]
        if angle_unit != "rad":
            lines.append(f"angle_unit: {angle_unit}")
        lines.append("joints:")
        for j in joints:
            fields = []
            typ = j.get("type", "revolute")
            fields.append(f"type: {typ}")

            def ang(v):
                if angle_unit == "deg":
                    return repr(float(np.degrees(_angle_value(v))))
                return _fmt(v)
            fields.append(f"a: {_fmt(float(j['a']) * scale)}")
            fields.append(f"alpha: {ang(j['alpha'])}")
            fields.append(f"d: {_fmt(float(j['d']) * scale)}")
            fields.append(f"theta: {ang(j.get('theta', 0))}")
            if j.get("limits") is not None:
                if typ == "prismatic":
                    lim = [_fmt(float(v) * scale) for v in j["limits"]]
                else:
                    lim = [ang(v) for v in j["limits"]]
                fields.append(f"limits: [{lim[0]}, {lim[1]}]")
            lines.append("  - {" + ", ".join(fields) + "}")
        lines.append(f"task: {task}")
        if not np.allclose(base, np.eye(4)):
            lines.append("base: " + json.dumps(base.tolist()))
        if not np.allclose(tool, np.eye(4)):
            lines.append("tool: " + json.dumps(tool.tolist()))
        if free:
            lines.append(f"free: {json.dumps(free)}")
        lines.append(extra_yaml) if extra_yaml else None
        self.tables.append((name, "\n".join(lines) + "\n", spec))

    def rigid(self, t_scale=0.2, rot=True):
        r = self.rng
        T = np.eye(4)
        if rot:
            A = r.normal(size=(3, 3))
            Q, R = np.linalg.qr(A)
            Q = Q @ np.diag(np.sign(np.diag(R)))
            if np.linalg.det(Q) < 0:
                Q[:, 0] *= -1
            T[:3, :3] = Q
        T[:3, 3] = np.round(r.uniform(-t_scale, t_scale, 3), 4)
        return np.round(T, 15)

    # --- families -----------------------------------------------------------------------------------

    def pieper(self, k, convention):
        r = self.rng
        name = f"a_pieper_{convention[:3]}_{k:02d}"
        if convention == "standard":
            rows = []
            for i in range(3):
                rows.append({"a": self.length(zero=0.4), "alpha": self.twist(0.2), "d": self.length(zero=0.5),
                             "theta": 0})
            rows[2]["alpha"] = self.wrist_twist(0.2)  # axis 4 must not be parallel to axis 3 in general
            d4 = self.pos_length(0.2, 0.6) * r.choice([-1, 1])
            w1, w2 = self.wrist_twist(), self.wrist_twist()
            rows += [{"a": 0, "alpha": w1, "d": d4, "theta": 0}, {"a": 0, "alpha": w2, "d": 0, "theta": 0},
                     {"a": 0, "alpha": "0", "d": self.length(0.05, 0.2, 0.2), "theta": 0}]
        else:
            rows = [{"a": 0, "alpha": "0", "d": self.length(zero=0.5), "theta": 0}]
            for i in range(2):
                rows.append({"a": self.length(zero=0.4), "alpha": self.twist(0.2), "d": self.length(zero=0.5),
                             "theta": 0})
            rows.append({"a": self.length(zero=0.4), "alpha": self.wrist_twist(0.2),
                         "d": self.pos_length(0.2, 0.6) * r.choice([-1, 1]), "theta": 0})
            rows += [{"a": 0, "alpha": self.wrist_twist(), "d": 0, "theta": 0},
                     {"a": 0, "alpha": self.wrist_twist(), "d": self.length(0.0, 0.1, 0.7), "theta": 0}]
        tool = self.rigid(0.1) if r.random() < 0.3 else None
        self.add("a", name, convention, rows, tool=tool, note="Pieper 6R with a spherical wrist", max_solutions=8)

    def ur_like(self, k, convention):
        r = self.rng
        name = f"b_ur_{convention[:3]}_{k:02d}"
        s = lambda: str(r.choice(["pi/2", "-pi/2"]))  # noqa: E731
        if convention == "standard":
            rows = [{"a": self.length(0.05, 0.2, 0.6), "alpha": s(), "d": self.pos_length(0.05, 0.3), "theta": 0},
                    {"a": self.length(0.2, 0.6, 0), "alpha": "0", "d": self.length(0.05, 0.2, 0.6), "theta": 0},
                    {"a": self.length(0.2, 0.6, 0), "alpha": "0", "d": self.length(0.05, 0.2, 0.6), "theta": 0},
                    {"a": 0, "alpha": s(), "d": self.length(0.05, 0.2, 0.1), "theta": 0},
                    {"a": 0, "alpha": s(), "d": self.length(0.05, 0.2, 0.1), "theta": 0},
                    {"a": 0, "alpha": "0", "d": self.length(0.05, 0.2, 0.2), "theta": 0}]
        else:
            rows = [{"a": 0, "alpha": "0", "d": self.pos_length(0.05, 0.3), "theta": 0},
                    {"a": self.length(0.05, 0.2, 0.6), "alpha": s(), "d": self.length(0.05, 0.2, 0.6), "theta": 0},
                    {"a": self.length(0.2, 0.6, 0), "alpha": "0", "d": self.length(0.05, 0.2, 0.6), "theta": 0},
                    {"a": self.length(0.2, 0.6, 0), "alpha": "0", "d": self.length(0.05, 0.2, 0.3), "theta": 0},
                    {"a": 0, "alpha": s(), "d": self.length(0.05, 0.2, 0.1), "theta": 0},
                    {"a": 0, "alpha": s(), "d": self.length(0.05, 0.2, 0.1), "theta": 0}]
        self.add("b", name, convention, rows, note="UR-like: axes 2, 3, 4 parallel", max_solutions=8)

    def prismatic(self, k):
        r = self.rng
        kind = ["stanford", "rrp3", "scara4", "scara3", "cyl6", "rpr_wrist", "prr3", "gantry_rrr"][k % 8]
        name = f"c_{kind}_{k:02d}"
        pl = lambda lo=0.1, hi=0.8: [float(np.round(r.uniform(-0.2, lo), 3)), float(np.round(r.uniform(0.4, hi + 0.4), 3))]  # noqa
        if kind == "stanford":
            rows = [{"a": 0, "alpha": "-pi/2", "d": self.length(0.1, 0.4, 0.5), "theta": 0},
                    {"a": self.length(0.0, 0.1, 0.7), "alpha": "pi/2", "d": self.length(0.1, 0.3, 0.3), "theta": 0},
                    {"type": "prismatic", "a": 0, "alpha": "0", "d": 0, "theta": 0, "limits": [0.1, 1.0]},
                    {"a": 0, "alpha": "-pi/2", "d": 0, "theta": 0}, {"a": 0, "alpha": "pi/2", "d": 0, "theta": 0},
                    {"a": 0, "alpha": "0", "d": self.pos_length(0.05, 0.3), "theta": 0}]
            self.add("c", name, "standard", rows, note="Stanford-like RRP + spherical wrist", max_solutions=8)
        elif kind == "rrp3":
            rows = [{"a": self.length(0, 0.2, 0.5), "alpha": self.twist(0.3, False), "d": self.length(0.1, 0.4),
                     "theta": 0},
                    {"a": self.length(0, 0.2, 0.5), "alpha": self.twist(0.3, False), "d": self.length(0.0, 0.3),
                     "theta": 0},
                    {"type": "prismatic", "a": 0, "alpha": "0", "d": 0, "theta": 0, "limits": [0.05, 1.0]}]
            self.add("c", name, "standard", rows, task="position", note="spatial RRP, position", max_solutions=4)
        elif kind == "scara4":
            rows = [{"a": self.pos_length(0.2, 0.5), "alpha": "0", "d": self.length(0.1, 0.4), "theta": 0},
                    {"a": self.pos_length(0.2, 0.5), "alpha": str(r.choice(["pi", "0"])), "d": 0, "theta": 0},
                    {"type": "prismatic", "a": 0, "alpha": "0", "d": 0, "theta": 0, "limits": [0.0, 0.4]},
                    {"a": 0, "alpha": "0", "d": self.length(0.05, 0.2, 0.3), "theta": 0}]
            self.add("c", name, "standard", rows, task="pose", note="SCARA RRPR, pose (4 DOF)", max_solutions=2)
        elif kind == "scara3":
            rows = [{"a": self.pos_length(0.2, 0.5), "alpha": "0", "d": self.length(0.1, 0.4), "theta": 0},
                    {"a": self.pos_length(0.2, 0.5), "alpha": str(r.choice(["pi", "0"])), "d": 0, "theta": 0},
                    {"type": "prismatic", "a": 0, "alpha": "0", "d": 0, "theta": 0, "limits": [0.0, 0.4]}]
            self.add("c", name, "standard", rows, task="position", note="SCARA RRP, position", max_solutions=2)
        elif kind == "cyl6":
            rows = [{"a": 0, "alpha": "0", "d": self.length(0.1, 0.3, 0.3), "theta": 0},
                    {"type": "prismatic", "a": 0, "alpha": "-pi/2", "d": 0, "theta": 0, "limits": [0.1, 0.9]},
                    {"type": "prismatic", "a": 0, "alpha": "0", "d": 0, "theta": 0, "limits": [0.1, 0.9]},
                    {"a": 0, "alpha": "-pi/2", "d": 0, "theta": 0}, {"a": 0, "alpha": "pi/2", "d": 0, "theta": 0},
                    {"a": 0, "alpha": "0", "d": self.pos_length(0.05, 0.2), "theta": 0}]
            self.add("c", name, "standard", rows, note="cylindrical RPP + spherical wrist", max_solutions=4)
        elif kind == "rpr_wrist":
            rows = [{"a": self.length(0, 0.2, 0.5), "alpha": "pi/2", "d": self.length(0.1, 0.3), "theta": 0},
                    {"type": "prismatic", "a": 0, "alpha": "-pi/2", "d": 0, "theta": "pi/2", "limits": [0.1, 0.9]},
                    {"a": self.length(0.1, 0.3, 0.3), "alpha": "pi/2", "d": self.length(0, 0.2, 0.5), "theta": 0},
                    {"a": 0, "alpha": "-pi/2", "d": self.pos_length(0.2, 0.4), "theta": 0},
                    {"a": 0, "alpha": "pi/2", "d": 0, "theta": 0},
                    {"a": 0, "alpha": "0", "d": self.pos_length(0.05, 0.2), "theta": 0}]
            self.add("c", name, "standard", rows, note="RPR + spherical wrist", max_solutions=8)
        elif kind == "prr3":
            rows = [{"type": "prismatic", "a": self.length(0, 0.2, 0.5), "alpha": str(r.choice(["pi/2", "-pi/2"])),
                     "d": 0, "theta": 0, "limits": [0.0, 1.0]},
                    {"a": self.pos_length(0.2, 0.5), "alpha": self.twist(0.2), "d": self.length(0, 0.2, 0.5), "theta": 0},
                    {"a": self.pos_length(0.2, 0.5), "alpha": "0", "d": 0, "theta": 0}]
            self.add("c", name, "modified" if r.random() < 0.5 else "standard", rows, task="position",
                     note="PRR, position", max_solutions=4)
        else:  # two prismatic + RRRR? keep 6: P P R + wrist (gantry-ish)
            rows = [{"type": "prismatic", "a": 0, "alpha": "-pi/2", "d": 0, "theta": 0, "limits": [0.0, 1.0]},
                    {"type": "prismatic", "a": 0, "alpha": "-pi/2", "d": 0, "theta": "-pi/2", "limits": [0.0, 1.0]},
                    {"a": self.length(0.1, 0.3, 0.3), "alpha": "pi/2", "d": self.length(0.1, 0.3), "theta": 0},
                    {"a": 0, "alpha": "-pi/2", "d": self.pos_length(0.2, 0.4), "theta": 0},
                    {"a": 0, "alpha": "pi/2", "d": 0, "theta": 0},
                    {"a": 0, "alpha": "0", "d": self.pos_length(0.05, 0.2), "theta": 0}]
            self.add("c", name, "standard", rows, note="PPR + spherical wrist", max_solutions=4)

    def general6r(self, k, convention):
        r = self.rng
        name = f"d_gen6r_{convention[:3]}_{k:02d}"
        rows = [{"a": float(np.round(r.uniform(-0.5, 0.5), 4)), "alpha": float(np.round(r.uniform(-3, 3), 4)),
                 "d": float(np.round(r.uniform(-0.5, 0.5), 4)), "theta": 0} for _ in range(6)]
        if convention == "modified":
            rows[0]["alpha"], rows[0]["a"] = "0", 0.0
        self.add("d", name, convention, rows, note="general 6R, random twists", max_solutions=16)

    def small_dof(self, k):
        r = self.rng
        kind = ["pos3r", "pos3r_rand", "planar3", "planar2", "rot3", "rot3_rand", "dir5", "dir5_rand", "pos3r_elbow",
                "planar3_mod"][k % 10]
        name = f"e_{kind}_{k:02d}"
        if kind == "pos3r":
            rows = [{"a": self.length(0, 0.2, 0.5), "alpha": str(r.choice(["pi/2", "-pi/2"])), "d": self.length(0.1, 0.4),
                     "theta": 0},
                    {"a": self.pos_length(0.2, 0.5), "alpha": "0", "d": self.length(0, 0.2, 0.5), "theta": 0},
                    {"a": self.pos_length(0.2, 0.5), "alpha": "0", "d": 0, "theta": 0}]
            self.add("e", name, "standard", rows, task="position", note="elbow 3R, position", max_solutions=4)
        elif kind in ("pos3r_rand", "pos3r_elbow"):
            rows = [{"a": self.length(0.1, 0.4, 0.2), "alpha": self.twist(0.6, False), "d": self.length(0.1, 0.4),
                     "theta": 0} for _ in range(3)]
            if kind == "pos3r_elbow":
                rows[1]["alpha"] = "0"
            self.add("e", name, "standard", rows, task="position", note="spatial 3R with random twists, position",
                     max_solutions=4)
        elif kind in ("planar3", "planar3_mod"):
            conv = "modified" if kind == "planar3_mod" else "standard"
            rows = [{"a": self.pos_length(0.2, 0.5), "alpha": "0", "d": self.length(0, 0.2, 0.5), "theta": 0}
                    for _ in range(3)]
            if conv == "modified":
                rows[0]["a"] = 0.0
            self.add("e", name, conv, rows, task="planar", note="planar 3R, planar task", max_solutions=2)
        elif kind == "planar2":
            rows = [{"a": self.pos_length(0.2, 0.5), "alpha": "0", "d": 0, "theta": 0} for _ in range(2)]
            self.add("e", name, "standard", rows, task="position", note="planar 2R, position", max_solutions=2)
        elif kind in ("rot3", "rot3_rand"):
            if kind == "rot3":
                rows = [{"a": 0, "alpha": str(r.choice(["pi/2", "-pi/2"])), "d": self.length(0, 0.3, 0.5), "theta": 0},
                        {"a": 0, "alpha": str(r.choice(["pi/2", "-pi/2"])), "d": 0, "theta": 0},
                        {"a": 0, "alpha": "0", "d": self.length(0, 0.3, 0.5), "theta": 0}]
            else:
                rows = [{"a": self.length(0, 0.3, 0.3), "alpha": self.wrist_twist(0.9), "d": self.length(0, 0.3, 0.3),
                         "theta": 0} for _ in range(3)]
            self.add("e", name, "standard", rows, task="rotation", note="3R wrist, rotation", max_solutions=2)
        else:  # 5-DOF position+direction
            rows = [{"a": 0, "alpha": "pi/2", "d": self.length(0.1, 0.4, 0.3), "theta": 0},
                    {"a": self.pos_length(0.2, 0.5), "alpha": "0", "d": self.length(0, 0.2, 0.5), "theta": 0},
                    {"a": self.length(0, 0.1, 0.6), "alpha": "-pi/2", "d": self.length(0, 0.2, 0.5), "theta": 0},
                    {"a": 0, "alpha": "pi/2", "d": self.pos_length(0.2, 0.5), "theta": 0},
                    {"a": 0, "alpha": "-pi/2", "d": 0, "theta": 0}]
            if kind == "dir5_rand":
                for row in rows[:3]:
                    row["alpha"] = self.twist(0.4)
                rows[2]["alpha"] = self.wrist_twist(0.3)
            tool = np.eye(4)
            tool[2, 3] = self.pos_length(0.05, 0.2)
            self.add("e", name, "standard", rows, task="position+direction", tool=tool,
                     note="5R, position+direction", max_solutions=8)

    def redundant7(self, k):
        r = self.rng
        kind = ["srs", "srs_free", "panda_like", "srs_mod"][k % 4]
        name = f"f_{kind}_{k:02d}"
        lim = lambda: [float(-np.round(r.uniform(2.0, 3.0), 3)), float(np.round(r.uniform(2.0, 3.0), 3))]  # noqa
        if kind in ("srs", "srs_free"):
            rows = [{"a": 0, "alpha": "-pi/2", "d": self.pos_length(0.2, 0.4), "theta": 0, "limits": lim()},
                    {"a": 0, "alpha": "pi/2", "d": 0, "theta": 0, "limits": lim()},
                    {"a": 0, "alpha": "pi/2", "d": self.pos_length(0.3, 0.5), "theta": 0, "limits": lim()},
                    {"a": 0, "alpha": "-pi/2", "d": 0, "theta": 0, "limits": lim()},
                    {"a": 0, "alpha": "-pi/2", "d": self.pos_length(0.3, 0.5), "theta": 0, "limits": lim()},
                    {"a": 0, "alpha": "pi/2", "d": 0, "theta": 0, "limits": lim()},
                    {"a": 0, "alpha": "0", "d": self.pos_length(0.05, 0.2), "theta": 0, "limits": lim()}]
            free = [int(r.choice([1, 3, 7]))] if kind == "srs_free" else None
            self.add("f", name, "standard", rows, free=free, note="7R SRS" + (f", free {free}" if free else ""),
                     max_solutions=8)
        elif kind == "panda_like":
            a3 = self.pos_length(0.05, 0.1)
            rows = [{"a": 0, "alpha": "0", "d": self.pos_length(0.25, 0.4), "theta": 0, "limits": lim()},
                    {"a": 0, "alpha": "-pi/2", "d": 0, "theta": 0, "limits": lim()},
                    {"a": 0, "alpha": "pi/2", "d": self.pos_length(0.25, 0.4), "theta": 0, "limits": lim()},
                    {"a": a3, "alpha": "pi/2", "d": 0, "theta": 0, "limits": lim()},
                    {"a": -a3, "alpha": "-pi/2", "d": self.pos_length(0.3, 0.45), "theta": 0, "limits": lim()},
                    {"a": 0, "alpha": "pi/2", "d": 0, "theta": 0, "limits": lim()},
                    {"a": self.pos_length(0.05, 0.1), "alpha": "pi/2", "d": 0, "theta": 0, "limits": lim()}]
            tool = np.eye(4)
            tool[2, 3] = self.pos_length(0.1, 0.2)
            self.add("f", name, "modified", rows, tool=tool, note="Panda-like 7R with offsets (modified)",
                     max_solutions=8)
        else:
            rows = [{"a": 0, "alpha": "0", "d": self.pos_length(0.2, 0.4), "theta": 0, "limits": lim()},
                    {"a": 0, "alpha": "-pi/2", "d": 0, "theta": 0, "limits": lim()},
                    {"a": 0, "alpha": "pi/2", "d": self.pos_length(0.3, 0.5), "theta": 0, "limits": lim()},
                    {"a": self.length(0.0, 0.05, 0.5), "alpha": "pi/2", "d": 0, "theta": 0, "limits": lim()},
                    {"a": 0, "alpha": "-pi/2", "d": self.pos_length(0.3, 0.5), "theta": 0, "limits": lim()},
                    {"a": 0, "alpha": "pi/2", "d": 0, "theta": 0, "limits": lim()},
                    {"a": 0, "alpha": "-pi/2", "d": self.pos_length(0.05, 0.2), "theta": 0, "limits": lim()}]
            self.add("f", name, "modified", rows, note="7R SRS-like, modified, elbow offset maybe", max_solutions=8)

    def degenerate(self, k):
        r = self.rng
        kind = ["zero_len", "alpha_pi", "theta_off", "narrow_lim", "lim_pi", "mm", "hundred_m", "deg_units",
                "base_tool", "parallel23_wrist", "prism_nolim", "four_parallel"][k % 12]
        name = f"g_{kind}_{k:02d}"
        puma = lambda: [{"a": 0, "alpha": "pi/2", "d": 0, "theta": 0},  # noqa: E731
                        {"a": self.pos_length(0.3, 0.5), "alpha": "0", "d": 0, "theta": 0},
                        {"a": self.length(0.02, 0.1, 0.4), "alpha": "-pi/2", "d": self.length(0.05, 0.2, 0.4), "theta": 0},
                        {"a": 0, "alpha": "pi/2", "d": self.pos_length(0.3, 0.5), "theta": 0},
                        {"a": 0, "alpha": "-pi/2", "d": 0, "theta": 0},
                        {"a": 0, "alpha": "0", "d": self.length(0.05, 0.2, 0.3), "theta": 0}]
        if kind == "zero_len":
            rows = [{"a": 0, "alpha": "pi/2", "d": 0, "theta": 0}, {"a": 0.4, "alpha": "0", "d": 0, "theta": 0},
                    {"a": 0, "alpha": "pi/2", "d": 0, "theta": 0}, {"a": 0, "alpha": "-pi/2", "d": 0.4, "theta": 0},
                    {"a": 0, "alpha": "pi/2", "d": 0, "theta": 0}, {"a": 0, "alpha": "0", "d": 0, "theta": 0}]
            self.add("g", name, "standard", rows, note="zero lengths everywhere but a2, d4 (flange at wrist centre)",
                     max_solutions=8)
        elif kind == "alpha_pi":
            rows = puma()
            rows[1]["alpha"] = "pi"
            rows[5]["alpha"] = "pi"
            self.add("g", name, "standard", rows, note="alpha = pi in rows 2 and 6", max_solutions=8)
        elif kind == "theta_off":
            rows = puma()
            for row in rows:
                row["theta"] = float(np.round(r.uniform(-3, 3), 4)) if r.random() < 0.5 else str(r.choice(["pi/2", "-pi/2", "pi"]))
            self.add("g", name, "standard", rows, note="theta offsets on every joint", max_solutions=8)
        elif kind == "narrow_lim":
            rows = puma()
            for row in rows:
                c = float(np.round(r.uniform(-2, 2), 3))
                w = float(np.round(r.uniform(0.4, 1.5), 3))
                row["limits"] = [float(np.round(c - w, 3)), float(np.round(c + w, 3))]
            self.add("g", name, "standard", rows, note="limits narrower than a turn, off-centre", max_solutions=8)
        elif kind == "lim_pi":
            rows = puma()
            for row in rows:
                row["limits"] = ["-pi", "pi"]
            self.add("g", name, "standard", rows, note="limits [-pi, pi] exactly", max_solutions=8)
        elif kind in ("mm", "hundred_m"):
            rows = puma()
            sc = 0.001 if kind == "mm" else 100.0
            self.add("g", name, "standard", rows, scale=sc, note=f"puma-like scaled by {sc}", max_solutions=8)
        elif kind == "deg_units":
            rows = puma()
            rows[0]["limits"] = [-2.5, 2.5]
            self.add("g", name, "standard", rows, angle_unit="deg", note="angle_unit deg", max_solutions=8)
        elif kind == "base_tool":
            rows = puma()
            self.add("g", name, "standard", rows, base=self.rigid(0.5), tool=self.rigid(0.2),
                     note="random rigid base and tool", max_solutions=8)
        elif kind == "parallel23_wrist":
            rows = puma()
            rows[2]["alpha"] = "0"  # axes 2, 3, 4 parallel, wrist not spherical then? keep spherical by row 4
            rows[3]["alpha"] = "pi/2"
            rows[2]["a"] = self.pos_length(0.2, 0.4)
            rows[3]["d"] = self.length(0.05, 0.2, 0.5)
            self.add("g", name, "standard", rows, note="axes 2, 3, 4 parallel and wrist 4-5-6 not spherical (UR-ish)",
                     max_solutions=8)
        elif kind == "prism_nolim":
            rows = [{"a": 0, "alpha": "-pi/2", "d": 0.3, "theta": 0}, {"a": 0, "alpha": "pi/2", "d": 0.15, "theta": 0},
                    {"type": "prismatic", "a": 0, "alpha": "0", "d": 0, "theta": 0},
                    {"a": 0, "alpha": "-pi/2", "d": 0, "theta": 0}, {"a": 0, "alpha": "pi/2", "d": 0, "theta": 0},
                    {"a": 0, "alpha": "0", "d": 0.1, "theta": 0}]
            self.add("g", name, "standard", rows, note="Stanford with a prismatic joint without limits",
                     max_solutions=8)
        else:  # four parallel axes: 6R with axes 2,3,4,5 parallel is a degenerate (self-motion?) -> expect refusal
            rows = [{"a": 0, "alpha": "pi/2", "d": 0.2, "theta": 0}, {"a": 0.4, "alpha": "0", "d": 0, "theta": 0},
                    {"a": 0.3, "alpha": "0", "d": 0, "theta": 0}, {"a": 0.2, "alpha": "0", "d": 0.1, "theta": 0},
                    {"a": 0, "alpha": "pi/2", "d": 0.1, "theta": 0}, {"a": 0, "alpha": "0", "d": 0.1, "theta": 0}]
            self.add("g", name, "standard", rows, note="axes 2-5 parallel (pose task has a 1-dim self motion?)",
                     max_solutions=8)


# Catalogue arms not in the repository (standard DH as commonly published; values approximate, the
# structure, offsets and twists are what matters here). (a, alpha, d, theta) per joint.
CATALOGUE = {
    "tm5_700": [(0, "-pi/2", 0.1451, 0), (0.329, 0, 0, "-pi/2"), (0.3115, 0, 0, 0), (0, "pi/2", -0.1222, "pi/2"),
                (0, "pi/2", 0.106, 0), (0, 0, 0.1144, 0)],
    "meca500": [(0, "-pi/2", 0.135, 0), (0.135, 0, 0, "-pi/2"), (0.038, "-pi/2", 0, 0), (0, "pi/2", 0.12, 0),
                (0, "-pi/2", 0, 0), (0, 0, 0.07, "pi")],
    "lite6": [(0, "-pi/2", 0.2435, 0), (0.2002, "pi", 0, "-pi/2"), (0.087, "pi/2", 0, "-pi/2"),
              (0, "pi/2", 0.2276, 0), (0, "-pi/2", 0, 0), (0, 0, 0.0615, 0)],
    "gp8": [(0.04, "-pi/2", 0.33, 0), (0.345, 0, 0, "-pi/2"), (0.04, "-pi/2", 0, 0), (0, "pi/2", 0.34, 0),
            (0, "-pi/2", 0, 0), (0, 0, 0.08, "pi")],
    "tx2_60": [(0, "-pi/2", 0.375, 0), (0.29, 0, 0, "-pi/2"), (0, "pi/2", 0.02, "pi/2"), (0, "-pi/2", 0.31, 0),
               (0, "pi/2", 0, 0), (0, 0, 0.07, 0)],
    "gofa": [(0, "-pi/2", 0.265, 0), (0.444, 0, 0, "-pi/2"), (0.11, "-pi/2", 0, 0), (0, "pi/2", 0.47, 0),
             (0.08, "-pi/2", 0, 0), (0, 0, 0.101, 0)],
    "dobot_cr5": [(0, "pi/2", 0.147, 0), (-0.427, 0, 0, 0), (-0.357, 0, 0, 0), (0, "pi/2", 0.141, 0),
                  (0, "-pi/2", 0.116, 0), (0, 0, 0.105, 0)],
    "gen3_7dof": [(0, "pi/2", -0.2848, 0), (0, "pi/2", -0.0118, "pi"), (0, "pi/2", -0.4208, "pi"),
                  (0, "pi/2", -0.0128, "pi"), (0, "pi/2", -0.3143, "pi"), (0, "pi/2", 0, "pi"),
                  (0, "pi", -0.1674, "pi")],
    "sawyer": [(0.081, "-pi/2", 0.317, 0), (0, "-pi/2", 0.1925, "-pi/2"), (0, "-pi/2", 0.4, 0),
               (0, "-pi/2", -0.1685, 0), (0, "-pi/2", 0.4, 0), (0, "-pi/2", 0.1363, 0), (0, 0, 0.13375, 0)],
    "xarm7": [(0, "-pi/2", 0.267, 0), (0, "pi/2", 0, 0), (0.0525, "pi/2", 0.293, 0), (0.0775, "pi/2", 0, 0),
              (0, "pi/2", 0.3425, 0), (0.076, "-pi/2", 0, 0), (0, 0, 0.097, 0)],
}


def cmd_gen(args):
    os.makedirs(args.out, exist_ok=True)
    g = Gen(args.seed)
    for k in range(args.n_a):
        g.pieper(k, "standard" if k % 2 == 0 else "modified")
    for k in range(args.n_b):
        g.ur_like(k, "standard" if k % 2 == 0 else "modified")
    for k in range(args.n_c):
        g.prismatic(k)
    for k in range(args.n_d):
        g.general6r(k, "standard" if k % 2 == 0 else "modified")
    for k in range(args.n_e):
        g.small_dof(k)
    for k in range(args.n_f):
        g.redundant7(k)
    for k in range(args.n_g):
        g.degenerate(k)
    for arm, rows in sorted(CATALOGUE.items()) if args.catalogue else ():
        g.add("h", "h_" + arm, "standard", [{"a": a, "alpha": al, "d": d, "theta": th} for a, al, d, th in rows],
              note=f"catalogue arm {arm} (approximate published DH)", max_solutions=16)
    for name, text, spec in g.tables:
        with open(os.path.join(args.out, name + ".yaml"), "w") as f:
            f.write(text)
        with open(os.path.join(args.out, name + ".json"), "w") as f:
            json.dump(spec, f, indent=1)
    print(f"{len(g.tables)} tables in {args.out}")


# ---------------------------------------------------------------------------------------------------
# Configurations

def limits_of(spec):
    out = []
    for j in spec["joints"]:
        if j["limits"] is not None:
            out.append(tuple(j["limits"]))
        elif j["type"] == "revolute":
            out.append((-PI, PI))
        else:
            out.append((-spec["length"], spec["length"]))
    return out


def within(spec, q):
    for (lo, hi), v in zip(limits_of(spec), q):
        if not (lo - 1e-9 <= v <= hi + 1e-9):
            return False
    return True


def random_configs(spec, rng, n):
    lim = limits_of(spec)
    return [np.array([rng.uniform(lo, hi) for lo, hi in lim]) for _ in range(n)]


def round_configs(spec, rng, n):
    lim = limits_of(spec)
    out = []
    for _ in range(n):
        q = []
        for (lo, hi), j in zip(lim, spec["joints"]):
            if j["type"] == "revolute":
                cands = [k * HALF for k in range(-4, 5) if lo <= k * HALF <= hi]
                q.append(rng.choice(cands) if cands and rng.random() < 0.85 else rng.uniform(lo, hi))
            else:
                q.append(float(np.round(rng.uniform(lo, hi), 2)))
        out.append(np.array(q))
    return out


def singular_configs(spec, rng, n, near=None):
    """Configurations where the square task Jacobian is singular: bisect det J along one joint."""
    nj = len(spec["joints"])
    lim = limits_of(spec)
    free = spec.get("free") or []
    probe = [task_jacobian(spec, np.array([rng.uniform(lo, hi) for lo, hi in lim])) for _ in range(3)]
    rows = [r for r in range(probe[0].shape[0]) if max(np.abs(P[r]).max() for P in probe) > 1e-12]
    out = []
    if len(rows) != nj - len(free):
        return out

    def det(q):
        J = task_jacobian(spec, q)[rows]
        if J.shape[0] < J.shape[1]:
            J = J[:, [i for i in range(nj) if (i + 1) not in free]]
        return np.linalg.det(J)
    tries = 0
    while len(out) < n and tries < 20 * n:
        tries += 1
        q = np.array([rng.uniform(lo, hi) for lo, hi in lim])
        if rng.random() < 0.5:  # round the others: singularities of special configurations
            for i, j in enumerate(spec["joints"]):
                if j["type"] == "revolute" and rng.random() < 0.5:
                    k = rng.integers(-2, 3) * HALF
                    if lim[i][0] <= k <= lim[i][1]:
                        q[i] = k
        i = int(rng.integers(0, nj))
        lo, hi = lim[i]
        grid = np.linspace(lo, hi, 49)
        vals = []
        for v in grid:
            q[i] = v
            vals.append(det(q))
        roots = []
        for a, b, fa, fb in zip(grid[:-1], grid[1:], vals[:-1], vals[1:]):
            if fa == 0:
                roots.append(a)
            elif fa * fb < 0:
                for _ in range(60):
                    m = 0.5 * (a + b)
                    q[i] = m
                    fm = det(q)
                    if fa * fm <= 0:
                        b, fb = m, fm
                    else:
                        a, fa = m, fm
                roots.append(0.5 * (a + b))
        if roots:
            q[i] = roots[int(rng.integers(0, len(roots)))]
            out.append(q.copy())
            if near is not None:  # the same, a little off the singularity along the bisected joint
                qn = q.copy()
                qn[i] += float(rng.choice([-1, 1]) * 10.0 ** rng.uniform(-9, -5))
                if lo <= qn[i] <= hi:
                    near.append(qn)
    return out


# ---------------------------------------------------------------------------------------------------
# The check of one generated solver

def _load_py(path, name):
    spec = importlib.util.spec_from_file_location(name + "_ik", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _match(spec, Q, q, tol):
    return [i for i, s in enumerate(Q) if joint_distance(spec, s, q).max() < tol]


def _unique(spec, Q, tol=1e-5):
    out = []
    for s in Q:
        if not _match(spec, out, s, tol):
            out.append(s)
    return out


def check_one(spec, outdir, n, seed):
    sys.path.insert(0, os.path.join(ROOT, "src"))
    import ikgen
    name = spec["name"]
    res = {"n": 0}
    try:
        py = _load_py(os.path.join(outdir, name + "_ik.py"), name)
    except Exception as e:  # noqa: BLE001
        return {"error": f"python import: {type(e).__name__}: {e}"}
    try:
        cc = ikgen.load(outdir, name)
    except Exception as e:  # noqa: BLE001
        cc = None
        res["c_error"] = f"{type(e).__name__}: {str(e)[:300]}"
    free = tuple(getattr(py, "FREE_JOINTS", ()))
    spec = dict(spec, free=list(free))
    rng = np.random.default_rng(seed)
    near = []
    kinds = [("random", random_configs(spec, rng, n)), ("round", round_configs(spec, rng, n // 2)),
             ("singular", singular_configs(spec, rng, n // 2, near)), ("near_singular", near)]
    counts = {}
    examples = []
    maxsol = spec.get("max_solutions")
    worst = 0.0
    t_py = t_c = 0.0
    for kind, configs in kinds:
        c = counts.setdefault(kind, {"n": 0, "wrong_py": 0, "wrong_c": 0, "missed_py": 0, "missed_c": 0,
                                     "excused": 0, "c_py": 0, "dup_py": 0, "over_max": 0, "out_of_limits": 0,
                                     "exc_py": 0, "exc_c": 0, "gross_py": 0, "gross_c": 0,
                                     "near_py": 0, "near_c": 0, "c_py_set": 0})
        for q in configs:
            c["n"] += 1
            T = fk(spec, q)
            fv = [q[j - 1] for j in free] if free else None
            sols = {}
            for lang, solver in (("py", py), ("c", cc)):
                if solver is None:
                    continue
                t0 = time.perf_counter()
                try:
                    if free:
                        Q, fam, _ = solver.solve_ex(T, free=fv)
                    else:
                        Q, fam, _ = solver.solve_ex(T)
                except Exception as e:  # noqa: BLE001
                    c["exc_" + lang] += 1
                    if len(examples) < 40:
                        examples.append({"kind": kind, "what": "exception_" + lang, "q": q.tolist(),
                                         "err": f"{type(e).__name__}: {e}"[:300]})
                    continue
                dt = time.perf_counter() - t0
                if lang == "py":
                    t_py += dt
                else:
                    t_c += dt
                Q = np.asarray(Q, float).reshape(-1, len(q))
                sols[lang] = (Q, fam)
                errs = [task_error(spec, fk(spec, s), T) for s in Q]
                bad = [e for e in errs if not e <= 1e-9]
                worst = max([worst] + [e for e in errs if np.isfinite(e)])
                if bad:
                    c["wrong_" + lang] += 1
                    if any(not e <= 1e-6 for e in bad):
                        c["gross_" + lang] += 1
                    if len(examples) < 40:
                        examples.append({"kind": kind, "what": "wrong_" + lang, "q": q.tolist(),
                                         "errs": [float(e) for e in bad][:4]})
                if any(not within(spec, s) for s in Q):
                    c["out_of_limits"] += 1
                hit = _match(spec, Q, q, 1e-5)
                if not hit:
                    ok = False
                    for s, f in zip(Q, fam):
                        if f:
                            rest = [i for i in range(len(q)) if (i + 1) not in f]
                            if joint_distance(spec, s, q)[rest].max(initial=0) < 1e-5 and \
                                    task_error(spec, fk(spec, s), T) < 1e-7:
                                ok = True
                    near = min([joint_distance(spec, s, q).max() for s in Q], default=np.inf)
                    if ok:
                        c["excused"] += 1
                    elif near < 1e-3:  # within sqrt(rounding) of q: an ill-conditioned (singular) pose
                        c["near_" + lang] += 1
                    else:
                        c["missed_" + lang] += 1
                        if len(examples) < 40:
                            examples.append({"kind": kind, "what": "missed_" + lang, "q": q.tolist(),
                                             "k": len(Q), "fam": [list(f) for f in fam],
                                             "nearest": float(min([joint_distance(spec, s, q).max() for s in Q],
                                                                  default=-1))})
                if lang == "py":
                    for i in range(len(Q)):
                        for k in range(i + 1, len(Q)):
                            if joint_distance(spec, Q[i], Q[k]).max() < 1e-6:
                                c["dup_py"] += 1
                                break
                        else:
                            continue
                        break
                    if maxsol and len(Q) > maxsol:
                        c["over_max"] += 1
            if "py" in sols and "c" in sols:
                Qp, Qc = sols["py"][0], sols["c"][0]
                same = len(Qp) == len(Qc) and all(_match(spec, Qc, s, 1e-6) for s in Qp) and \
                    all(_match(spec, Qp, s, 1e-6) for s in Qc)
                if not same:
                    c["c_py"] += 1
                    Up, Uc = _unique(spec, Qp), _unique(spec, Qc)
                    if not (len(Up) == len(Uc) and all(_match(spec, Uc, s, 1e-5) for s in Up)
                            and all(_match(spec, Up, s, 1e-5) for s in Uc)):
                        c["c_py_set"] += 1
                    if len(examples) < 40:
                        examples.append({"kind": kind, "what": "c_py", "q": q.tolist(), "k_py": len(Qp),
                                         "k_c": len(Qc)})
    res.update({"counts": counts, "examples": examples, "worst_err": worst, "free": list(free),
                "max_solutions_module": int(getattr(py, "MAX_SOLUTIONS", -1)),
                "ms_py": 1000 * t_py / max(1, sum(c["n"] for c in counts.values())),
                "ms_c": 1000 * t_c / max(1, sum(c["n"] for c in counts.values()))})
    return res


def cmd_check(args):
    with open(args.spec) as f:
        spec = json.load(f)
    res = check_one(spec, args.outdir, args.n, args.seed)
    print("FUZZ_RESULT " + json.dumps(res))


_VERIFY = re.compile(r"verified on ([^:]+): recall ([0-9.]+) \(round-angle (\d+)/(\d+)\), (\d+) wrong")


def run_table(yaml_path, work, n, seed, time_limit):
    name = os.path.basename(yaml_path)[:-5]
    spec_path = yaml_path[:-5] + ".json"
    out = os.path.join(work, name)
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "src"))
    rec = {"name": name}
    with open(spec_path) as f:
        spec = json.load(f)
    rec["family"] = spec["family"]
    t0 = time.time()
    cmd = [sys.executable, "-m", "ikgen", "generate", yaml_path, "-o", out, "--lang", "python,c",
           "--time-limit", str(time_limit)]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=600, env=env)
        rec["rc"] = p.returncode
        err = p.stderr
    except subprocess.TimeoutExpired as e:
        rec["rc"] = "timeout"
        err = (e.stderr or b"").decode() if isinstance(e.stderr, bytes) else (e.stderr or "")
    rec["seconds"] = round(time.time() - t0, 1)
    rec["traceback"] = "Traceback" in err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    rec["last"] = lines[-1][:400] if lines else ""
    m = _VERIFY.search(err)
    if m:
        rec["verify"] = {"poses": m.group(1), "recall": float(m.group(2)), "round": f"{m.group(3)}/{m.group(4)}",
                         "wrong": int(m.group(5))}
    rec["method"] = "; ".join(ln.split("] ", 1)[-1][:160] for ln in lines
                              if "main branch found" in ln or "general" in ln.lower() and "path" in ln.lower()
                              or "quartic" in ln.lower())[:500]
    if rec["rc"] == 0:
        try:
            p = subprocess.run([sys.executable, os.path.abspath(__file__), "check", spec_path, out, "--n", str(n),
                                "--seed", str(seed)], capture_output=True, text=True, timeout=900, env=env)
            got = [ln for ln in p.stdout.splitlines() if ln.startswith("FUZZ_RESULT ")]
            if got:
                rec["check"] = json.loads(got[-1][len("FUZZ_RESULT "):])
            else:
                rec["check"] = {"error": f"check rc {p.returncode}: {p.stderr[-600:]}"}
        except subprocess.TimeoutExpired:
            rec["check"] = {"error": "check timeout"}
    return rec


def cmd_recheck(args):
    """Re-run the check of every derived table of a results file (after a change of the check)."""
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "src"))
    recs = [json.loads(ln) for ln in open(os.path.join(args.work, "results.jsonl")) if ln.strip()]

    def one(rec):
        if rec["rc"] not in (0, 4) or (args.only and not re.search(args.only, rec["name"])):
            return rec
        spec_path = os.path.join(args.tables, rec["name"] + ".json")
        if rec["rc"] == 4:  # ikgen's own check failed: write the solver anyway and check it independently
            subprocess.run([sys.executable, "-m", "ikgen", "generate", spec_path[:-5] + ".yaml", "-o",
                            os.path.join(args.work, rec["name"]), "--lang", "python,c", "--no-verify", "-q"],
                           capture_output=True, text=True, timeout=600, env=env)
        p = subprocess.run([sys.executable, os.path.abspath(__file__), "check", spec_path,
                            os.path.join(args.work, rec["name"]), "--n", str(args.n), "--seed", str(args.seed)],
                           capture_output=True, text=True, timeout=900, env=env)
        got = [ln for ln in p.stdout.splitlines() if ln.startswith("FUZZ_RESULT ")]
        rec["check"] = json.loads(got[-1][12:]) if got else {"error": f"check rc {p.returncode}: {p.stderr[-600:]}"}
        print(summary_line(rec), flush=True)
        return rec
    with ThreadPoolExecutor(args.jobs) as ex:
        redone = {rec["name"]: rec for rec in ex.map(one, recs)}
    path = os.path.join(args.work, "results.jsonl")
    with open(path + ".lock", "w") as lock:  # a run may be appending to the same file
        fcntl.flock(lock, fcntl.LOCK_EX)
        now = [json.loads(ln) for ln in open(path) if ln.strip()]
        with open(path + ".tmp", "w") as f:
            for rec in now:
                f.write(json.dumps(redone.get(rec["name"], rec)) + "\n")
        os.replace(path + ".tmp", path)


def cmd_run(args):
    os.makedirs(args.work, exist_ok=True)
    tables = sorted(os.path.join(args.tables, f) for f in os.listdir(args.tables) if f.endswith(".yaml"))
    if args.only:
        tables = [t for t in tables if re.search(args.only, os.path.basename(t))]
    out_path = os.path.join(args.work, "results.jsonl")
    done = set()
    if os.path.exists(out_path) and not args.fresh:
        with open(out_path) as f:
            done = {json.loads(ln)["name"] for ln in f if ln.strip()}
    todo = [t for t in tables if os.path.basename(t)[:-5] not in done]
    print(f"{len(todo)} tables to run ({len(done)} done)", flush=True)

    def one(t):
        rec = run_table(t, args.work, args.n, args.seed, args.time_limit)
        with open(out_path + ".lock", "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            with open(out_path, "a") as f:
                f.write(json.dumps(rec) + "\n")
        print(summary_line(rec), flush=True)
        return rec
    with ThreadPoolExecutor(args.jobs) as ex:
        list(ex.map(one, todo))


def summary_line(rec):
    s = f"{rec['name']:28s} rc={rec['rc']!s:7s} {rec['seconds']:6.1f}s"
    if rec.get("traceback"):
        s += " TRACEBACK"
    if "verify" in rec:
        v = rec["verify"]
        s += f" verify recall={v['recall']} round={v['round']} wrong={v['wrong']}"
    c = rec.get("check")
    if c:
        if "error" in c:
            s += " CHECK-ERROR " + c["error"][:200]
        else:
            tot = totals(c)
            s += " | " + " ".join(f"{k}={v}" for k, v in tot.items() if v and k != "n" and not k.endswith("_exact")) \
                + f" (n={tot['n']})"
            if c.get("c_error"):
                s += " C-ERROR " + c["c_error"][:100]
    elif rec["rc"] != 0:
        s += " | " + rec["last"][:200]
    return s


def totals(c):
    """Counts summed over the kinds of configuration; off a singularity (near_singular) two distinct
    solutions may be closer than the duplicate threshold (an elbow 1e-9 from straight), so dup_py and
    over_max are not counted there."""
    tot = {}
    for name, kind in c["counts"].items():
        for k, v in kind.items():
            if name == "near_singular" and k in ("dup_py", "over_max"):
                continue
            tot[k] = tot.get(k, 0) + v
            if name != "near_singular" and k in ("wrong_py", "wrong_c", "missed_py", "missed_c"):
                tot[k + "_exact"] = tot.get(k + "_exact", 0) + v  # on random, round and exactly singular q
    return tot


# ---------------------------------------------------------------------------------------------------
# Negative tests: malformed files

NEG = {
    "bad_type.yaml": "name: x\njoints:\n  - {type: revolut, a: 0, alpha: 0, d: 0, theta: 0}\n",
    "missing_joints.yaml": "name: x\nconvention: standard\n",
    "joints_not_list.yaml": "name: x\njoints: 3\n",
    "bad_expr.yaml": "name: x\njoints:\n  - {a: 0, alpha: pi/2 +, d: 0, theta: 0}\n",
    "unknown_param.yaml": "name: x\njoints:\n  - {a: L1, alpha: 0, d: 0, theta: 0}\n",
    "dunder.yaml": "name: x\njoints:\n  - {a: __import__('os'), alpha: 0, d: 0, theta: 0}\n",
    "limits_one.yaml": "name: x\njoints:\n  - {a: 1, alpha: 0, d: 0, theta: 0, limits: [1]}\n",
    "limits_reversed.yaml": "name: x\njoints:\n  - {a: 1, alpha: 0, d: 0, theta: 0, limits: [1, -1]}\n",
    "limits_text.yaml": "name: x\njoints:\n  - {a: 1, alpha: 0, d: 0, theta: 0, limits: [a, b]}\n",
    "bad_name.yaml": "name: 9-bad name\njoints:\n  - {a: 1, alpha: 0, d: 0, theta: 0}\n",
    "unknown_key.yaml": "name: x\njoints:\n  - {a: 1, alpha: 0, d: 0, theta: 0, foo: 1}\n",
    "unknown_top.yaml": "name: x\nfoo: 1\njoints:\n  - {a: 1, alpha: 0, d: 0, theta: 0}\n",
    "empty.yaml": "",
    "yaml_syntax.yaml": "name: x\njoints: [\n  - {a: 1\n",
    "tool_3x3.yaml": "name: x\njoints:\n  - {a: 1, alpha: 0, d: 0, theta: 0}\n  - {a: 1, alpha: 0, d: 0, theta: 0}\n"
                     "task: position\ntool: [[1,0,0],[0,1,0],[0,0,1]]\n",
    "tool_not_rigid.yaml": "name: x\njoints:\n  - {a: 1, alpha: 0, d: 0, theta: 0}\n  - {a: 1, alpha: 0, d: 0, theta: 0}\n"
                           "task: position\ntool: [[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n",
    "free_out_of_range.yaml": "name: x\njoints:\n" + "  - {a: 0, alpha: pi/2, d: 0.3, theta: 0}\n" * 7 + "free: [9]\n",
    "bad_task.yaml": "name: x\njoints:\n  - {a: 1, alpha: 0, d: 0, theta: 0}\ntask: orientation\n",
    "bad_convention.yaml": "name: x\nconvention: craig\njoints:\n  - {a: 1, alpha: 0, d: 0, theta: 0}\n",
    "bad_unit.yaml": "name: x\nangle_unit: grad\njoints:\n  - {a: 1, alpha: 0, d: 0, theta: 0}\n",
    "nan_length.yaml": "name: x\njoints:\n  - {a: .nan, alpha: 0, d: 0, theta: 0}\n  - {a: 1, alpha: 0, d: 0, theta: 0}\n",
    "inf_length.yaml": "name: x\njoints:\n  - {a: .inf, alpha: 0, d: 0, theta: 0}\n  - {a: 1, alpha: 0, d: 0, theta: 0}\n",
    "deep_parens.yaml": "name: x\njoints:\n  - {a: " + "(" * 3000 + "1" + ")" * 3000 + ", alpha: 0, d: 0, theta: 0}\n",
    "huge_number.yaml": "name: x\njoints:\n  - {a: 1e400, alpha: 0, d: 0, theta: 0}\n  - {a: 1, alpha: 0, d: 0, theta: 0}\n",
    "param_list.yaml": "name: x\nparameters: [1, 2]\njoints:\n  - {a: 1, alpha: 0, d: 0, theta: 0}\n",
    "param_bad_name.yaml": "name: x\nparameters: {'a b': 1}\njoints:\n  - {a: 1, alpha: 0, d: 0, theta: 0}\n",
    "param_pi.yaml": "name: x\nparameters: {pi: 3}\njoints:\n  - {a: 1, alpha: 0, d: 0, theta: 0}\n",
    "joint_not_map.yaml": "name: x\njoints:\n  - [0, 0, 0, 0]\n",
    "base_text.yaml": "name: x\njoints:\n  - {a: 1, alpha: 0, d: 0, theta: 0}\nbase: identity\n",
    "no_joints.yaml": "name: x\njoints: []\n",
    "dup_key.yaml": "name: x\njoints:\n  - {a: 1, a: 2, alpha: 0, d: 0, theta: 0}\n",
    "div_zero.yaml": "name: x\njoints:\n  - {a: 1/0, alpha: 0, d: 0, theta: 0}\n",
    "sqrt_neg.yaml": "name: x\njoints:\n  - {a: sqrt(-1), alpha: 0, d: 0, theta: 0}\n",
    "power.yaml": "name: x\njoints:\n  - {a: 2**1000000, alpha: 0, d: 0, theta: 0}\n",
    "bool_field.yaml": "name: x\njoints:\n  - {a: true, alpha: 0, d: 0, theta: 0}\n",
    "csv_bad_header.csv": "# name: x\ntype,a,alpha\nrevolute,1,0\n",
    "csv_short_row.csv": "# name: x\ntype,a,alpha,d,theta\nrevolute,1,0\n",
    "csv_bad_param.csv": "# name: x\n# parameters: a1=1+\ntype,a,alpha,d,theta\nrevolute,a1,0,0,0\n",
    "free_text.yaml": "name: x\njoints:\n" + "  - {a: 0, alpha: pi/2, d: 0.3, theta: 0}\n" * 7 + "free: [foo]\n",
    "name_keyword.yaml": "name: def\njoints:\n  - {a: 1, alpha: 0, d: 0, theta: 0}\n  - {a: 1, alpha: 0, d: 0, theta: 0}\ntask: position\n",
    "param_keyword.yaml": "name: x\nparameters: {return: 1}\njoints:\n  - {a: return, alpha: 0, d: 0, theta: 0}\n"
                          "  - {a: 1, alpha: 0, d: 0, theta: 0}\ntask: position\n",
    "param_int_name.yaml": "name: x\nparameters: {1: 1}\njoints:\n  - {a: 1, alpha: 0, d: 0, theta: 0}\n",
    "prismatic_theta_expr.yaml": "name: x\njoints:\n  - {type: prismatic, a: 0, alpha: 0, d: 0, theta: q1, limits: [0, 1]}\n",
    "limits_nan.yaml": "name: x\njoints:\n  - {a: 1, alpha: 0, d: 0, theta: 0, limits: [.nan, 1]}\n",
}


def cmd_neg(args):
    os.makedirs(args.out, exist_ok=True)
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "src"))
    bad = 0
    rows = []
    for fname, text in sorted(NEG.items()):
        path = os.path.join(args.out, fname)
        with open(path, "w") as f:
            f.write(text)
        t0 = time.time()
        try:
            p = subprocess.run([sys.executable, "-m", "ikgen", "generate", path, "-o", os.path.join(args.out, "o"),
                                "--no-verify", "--time-limit", "30"], capture_output=True, text=True,
                               timeout=120, env=env)
            rc, err = p.returncode, p.stderr
        except subprocess.TimeoutExpired:
            rc, err = "timeout", ""
        lines = [ln for ln in err.splitlines() if ln.strip() and not ln.startswith("[ikgen")]
        ok = rc == 2 and len(lines) == 1 and "Traceback" not in err and fname in lines[0]
        if not ok:
            bad += 1
        rows.append({"file": fname, "rc": rc, "ok": ok, "seconds": round(time.time() - t0, 1),
                     "stderr": (lines[0] if len(lines) == 1 else " | ".join(lines[-3:]))[:300]})
        print(f"{'ok ' if ok else 'BAD'} rc={rc!s:3s} {fname:28s} {rows[-1]['stderr'][:200]}", flush=True)
    with open(os.path.join(args.out, "neg_results.json"), "w") as f:
        json.dump(rows, f, indent=1)
    print(f"{bad} of {len(NEG)} malformed files without a one-line error (exit 2 naming the file)")


def cmd_report(args):
    recs = [json.loads(ln) for ln in open(args.results) if ln.strip()]
    fams = {}
    for r in recs:
        fams.setdefault(r["family"], []).append(r)
    keys = ["wrong_py", "wrong_c", "wrong_py_exact", "wrong_c_exact", "gross_py", "gross_c", "missed_py", "missed_c",
            "missed_py_exact", "missed_c_exact", "near_py", "near_c", "excused",
            "c_py", "c_py_set", "dup_py",
            "over_max", "out_of_limits", "exc_py", "exc_c"]
    print("| family | tables | rc=0 | rc!=0 | >120 s | traceback | configs | " + " | ".join(keys) + " |")
    print("|" + "---|" * (8 + len(keys)))
    for fam in sorted(fams):
        rs = fams[fam]
        tot = {k: 0 for k in keys + ["n"]}
        ok = sum(1 for r in rs if r["rc"] == 0)
        for r in rs:
            c = r.get("check")
            if c and "counts" in c:
                for k, v in totals(c).items():
                    tot[k] = tot.get(k, 0) + v
        slow = sum(1 for r in rs if r["seconds"] > 120)
        tb = sum(1 for r in rs if r.get("traceback"))
        print(f"| {fam} | {len(rs)} | {ok} | {len(rs) - ok} | {slow} | {tb} | {tot['n']} | " +
              " | ".join(str(tot[k]) for k in keys) + " |")
    print()
    for r in sorted(recs, key=lambda r: r["name"]):
        print(summary_line(r))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    g = sub.add_parser("gen")
    g.add_argument("--seed", type=int, default=1)
    g.add_argument("--out", required=True)
    for fam, n in (("a", 12), ("b", 6), ("c", 8), ("d", 4), ("e", 10), ("f", 4), ("g", 12)):
        g.add_argument(f"--n-{fam}", type=int, default=n)
    g.add_argument("--no-catalogue", dest="catalogue", action="store_false")
    c = sub.add_parser("check")
    c.add_argument("spec")
    c.add_argument("outdir")
    c.add_argument("--n", type=int, default=300)
    c.add_argument("--seed", type=int, default=0)
    r = sub.add_parser("run")
    r.add_argument("tables")
    r.add_argument("--work", required=True)
    r.add_argument("--jobs", type=int, default=2)
    r.add_argument("--n", type=int, default=300)
    r.add_argument("--seed", type=int, default=0)
    r.add_argument("--time-limit", type=int, default=120)
    r.add_argument("--only", default="")
    r.add_argument("--fresh", action="store_true")
    rc = sub.add_parser("recheck")
    rc.add_argument("tables")
    rc.add_argument("--work", required=True)
    rc.add_argument("--jobs", type=int, default=1)
    rc.add_argument("--n", type=int, default=300)
    rc.add_argument("--seed", type=int, default=0)
    rc.add_argument("--only", default="")
    n = sub.add_parser("neg")
    n.add_argument("--out", required=True)
    p = sub.add_parser("report")
    p.add_argument("results")
    args = ap.parse_args()
    {"gen": cmd_gen, "check": cmd_check, "run": cmd_run, "recheck": cmd_recheck, "neg": cmd_neg, "report": cmd_report}[args.cmd](args)


if __name__ == "__main__":
    main()
