// ikgen view: every IK branch of a target, drawn live on a canvas with the inlined solver.
// Hand-written (no library): a 2D canvas with an orbit camera and a perspective projection. The arm
// is drawn from the page's own DH chain (the numeric table in the config), not from the solver's code,
// so the drawn arms also check the solver: #fk-residual holds the worst error of the shown solutions.
(function () {
"use strict";

const C = JSON.parse(document.getElementById("ikgen-config").textContent);
const ik = globalThis[C.module];
const N = C.n;
const PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#e377c2", "#8c564b",
                 "#bcbd22", "#393b79", "#637939", "#843c39", "#7b4173", "#3182bd", "#e6550d", "#31a354"];
const GREY = "#a9a9a9";
const TARGET = "#f28e00";
const AXES = ["#e41a1c", "#4daf4a", "#3a3ad0"];  // x, y, z (kept apart from the branch colours)
const DEG = 180 / Math.PI;
const $ = (id) => document.getElementById(id);
// a redundant arm's free inputs, one slider each: a free joint (1-based), or the arm angle of an SRS arm (joint 0)
const FREE = (ik.FREE_NAMES || []).map((name, k) => ({joint: (ik.FREE_JOINTS || [])[k] || 0, name}));
const freeOf = (q) => (FREE.length ? ik.freeValues(q, C.params) : []);  // the free inputs of joint values q

// ------------------------------------------------------------------------------------ math
function eye4() {
    return [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]];
}

function mul4(A, B) {
    const C4 = [];
    for (let i = 0; i < 4; ++i) {
        C4.push([0, 1, 2, 3].map((j) => A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j] + A[i][3] * B[3][j]));
    }
    return C4;
}

function link(row, q) {
    // the DH link transform: standard Rz(theta) Tz(d) Tx(a) Rx(alpha), modified Rx(alpha) Tx(a) Rz(theta) Tz(d)
    const [revolute, a, alpha, d0, theta0] = row;
    const th = revolute ? theta0 + q : theta0, d = revolute ? d0 : d0 + q;
    const ct = Math.cos(th), st = Math.sin(th), ca = Math.cos(alpha), sa = Math.sin(alpha);
    if (C.convention === "standard") {
        return [[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]];
    }
    return [[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d], [0, 0, 0, 1]];
}

function frames(q) {
    // base, base A1, ..., base A1...An, and the tool frame
    let F = C.base || eye4();
    const out = [F];
    for (let i = 0; i < N; ++i) {
        F = mul4(F, link(C.rows[i], q[i]));
        out.push(F);
    }
    out.push(C.tool ? mul4(F, C.tool) : F);
    return out;
}

function origin(F) {
    return [F[0][3], F[1][3], F[2][3]];
}

function column(F, k) {
    return [F[0][k], F[1][k], F[2][k]];
}

function add(a, b, s) {
    return [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]];
}

function geometry(q) {
    // the stick figure through the DH frame origins: each link along its two DH lengths
    const F = frames(q);
    const chain = [origin(F[0])];
    const joints = [];
    for (let i = 0; i < N; ++i) {
        const [revolute, a, , d] = C.rows[i];
        const length = revolute ? d : d + q[i];
        const prev = F[i], cur = F[i + 1];
        const knee = C.convention === "standard" ? add(origin(prev), column(prev, 2), length) : add(origin(prev), column(prev, 0), a);
        chain.push(knee, origin(cur));
        const axis = C.convention === "standard" ? prev : cur;
        joints.push({p: revolute ? origin(axis) : (C.convention === "standard" ? knee : origin(cur)),
                     z: column(axis, 2), revolute});
    }
    chain.push(origin(F[N + 1]));
    return {chain, joints, tool: F[N + 1]};
}

function rot(roll, pitch, yaw) {
    // R = Rz(yaw) Ry(pitch) Rx(roll)
    const cr = Math.cos(roll), sr = Math.sin(roll), cp = Math.cos(pitch), sp = Math.sin(pitch);
    const cy = Math.cos(yaw), sy = Math.sin(yaw);
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]];
}

function rpyOf(T) {
    return [Math.atan2(T[2][1], T[2][2]), Math.atan2(-T[2][0], Math.hypot(T[0][0], T[1][0])), Math.atan2(T[1][0], T[0][0])];
}

function jointInside(v, j) {
    // as the solver's clip: within the limits, or one turn away for a revolute joint
    const lim = C.limits[j];
    if (lim === null) return true;
    const lo = lim[0] - 1e-12, hi = lim[1] + 1e-12;
    const fits = (x) => lo <= x && x <= hi;
    return fits(v) || (C.revolute[j] && (fits(v + 2 * Math.PI) || fits(v - 2 * Math.PI)));
}

function withinLimits(q) {
    return q.every(jointInside);
}

function residual(F, T) {
    // the error of a drawn tool frame in the parts of the target the task reads (positions / length scale)
    let err = 0;
    const pos = (i) => Math.abs(F[i][3] - T[i][3]) / C.length_scale;
    const ent = (i, k) => Math.abs(F[i][k] - T[i][k]);
    const rows = C.plane_z !== null ? [0, 1] : [0, 1, 2];
    if (C.task !== "rotation") for (const i of rows) err = Math.max(err, pos(i));
    if (C.task === "pose" || C.task === "rotation") {
        for (let i = 0; i < 3; ++i) for (let k = 0; k < 3; ++k) err = Math.max(err, ent(i, k));
    } else if (C.task === "position+direction") {
        const n = Math.hypot(T[0][2], T[1][2], T[2][2]);
        for (let i = 0; i < 3; ++i) err = Math.max(err, Math.abs(F[i][2] - T[i][2] / n));
    } else if (C.task === "planar") {
        let d = Math.atan2(F[1][0], F[0][0]) - Math.atan2(T[1][0], T[0][0]);
        d = Math.abs(Math.atan2(Math.sin(d), Math.cos(d)));
        err = Math.max(err, d);
    }
    return err;
}

// ------------------------------------------------------------------------------------ state
const state = {
    T: null,  // the target: a 4x4 in the base frame of the robot file
    free: freeOf(C.q0),  // the values the solver holds the free joints at
    sols: [],
    selected: 0,
    cam: {az: C.view.az, el: C.view.el, dist: C.view.dist, center: C.view.center.slice()},
    drag: null,
};

function flat(T) {
    return [].concat(T[0], T[1], T[2], T[3]);
}

function solveAll() {
    const prev = state.sols.length ? state.sols[state.selected].q : null;
    let res;
    try {
        const opts = Object.assign({limits: false}, C.params);  // every branch: limits ignored
        if (FREE.length) opts.free = state.free;
        res = ik.solveEx(flat(state.T), opts);
    } catch (e) {
        res = {Q: [], free: [], labels: []};
        $("status").textContent = String(e);
    }
    state.sols = res.Q.map((q, i) => {
        const g = geometry(q);
        return {q, label: res.labels[i] || "solution " + (i + 1), free: res.free[i], inside: withinLimits(q),
                geom: g, err: residual(g.tool, state.T), color: PALETTE[i % PALETTE.length]};
    });
    state.selected = Math.max(0, state.sols.findIndex((s) => s.inside));  // the first within the limits
    if (prev !== null) {  // keep following the branch nearest to the one picked before
        let best = Infinity;
        state.sols.forEach((s, i) => {
            let d = 0;
            for (let j = 0; j < N; ++j) {
                const e = s.q[j] - prev[j];
                d += C.revolute[j] ? Math.pow(Math.atan2(Math.sin(e), Math.cos(e)), 2) : e * e;
            }
            if (d < best) { best = d; state.selected = i; }
        });
    }
    $("solution-count").textContent = String(state.sols.length);
    $("solution-word").textContent = state.sols.length === 1 ? "solution" : "solutions";
    const worst = state.sols.reduce((m, s) => Math.max(m, s.err), 0);
    $("fk-residual").textContent = state.sols.length ? worst.toExponential(1) : "-";
    showList();
    showJoints();
    draw();
}

// ------------------------------------------------------------------------------------ target
const SLIDERS = {
    x: ["x", "m"], y: ["y", "m"], z: ["z", "m"], roll: ["roll", "deg"], pitch: ["pitch", "deg"], yaw: ["yaw", "deg"],
    phi: ["phi", "deg"], dpitch: ["tilt", "deg"], dyaw: ["azimuth", "deg"],
};

function sliderNames() {
    const p = C.plane_z !== null ? ["x", "y"] : ["x", "y", "z"];
    return {pose: p.concat(["roll", "pitch", "yaw"]), position: p, "position+direction": p.concat(["dpitch", "dyaw"]),
            planar: ["x", "y", "phi"], rotation: ["roll", "pitch", "yaw"]}[C.task];
}

function targetValues(T) {
    const [roll, pitch, yaw] = rpyOf(T);
    const u = column(T, 2), n = Math.hypot(u[0], u[1], u[2]);
    return {x: T[0][3], y: T[1][3], z: T[2][3], roll, pitch, yaw, phi: Math.atan2(T[1][0], T[0][0]),
            dpitch: Math.acos(Math.max(-1, Math.min(1, u[2] / n))), dyaw: Math.atan2(u[1], u[0])};
}

function targetFromSliders() {
    const v = {};
    for (const name of sliderNames()) {
        const s = $("s-" + name);
        v[name] = SLIDERS[name][1] === "deg" ? Number(s.value) / DEG : Number(s.value);
    }
    const T = state.T.map((r) => r.slice());
    for (const [k, i] of [["x", 0], ["y", 1], ["z", 2]]) if (k in v) T[i][3] = v[k];
    let R = null;
    if ("roll" in v) R = rot(v.roll, v.pitch, v.yaw);
    if ("phi" in v) R = rot(0, 0, v.phi);
    if ("dpitch" in v) R = rot(0, v.dpitch, v.dyaw);
    if (R) for (let i = 0; i < 3; ++i) for (let k = 0; k < 3; ++k) T[i][k] = R[i][k];
    return T;
}

function showSliders() {
    const v = targetValues(state.T);
    for (const name of sliderNames()) {
        const deg = SLIDERS[name][1] === "deg";
        const value = deg ? v[name] * DEG : v[name];
        $("s-" + name).value = String(value);
        $("o-" + name).textContent = deg ? value.toFixed(1) + "\u00b0" : value.toFixed(3) + " m";
    }
    FREE.forEach((f, k) => {
        const deg = f.joint ? C.revolute[f.joint - 1] : true, value = deg ? state.free[k] * DEG : state.free[k];
        $("s-free" + k).value = String(value);
        $("o-free" + k).textContent = deg ? value.toFixed(1) + "\u00b0" : value.toFixed(3) + " m";
    });
}

function buildFreeSliders() {
    // one slider per free joint over the range the solver sweeps (its limits, else one turn)
    const box = $("free-sliders");
    FREE.forEach((f, k) => {
        const deg = f.joint ? C.revolute[f.joint - 1] : true, [lo, hi] = ik.FREE_RANGES[k];
        const row = document.createElement("label");
        row.className = "slider free";
        const span = document.createElement("span");
        span.textContent = f.joint ? C.joint_names[f.joint - 1] : "arm angle";
        span.title = span.textContent;
        const input = document.createElement("input");
        input.type = "range";
        input.id = "s-free" + k;
        input.step = "any";
        input.min = String(deg ? lo * DEG : lo);
        input.max = String(deg ? hi * DEG : hi);
        const out = document.createElement("output");
        out.id = "o-free" + k;
        input.addEventListener("input", () => {
            state.free[k] = deg ? Number(input.value) / DEG : Number(input.value);
            writeHash();
            solveAll();
            showSliders();
        });
        row.append(span, input, out);
        box.append(row);
    });
}

function buildSliders() {
    const box = $("sliders");
    for (const name of sliderNames()) {
        const [label, unit] = SLIDERS[name];
        const row = document.createElement("label");
        row.className = "slider";
        const span = document.createElement("span");
        span.textContent = label;
        const input = document.createElement("input");
        input.type = "range";
        input.id = "s-" + name;
        input.step = "any";
        if (unit === "deg") {
            input.min = name === "dpitch" ? "0" : "-180";
            input.max = "180";
        } else {
            const k = {x: 0, y: 1, z: 2}[name];
            input.min = String(C.view.center[k] - C.view.radius);
            input.max = String(C.view.center[k] + C.view.radius);
        }
        const out = document.createElement("output");
        out.id = "o-" + name;
        input.addEventListener("input", () => {
            state.T = targetFromSliders();
            writeHash();
            solveAll();
            showSliders();
        });
        row.append(span, input, out);
        box.append(row);
    }
}

function writeHash() {
    try {
        const free = FREE.length ? "&free=" + state.free.map(String).join(",") : "";
        history.replaceState(null, "", "#T=" + flat(state.T).map(String).join(",") + free);
    } catch (e) {
        // a page opened from a file may not rewrite its address: the view still works
    }
}

function numbers(text) {
    return text.split(",").map((t) => Number(t.trim()));
}

function readHash() {
    // #q=q1,...,qn: the target is fk(q) (and the free joints at q's values); #T=t1,...,t16: the target
    // itself (row-major), with &free=v1,... the free joints' values; else the start pose
    const h = decodeURIComponent(location.hash.replace(/^#/, ""));
    const parts = h.split("&");
    const m = /^([qT])=(.*)$/.exec(parts[0]);
    $("status").textContent = "";
    if (m) {
        const v = numbers(m[2]);
        const want = m[1] === "q" ? N : 16;
        const f = parts.length === 2 && /^free=/.test(parts[1]) ? numbers(parts[1].slice(5)) : null;
        const extra = parts.length > 2 || (parts.length === 2 && (f === null || m[1] === "q"));
        if (v.length === want && v.every(Number.isFinite) && !extra &&
            (f === null || (f.length === FREE.length && f.every(Number.isFinite)))) {
            if (m[1] === "q") {
                state.free = freeOf(v);
                return ik.fk(v, C.params);
            }
            if (f !== null) state.free = f;
            return [v.slice(0, 4), v.slice(4, 8), v.slice(8, 12), v.slice(12, 16)];
        }
        $("status").textContent = "#" + m[1] + "= needs " + want + " numbers" +
            (FREE.length && m[1] === "T" ? " (and optionally &free= with " + FREE.length + ")" : "") + "; showing the start pose";
    } else if (h) {
        $("status").textContent = "unknown address #" + h + " (use #q=... or #T=...); showing the start pose";
    }
    state.free = freeOf(C.q0);
    return ik.fk(C.q0, C.params);
}

// ------------------------------------------------------------------------------------ panels
function fmt(v, j) {
    return C.revolute[j] ? (v * DEG).toFixed(2) + "\u00b0" : v.toFixed(4) + " m";
}

function showList() {
    const list = $("solutions");
    list.textContent = "";
    state.sols.forEach((s, i) => {
        const li = document.createElement("li");
        li.className = (i === state.selected ? "selected " : "") + (s.inside ? "" : "outside");
        li.dataset.index = String(i);
        const tag = document.createElement("span");
        tag.className = "tag";
        tag.textContent = String(i + 1);
        const sw = document.createElement("span");
        sw.className = "swatch";
        sw.style.backgroundColor = s.inside ? s.color : GREY;
        const text = document.createElement("span");
        text.textContent = s.label + (s.inside ? "" : " (outside the limits)") + (s.free.length ? " [free: q" + s.free.join(", q") + "]" : "");
        li.append(tag, sw, text);
        li.addEventListener("click", () => select(i));
        list.append(li);
    });
    if (!state.sols.length) {
        const li = document.createElement("li");
        li.textContent = "no solution: the target is out of reach";
        list.append(li);
    }
}

function showJoints() {
    const body = $("joints").querySelector("tbody");
    body.textContent = "";
    const s = state.sols[state.selected];
    $("picked").textContent = s ? (state.selected + 1) + ": " + s.label : "none";
    if (!s) return;
    s.q.forEach((v, j) => {
        const lim = C.limits[j];
        const tr = document.createElement("tr");
        if (!jointInside(v, j)) tr.className = "outside";
        for (const text of [C.joint_names[j], fmt(v, j), lim ? fmt(lim[0], j) + " \u2026 " + fmt(lim[1], j) : "none"]) {
            const td = document.createElement("td");
            td.textContent = text;
            tr.append(td);
        }
        body.append(tr);
    });
}

function select(i) {
    state.selected = i;
    showList();
    showJoints();
    draw();
}

// ------------------------------------------------------------------------------------ drawing
const canvas = $("view");
const ctx = canvas.getContext("2d");
let W = 0, H = 0, F = 1, eyePos = [0, 0, 0], right = [1, 0, 0], up = [0, 0, 1], fwd = [0, 1, 0];

function camera() {
    const c = state.cam;
    const ce = Math.cos(c.el), se = Math.sin(c.el);
    eyePos = add(c.center, [ce * Math.cos(c.az), ce * Math.sin(c.az), se], c.dist);
    fwd = [c.center[0] - eyePos[0], c.center[1] - eyePos[1], c.center[2] - eyePos[2]];
    const nf = Math.hypot(...fwd);
    fwd = fwd.map((x) => x / nf);
    right = [fwd[1], -fwd[0], 0];  // fwd x z
    const nr = Math.hypot(...right) || 1;
    right = right.map((x) => x / nr);
    up = [right[1] * fwd[2] - right[2] * fwd[1], right[2] * fwd[0] - right[0] * fwd[2], right[0] * fwd[1] - right[1] * fwd[0]];
    F = 0.5 * Math.min(W, H) / Math.tan(0.5 * 0.6);  // a 0.6 rad field of view
}

function project(p) {
    const d = [p[0] - eyePos[0], p[1] - eyePos[1], p[2] - eyePos[2]];
    const z = Math.max(d[0] * fwd[0] + d[1] * fwd[1] + d[2] * fwd[2], 1e-6 * state.cam.dist);
    return [W / 2 + F * (d[0] * right[0] + d[1] * right[1] + d[2] * right[2]) / z,
            H / 2 - F * (d[0] * up[0] + d[1] * up[1] + d[2] * up[2]) / z, z];
}

function line(a, b, color, width, dash) {
    const p = project(a), q = project(b);
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
    ctx.setLineDash(dash || []);
    ctx.beginPath();
    ctx.moveTo(p[0], p[1]);
    ctx.lineTo(q[0], q[1]);
    ctx.stroke();
}

function polyline(points, color, width, dash) {
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
    ctx.setLineDash(dash || []);
    ctx.lineJoin = "round";
    ctx.lineCap = "round";
    ctx.beginPath();
    points.forEach((p, i) => {
        const s = project(p);
        if (i) ctx.lineTo(s[0], s[1]); else ctx.moveTo(s[0], s[1]);
    });
    ctx.stroke();
}

function dot(p, r, fill, stroke) {
    const s = project(p);
    ctx.setLineDash([]);
    ctx.beginPath();
    ctx.arc(s[0], s[1], r, 0, 2 * Math.PI);
    if (fill) { ctx.fillStyle = fill; ctx.fill(); }
    if (stroke) { ctx.strokeStyle = stroke; ctx.lineWidth = 1.5; ctx.stroke(); }
}

function drawGrid() {
    const r = C.view.radius, c = C.view.center, z0 = C.view.floor;
    const step = Math.pow(10, Math.floor(Math.log10(r / 2)));
    const k = Math.ceil(r / step);
    for (let i = -k; i <= k; ++i) {
        const x = Math.round(c[0] / step) * step + i * step, y = Math.round(c[1] / step) * step + i * step;
        const x0 = Math.round(c[0] / step) * step, y0 = Math.round(c[1] / step) * step;
        line([x, y0 - k * step, z0], [x, y0 + k * step, z0], "#e4e4e4", 1);
        line([x0 - k * step, y, z0], [x0 + k * step, y, z0], "#e4e4e4", 1);
    }
    const b = C.base || eye4(), o = origin(b), L = 0.15 * r;
    for (let a = 0; a < 3; ++a) line(o, add(o, column(b, a), L), AXES[a], 1.5);
}

function drawArm(s, i, selected) {
    const g = s.geom, color = s.inside ? s.color : GREY;
    const width = selected ? 5 : 3;
    ctx.globalAlpha = selected ? 1 : 0.6;
    polyline(g.chain, color, width, s.inside ? [] : [7, 5]);
    const half = 0.07 * C.view.radius;
    for (const j of g.joints) {  // the joint axes, in the branch's colour: a wrist's branches differ there
        if (j.revolute) line(add(j.p, j.z, -half), add(j.p, j.z, half), color, selected ? 2.5 : 1.5);
        dot(j.p, selected ? 4.5 : 3, "#fff", "#333");
    }
    dot(g.chain[0], 5, "#222", null);
    const t = project(g.chain[Math.floor(0.6 * (g.chain.length - 1))]);  // the tag near the middle of the arm
    ctx.globalAlpha = 1;
    ctx.fillStyle = color;
    ctx.font = (selected ? "bold " : "") + "13px system-ui, sans-serif";
    ctx.fillText(String(i + 1), t[0] + 7, t[1] - 7);
}

function targetPoint() {
    if (C.task === "rotation") {  // no target position: the tool point of the picked branch (or the start)
        const s = state.sols[state.selected];
        return s ? origin(s.geom.tool) : origin(frames(C.q0)[N + 1]);
    }
    const p = origin(state.T);
    return C.plane_z !== null ? [p[0], p[1], C.plane_z] : p;
}

function drawTarget() {
    const p = targetPoint(), L = 0.22 * C.view.radius;
    const axes = {pose: [0, 1, 2], rotation: [0, 1, 2], position: [], "position+direction": [2], planar: [0]}[C.task];
    for (const a of axes) {
        const u = column(state.T, a), n = Math.hypot(u[0], u[1], u[2]) || 1;
        line(p, add(p, u, L / n), AXES[a], 3, [5, 3]);
    }
    if (C.task !== "rotation") {
        dot(p, 9, null, TARGET);
        dot(p, 3, TARGET, null);
    }
}

function draw() {
    const dpr = window.devicePixelRatio || 1;
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
        canvas.width = Math.round(w * dpr);
        canvas.height = Math.round(h * dpr);
    }
    W = w;
    H = h;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, W, H);
    camera();
    drawGrid();
    state.sols.forEach((s, i) => { if (i !== state.selected) drawArm(s, i, false); });
    if (state.sols.length) drawArm(state.sols[state.selected], state.selected, true);
    drawTarget();
    ctx.globalAlpha = 1;
    ctx.fillStyle = "#777";
    ctx.font = "12px system-ui, sans-serif";
    ctx.fillText(C.task === "rotation" ? "drag to turn the view, wheel to zoom" :
                 "drag the orange ring to move the target, drag elsewhere to turn the view, wheel to zoom", 10, H - 10);
}

// ------------------------------------------------------------------------------------ mouse
function near(ev, p, r) {
    const b = canvas.getBoundingClientRect(), s = project(p);
    return Math.hypot(ev.clientX - b.left - s[0], ev.clientY - b.top - s[1]) <= r;
}

function pick(ev) {
    // the branch whose drawn chain passes nearest the pointer (within 8 px)
    const b = canvas.getBoundingClientRect(), x = ev.clientX - b.left, y = ev.clientY - b.top;
    let best = 8, found = -1;
    state.sols.forEach((s, i) => {
        const pts = s.geom.chain.map(project);
        for (let k = 1; k < pts.length; ++k) {
            const [ax, ay] = pts[k - 1], [bx, by] = pts[k];
            const L2 = (bx - ax) ** 2 + (by - ay) ** 2;
            const t = L2 > 0 ? Math.max(0, Math.min(1, ((x - ax) * (bx - ax) + (y - ay) * (by - ay)) / L2)) : 0;
            const d = Math.hypot(x - ax - t * (bx - ax), y - ay - t * (by - ay));
            if (d < best) { best = d; found = i; }
        }
    });
    return found;
}

canvas.addEventListener("pointerdown", (ev) => {
    canvas.setPointerCapture(ev.pointerId);
    const onTarget = C.task !== "rotation" && near(ev, targetPoint(), 12);
    state.drag = {x: ev.clientX, y: ev.clientY, target: onTarget, moved: false};
    canvas.classList.add("dragging");
});

canvas.addEventListener("pointermove", (ev) => {
    const d = state.drag;
    if (!d) return;
    const dx = ev.clientX - d.x, dy = ev.clientY - d.y;
    if (Math.abs(dx) + Math.abs(dy) > 2) d.moved = true;
    d.x = ev.clientX;
    d.y = ev.clientY;
    if (d.target) {  // move the target in the view plane (in the arm's plane for a planar arm)
        const p = targetPoint(), z = project(p)[2], s = z / F;
        const T = state.T.map((r) => r.slice());
        const move = add(add([0, 0, 0], right, dx * s), up, -dy * s);
        T[0][3] += move[0];
        T[1][3] += move[1];
        if (C.plane_z === null) T[2][3] += move[2];
        state.T = T;
        writeHash();
        solveAll();
        showSliders();
    } else {
        state.cam.az -= 0.008 * dx;
        state.cam.el = Math.max(-1.55, Math.min(1.55, state.cam.el + 0.008 * dy));
        draw();
    }
});

canvas.addEventListener("pointerup", (ev) => {
    const d = state.drag;
    state.drag = null;
    canvas.classList.remove("dragging");
    if (d && !d.moved) {
        const i = pick(ev);
        if (i >= 0) select(i);
    }
});

canvas.addEventListener("wheel", (ev) => {
    ev.preventDefault();
    state.cam.dist *= Math.exp(0.001 * ev.deltaY);
    draw();
}, {passive: false});

window.addEventListener("resize", draw);
window.addEventListener("hashchange", () => {
    state.T = readHash();
    solveAll();
    showSliders();
});

// ------------------------------------------------------------------------------------ start
buildSliders();
buildFreeSliders();
state.T = readHash();
solveAll();
showSliders();
})();
