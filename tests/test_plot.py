"""`ikgen plot` and `ikgen animate`: rendered through the CLI into tmp_path and opened with PIL."""

from __future__ import annotations

import math
import os
import sys

import numpy as np
import pytest

pytest.importorskip("matplotlib")
Image = pytest.importorskip("PIL.Image")

from conftest import ROOT, cached_plan  # noqa: E402
from ikgen.cli import main  # noqa: E402
from ikgen.plot import branch_label, is_planar, make_session, path_points  # noqa: E402

PUMA = os.path.join(ROOT, "examples", "puma560.yaml")
PLANAR3 = os.path.join(ROOT, "examples", "planar_3r.yaml")
PUMA_Q = ["0.5", "0.3", "0.5", "0.3", "-0.8", "0.4"]
HIGHLIGHT_RGB = (0xC0, 0x39, 0x2B)


def _one_line_error(capsys) -> str:
    err = capsys.readouterr().err.strip()
    assert "Traceback" not in err
    assert len(err.splitlines()) == 1, err
    assert err.startswith("ikgen: error: ")
    return err


def test_plot_puma_highlights_the_given_q(tmp_path):
    out = tmp_path / "puma.png"
    assert main(["plot", PUMA, "--q", *PUMA_Q, "-o", str(out), "-q"]) == 0
    with Image.open(out) as im:
        assert im.format == "PNG"
        assert im.width > 300 and im.height > 300
        rgb = np.asarray(im.convert("RGB")).astype(int)
    # the subplot of the given q is drawn in the highlight colour
    near = np.abs(rgb - np.array(HIGHLIGHT_RGB)).max(axis=2) < 12
    assert near.sum() > 200


def test_plot_planar_3r_pose(tmp_path):
    out = tmp_path / "sub" / "planar.png"  # the folder is created
    assert main(["plot", PLANAR3, "--pose", "0.6", "0.4", "0", "0", "0", "0.5", "-o", str(out), "-q"]) == 0
    with Image.open(out) as im:
        assert im.format == "PNG"
        assert im.width > 300 and im.height > 300


def test_animate_planar_3r_default_start_and_path(tmp_path):
    out = tmp_path / "planar.gif"
    assert main(["animate", PLANAR3, "--frames", "5", "-o", str(out), "-q"]) == 0
    with Image.open(out) as im:
        assert im.format == "GIF"
        assert im.n_frames == 5
        assert im.width > 300 and im.height > 300


def test_animate_planar_3r_line_from_q(tmp_path):
    out = tmp_path / "line.gif"
    assert main(["animate", PLANAR3, "--q", "0.3", "0.9", "-0.6", "--path", "line:0.55,0.2,0",
                 "--frames", "4", "-o", str(out), "-q"]) == 0
    with Image.open(out) as im:
        assert im.n_frames == 4


def test_wrong_number_of_joint_values(tmp_path, capsys):
    out = tmp_path / "bad.png"
    assert main(["plot", PUMA, "--q", "0.1", "0.2", "-o", str(out), "-q"]) != 0
    err = _one_line_error(capsys)
    assert "6 joints" in err and "2 values" in err
    assert not out.exists()


def test_unreachable_pose_and_frame(tmp_path, capsys):
    assert main(["plot", PLANAR3, "--pose", "5", "0", "0", "-o", str(tmp_path / "x.png"), "-q"]) != 0
    assert "pose unreachable: no IK solution" in _one_line_error(capsys)
    assert main(["animate", PLANAR3, "--path", "line:0.6,0,0:3,0,0", "--frames", "5",
                 "-o", str(tmp_path / "x.gif"), "-q"]) != 0
    assert "frame " in _one_line_error(capsys)


def test_plot_without_matplotlib(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # makes `import matplotlib` fail
    assert main(["plot", PLANAR3, "--q", "0", "1", "1", "-o", str(tmp_path / "x.png"), "-q"]) != 0
    assert "plotting needs matplotlib: pip install ikgen[plot]" in _one_line_error(capsys)


def test_branch_labels_and_planar_detection():
    puma, planar = make_session(cached_plan(PUMA)), make_session(cached_plan(PLANAR3))
    T = puma.fk(np.array([float(v) for v in PUMA_Q]))
    Q = puma.module.solve(T, limits=False)
    labels = [branch_label(puma, q) for q in Q]
    assert len(Q) == 8 and len(set(labels)) == 8, labels
    assert all(label.startswith("shoulder ") and ", elbow " in label and ", wrist " in label for label in labels)
    T = planar.fk([0.3, 0.9, -0.6])
    assert sorted(branch_label(planar, q) for q in planar.module.solve(T)) == ["elbow down", "elbow up"]
    assert is_planar(planar, [np.array([0.3, 0.9, -0.6])])
    assert not is_planar(puma, [np.zeros(6)])


def test_path_points():
    start = np.array([1.0, 0.0, 0.0])
    line = path_points("line:0,0,0:1,2,3", start, 4, 1.0)
    assert np.allclose(line[0], 0) and np.allclose(line[-1], [1, 2, 3]) and len(line) == 4
    circle = path_points("circle:0,0,0:0.5:z", start, 8, 1.0)
    assert np.allclose(circle[0], [0.5, 0, 0])  # starts at the point nearest the start
    assert np.allclose(np.linalg.norm(circle, axis=1), 0.5) and np.allclose(circle[:, 2], 0)
    around = path_points(None, start, 6, 1.0)
    assert np.allclose(around[0], start) and math.isclose(float(np.ptp(around[:, 0])), 0.5)
