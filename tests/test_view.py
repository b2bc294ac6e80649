"""`ikgen view`: the self-contained page, loaded by a real headless browser (Debian's chromium).

- for examples, unseen test arms (every task type, prismatic joints, base/tool frames, modified DH,
  runtime parameters), a URDF arm and a numeric plan, the page loaded with `#q=` or `#T=` shows in
  `#solution-count` the Python solver's `len(solve(T, limits=False))`, and its drawn arms (the page's own
  DH chain) reproduce the target (`#fk-residual`);
- a screenshot shows the arm: pixels of the first branch's colour in the canvas, none for an
  unreachable target;
- nothing is loaded from the network: no URL in the file, a Content-Security-Policy that forbids every
  load, and chromium's own network log of the page holds no request (a page with an image is caught);
- the hash and the controls drive the page (hashchange, a slider, picking a branch), driven by a script
  added to a copy of the page;
- deterministic output, inline scripts that pass `node --check`, one-line CLI errors.
"""

from __future__ import annotations

import base64
import hashlib
import json
import os
import re
import shutil
import subprocess

import numpy as np
import pytest
from PIL import Image

import jsnode
from conftest import ARMS, EXAMPLES, ROOT, cached_plan
from ikgen.cli import main
from ikgen.numeric import numeric_plan
from ikgen.pipeline import sample_params
from ikgen.robot import load_robot
from ikgen.verify import load_module, sample_q, special_q
from ikgen.view import page_html

SIDE_PANEL, HEADER = 340, 40  # [px] the page's fixed layout (view.css): the canvas is the rest
WINDOW = (1100, 700)
FIRST_BRANCH = (0x1F, 0x77, 0xB4)  # PALETTE[0] of view.js


def chromium() -> str:
    path = shutil.which("chromium") or shutil.which("chromium-browser")
    assert path, "the view tests need Debian's chromium (scripts/test.sh installs it)"
    return path


def browse(url: str, tmp_path, *args: str, timeout: float = 120.0) -> subprocess.CompletedProcess:
    profile = tmp_path / f"profile{len(list(tmp_path.glob('profile*')))}"
    cmd = [chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
           "--disable-component-update", "--disable-sync", "--no-first-run", "--hide-scrollbars",
           f"--user-data-dir={profile}", f"--window-size={WINDOW[0]},{WINDOW[1]}", *args, url]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    assert res.returncode == 0, res.stderr[-2000:]
    return res


def dom(page, tmp_path, hash_: str = "", *args: str) -> str:
    return browse(f"file://{page}{hash_}", tmp_path, *args, "--dump-dom").stdout


def text_of(html: str, element: str) -> str:
    m = re.search(rf'id="{element}"[^>]*>([^<]*)<', html)
    assert m, f"no #{element} in the page"
    return m.group(1)


def _path(name: str) -> str:
    return next(p for p in EXAMPLES + ARMS if os.path.splitext(os.path.basename(p))[0] == name)


@pytest.fixture(scope="module")
def pages(tmp_path_factory):
    """name -> (path of its page, plan, Python module, runtime parameters)."""
    root = tmp_path_factory.mktemp("pages")
    made = {}

    def get(name: str, plan=None):
        if name not in made:
            plan = plan or cached_plan(_path(name))
            from ikgen.pipeline import outputs

            folder = root / name
            folder.mkdir()
            for fname, text in outputs(plan, ("python",)).items():
                (folder / fname).write_text(text, encoding="utf-8")
            module = load_module(str(folder / f"{plan.robot.name}_ik.py"), f"_view_{name}_ik")
            page = folder / "page.html"
            page.write_text(page_html(plan), encoding="utf-8")
            made[name] = (page, plan, module, sample_params(plan))
        return made[name]

    return get


# examples and test arms the page was not written for: every task type, prismatic joints, base and tool
# frames, modified DH, runtime parameters (planar_2r, puma_sym)
ARMS_SHOWN = ["puma560", "ur5", "planar_2r", "planar_3r", "elbow_position", "puma5_direction", "zyz_wrist",
              "rrp_arm", "stanford", "kuka_kr6", "kr5", "lrmate", "staubli", "scara_tool", "stanford_bt",
              "ur10e_mod", "gantry", "cyl_wrist", "puma_sym", "wrist5", "planar_3r_base"]


@pytest.mark.parametrize("name", ARMS_SHOWN)
def test_the_page_shows_the_python_count(name, pages, tmp_path):
    page, plan, module, params = pages(name)
    robot = plan.robot
    rng = np.random.default_rng(len(name))
    L = module._LENGTH_SCALE
    q = sample_q(robot, rng, L)
    T = module.fk(q, **params)
    html = dom(page, tmp_path, "#q=" + ",".join(repr(float(v)) for v in q))
    assert text_of(html, "solution-count") == str(len(module.solve(T, limits=False, **params)))
    assert float(text_of(html, "fk-residual")) < 1e-9 and text_of(html, "status") == ""
    # a round-angle (often singular) configuration, given as the exact pose Python solves
    T = module.fk(special_q(robot, rng, L), **params)
    html = dom(page, tmp_path, "#T=" + ",".join(repr(float(v)) for v in T.ravel()))
    count = len(module.solve(T, limits=False, **params))
    assert text_of(html, "solution-count") == str(count) and count > 0
    assert float(text_of(html, "fk-residual")) < 1e-9


def test_the_page_of_a_urdf_arm_and_of_a_numeric_plan(pages, tmp_path):
    from ikgen.pipeline import build_plan
    from ikgen.urdf import load_urdf

    robot = load_urdf(os.path.join(ROOT, "tests", "data", "ur5_ros_industrial.urdf"), base="base_link", tip="tool0",
                      name="ur5_urdf")
    for name, plan in (("ur5_urdf", build_plan(robot)), ("jaco", numeric_plan(load_robot(_path("jaco"))))):
        page, plan, module, params = pages(name, plan)
        q = sample_q(plan.robot, np.random.default_rng(2), module._LENGTH_SCALE)
        T = module.fk(q)
        html = dom(page, tmp_path, "#T=" + ",".join(repr(float(v)) for v in T.ravel()))
        count = len(module.solve(T, limits=False))
        assert text_of(html, "solution-count") == str(count) and count > 0, name
        assert float(text_of(html, "fk-residual")) < 1e-9
    assert "shoulder_pan_joint" in page_html(build_plan(robot))


FREE_ARMS = ["iiwa14", "panda", "p8_gantry", "iiwa14_swivel"]  # one free joint (q5, q7), two (q7, q8), the arm angle


@pytest.mark.parametrize("name", FREE_ARMS)
def test_the_page_of_a_redundant_arm_has_a_slider_per_free_joint(name, pages, tmp_path):
    """#q= sets the free sliders to q's free values, so the page shows Python's solve(T, free=q_free);
    #T=...&free= takes other values."""
    page, plan, module, params = pages(name)
    robot = plan.robot
    rng = np.random.default_rng(len(name))
    q = sample_q(robot, rng, module._LENGTH_SCALE)
    T = module.fk(q)
    free = [float(v) for v in module.free_values(q)]  # its free joints' values, or its arm angle
    html = dom(page, tmp_path, "#q=" + ",".join(repr(float(v)) for v in q))
    count = len(module.solve(T, free=free, limits=False))
    assert text_of(html, "solution-count") == str(count) and count > 0 and text_of(html, "status") == ""
    assert float(text_of(html, "fk-residual")) < 1e-9
    assert [text_of(html, f"o-free{k}") for k in range(len(free))] == [f"{np.degrees(v):.1f}\u00b0" for v in free]
    other = [float(rng.uniform(lo, hi)) for lo, hi in module.FREE_RANGES]
    html = dom(page, tmp_path, "#T=" + ",".join(repr(float(v)) for v in T.ravel()) + "&free=" +
               ",".join(repr(v) for v in other))
    assert text_of(html, "solution-count") == str(len(module.solve(T, free=other, limits=False)))
    assert text_of(html, "status") == ""


def test_the_free_slider_drives_the_solver(pages, tmp_path):
    """Moving the free joint's slider solves at its value and writes it into the address."""
    page, plan, module, params = pages("panda")
    q = [0.2, -0.4, 0.3, -2.0, 0.4, 1.8, 0.5]
    script = ("const s = document.getElementById('s-free0'); s.value = '-100';"
              "s.dispatchEvent(new Event('input'));"
              "document.body.dataset.hash = location.hash;")
    html = dom(_driven(page, tmp_path, script), tmp_path, "#q=" + ",".join(map(str, q)))
    pose, free = re.search(r'data-hash="#T=([^"&]*)&amp;free=([^"]*)"', html).groups()
    T = np.array([float(v) for v in pose.split(",")]).reshape(4, 4)
    assert np.abs(T - module.fk(q)).max() < 1e-12 and abs(float(free) - np.radians(-100.0)) < 1e-12
    count = len(module.solve(T, free=[float(free)], limits=False))
    assert text_of(html, "solution-count") == str(count)
    assert count != len(module.solve(T, free=[q[6]], limits=False))  # the slider's value reached the solver
    assert text_of(html, "o-free0") == "-100.0\u00b0"


def test_the_page_of_a_general_arm(pages, tmp_path):
    """Jaco's general 6R plan (Raghavan-Roth elimination, its eigen kernel in the page's JavaScript): the page
    shows the Python solver's count for random configurations, and its arms reproduce the target."""
    page, plan, module, params = pages("jaco_general", cached_plan(_path("jaco")))
    assert plan.general
    rng = np.random.default_rng(4)
    for _ in range(2):
        T = module.fk(sample_q(plan.robot, rng, module._LENGTH_SCALE))
        html = dom(page, tmp_path, "#T=" + ",".join(repr(float(v)) for v in T.ravel()))
        count = len(module.solve(T, limits=False))
        assert text_of(html, "solution-count") == str(count) and count > 0
        assert float(text_of(html, "fk-residual")) < 1e-9 and text_of(html, "status") == ""


def test_the_page_of_a_general_arm_with_a_free_joint(pages, tmp_path):
    """The Rizon-like 7R (no choice of free joint has a closed form: the general path with q5 as an input): the
    page, with the free slider at q's value, shows Python's solve(T, free=q_free) count, and its arms reproduce
    the target."""
    rizon = os.path.join(ROOT, "tests", "arms_redundant", "rizon_like.yaml")
    page, plan, module, params = pages("rizon_like", cached_plan(rizon))
    assert plan.general and plan.robot.free
    rng = np.random.default_rng(8)
    for _ in range(2):
        q = sample_q(plan.robot, rng, module._LENGTH_SCALE)
        free = [float(q[j - 1]) for j in plan.robot.free]
        html = dom(page, tmp_path, "#q=" + ",".join(repr(float(v)) for v in q))
        count = len(module.solve(module.fk(q), free=free, limits=False))
        assert text_of(html, "solution-count") == str(count) and count > 0
        assert float(text_of(html, "fk-residual")) < 1e-9 and text_of(html, "status") == ""


def _branch_pixels(png, color, tol: int = 24) -> int:
    img = np.asarray(Image.open(png).convert("RGB")).astype(int)
    assert img.shape[:2] == (WINDOW[1], WINDOW[0])
    canvas = img[HEADER + 2:, : WINDOW[0] - SIDE_PANEL - 2]
    return int((np.abs(canvas - np.array(color)).max(axis=2) <= tol).sum())


@pytest.mark.parametrize("name", ["puma560", "planar_3r", "scara_tool"])
def test_a_screenshot_shows_the_arm(name, pages, tmp_path):
    page, plan, module, params = pages(name)
    q = sample_q(plan.robot, np.random.default_rng(4), module._LENGTH_SCALE)
    shown = tmp_path / "arm.png"
    browse(f"file://{page}#q=" + ",".join(repr(float(v)) for v in q), tmp_path, f"--screenshot={shown}")
    far = np.eye(4)
    far[:3, 3] = 100.0 * module._LENGTH_SCALE
    empty = tmp_path / "none.png"
    browse(f"file://{page}#T=" + ",".join(repr(float(v)) for v in far.ravel()), tmp_path, f"--screenshot={empty}")
    assert _branch_pixels(shown, FIRST_BRANCH) > 300  # the first branch, drawn thick
    assert _branch_pixels(empty, FIRST_BRANCH) < 20  # no arm: the target is out of reach
    nonwhite = np.asarray(Image.open(empty).convert("L")) < 250
    assert nonwhite.sum() > 1000  # the grid and the target are still drawn


# ------------------------------------------------------------------------------------ offline
_URL = re.compile(r"(https?:|wss?:|ftp:)?//[A-Za-z0-9.-]+\.[A-Za-z]{2,}|\b(src|href)\s*=|url\(|@import|\bfetch\(|"
                  r"XMLHttpRequest|WebSocket|EventSource|\bimport\(|navigator\.sendBeacon", re.IGNORECASE)


def _page_requests(netlog) -> list[str]:
    """URLs the page itself asked for (its network isolation key is the file:// origin), from chromium's
    net log; the browser's own background requests carry no page origin."""
    log = json.loads(netlog.read_text(encoding="utf-8"))
    start = log["constants"]["logEventTypes"]["URL_REQUEST_START_JOB"]
    out = []
    for e in log["events"]:
        p = e.get("params", {})
        if e["type"] == start and "file://" in str(p.get("network_isolation_key", "")) and not p["url"].startswith("file:"):
            out.append(p["url"])
    return out


def test_the_page_loads_nothing_from_the_network(pages, tmp_path):
    page, plan, module, params = pages("puma560")
    text = page.read_text(encoding="utf-8")
    assert not [m.group(0) for m in _URL.finditer(text)]
    assert 'http-equiv="Content-Security-Policy" content="default-src \'none\'; script-src \'sha256-' in text
    netlog = tmp_path / "net.json"
    html = dom(page, tmp_path, "#q=0.1,-0.5,0.9,0.2,0.7,-0.3", f"--log-net-log={netlog}")
    assert int(text_of(html, "solution-count")) == 8  # the scripts ran under the policy
    assert _page_requests(netlog) == []
    # the check sees a page that does load something
    leaky = tmp_path / "leaky.html"
    leaky.write_text('<html><body><img src="https://example.invalid/x.png"></body></html>', encoding="utf-8")
    netlog2 = tmp_path / "net2.json"
    dom(leaky, tmp_path, "", f"--log-net-log={netlog2}")
    assert _page_requests(netlog2) == ["https://example.invalid/x.png"]


# ------------------------------------------------------------------------------------ interaction
def _driven(page, tmp_path, script: str):
    """A copy of the page with `script` run after its own (its hash added to the page's policy)."""
    text = page.read_text(encoding="utf-8")
    digest = "'sha256-" + base64.b64encode(hashlib.sha256(script.encode()).digest()).decode() + "'"
    text = text.replace("script-src ", f"script-src {digest} ", 1).replace("</body>", f"<script>{script}</script></body>")
    out = tmp_path / "driven.html"
    out.write_text(text, encoding="utf-8")
    return out


def test_hashchange_slider_and_picking_a_branch(pages, tmp_path):
    page, plan, module, params = pages("puma560")
    q = [0.3, -0.4, 0.8, 0.5, 0.6, -0.2]
    script = ("window.addEventListener('load', () => { setTimeout(() => { location.hash = '#q=" + ",".join(map(str, q)) +
              "'; }, 10); });")
    html = dom(_driven(page, tmp_path, script), tmp_path, "#q=0,0,0,0,0,0", "--virtual-time-budget=2000")
    T = module.fk(q)
    assert text_of(html, "solution-count") == str(len(module.solve(T, limits=False)))
    # a slider moves the target (and rewrites #T=), a click on a branch shows its joint values
    script = ("const s = document.getElementById('s-x'); s.value = String(Number(s.value) + 0.05);"
              "s.dispatchEvent(new Event('input'));"
              "document.querySelectorAll('#solutions li')[2].click();"
              "document.body.dataset.hash = location.hash;"
              "document.body.dataset.q = JSON.stringify(Array.from(document.querySelectorAll('#joints tbody tr td:nth-child(2)'), (td) => td.textContent));")
    html = dom(_driven(page, tmp_path, script), tmp_path, "#q=" + ",".join(map(str, q)))
    shown = re.search(r'data-hash="#T=([^"]*)"', html).group(1).split(",")
    T2 = np.array([float(v) for v in shown]).reshape(4, 4)
    assert abs(T2[0, 3] - T[0, 3] - 0.05) < 1e-9 and np.abs(T2[1:3, 3] - T[1:3, 3]).max() < 1e-9
    Q, free, labels = module.solve_ex(T2, limits=False)
    assert text_of(html, "solution-count") == str(len(Q))
    values = json.loads(re.search(r"data-q=\"([^\"]*)\"", html).group(1).replace("&quot;", '"'))
    assert values == [f"{np.degrees(v):.2f}\u00b0" for v in Q[2]]
    assert text_of(html, "picked") == f"3: {labels[2]}"


def test_a_bad_hash_says_so_and_shows_the_start_pose(pages, tmp_path):
    page, plan, module, params = pages("planar_2r")
    html = dom(page, tmp_path, "#q=1,2,3")
    assert "needs 2 numbers" in text_of(html, "status") and int(text_of(html, "solution-count")) >= 1


# ------------------------------------------------------------------------------------ file and CLI
def test_the_page_is_deterministic_small_and_its_scripts_pass_node_check(tmp_path):
    plan = cached_plan(_path("puma560"))
    text = page_html(plan)
    assert text == page_html(plan)
    assert len(text.encode()) < 120_000  # solver + viewer, no library
    scripts = re.findall(r"<script>(.*?)</script>", text, flags=re.S)
    assert len(scripts) == 2
    for i, code in enumerate(scripts):
        path = tmp_path / f"inline{i}.js"
        path.write_text(code, encoding="utf-8")
        subprocess.run([jsnode.node(), "--check", str(path)], check=True)
    # the policy's hashes are those of the inline scripts and style
    csp = re.search(r'Content-Security-Policy" content="([^"]*)"', text).group(1)
    style = re.search(r"<style>(.*?)</style>", text, flags=re.S).group(1)
    for code in scripts + [style]:
        assert "'sha256-" + base64.b64encode(hashlib.sha256(code.encode()).digest()).decode() + "'" in csp


def test_view_command(tmp_path, capsys):
    out = tmp_path / "sub" / "p.html"
    assert main(["view", _path("planar_2r"), "-o", str(out), "-q", "--q", "0.3", "0.9", "--param", "a1=0.6",
                 "--param", "a2=0.4"]) == 0
    text = out.read_text(encoding="utf-8")
    config = json.loads(re.search(r'id="ikgen-config">(.*?)</script>', text, flags=re.S).group(1))
    assert config["q0"] == [0.3, 0.9] and config["params"] == {"a1": 0.6, "a2": 0.4} and config["task"] == "position"
    assert "a1 = 0.6, a2 = 0.4" in text
    assert main(["view", _path("planar_2r"), "-o", str(out), "-q", "--q", "1", "2", "3"]) == 2
    assert main(["view", _path("planar_2r"), "-o", str(out), "-q", "--param", "b=1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and "--q: planar_2r has 2 joints, 3 values given" in err[0] and "--param b" in err[1]
    with pytest.raises(SystemExit) as exc:
        main(["view", "--help"])
    assert exc.value.code == 0 and "#q= and #T=" in capsys.readouterr().out
