"""Kinematics: robots, FK, Jacobian and IK against `armcal fk` / `armcal ik` and against FK itself."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import armcal
from conftest import TOL, assert_close, run_cli


def test_fk_equals_cli():
    q = [0.1, 0.2, 0.3, 0.4, 0.5]
    cli = json.loads(run_cli("fk", "--json", "-", "--", *q).stdout)
    r = armcal.robot_by_name("phantomx_reactor")
    assert_close(r.fk(np.array(q)), np.reshape(cli["base_T_ee"], (4, 4)), TOL, "base_T_ee")
    frames = r.fk_frames(np.array(q))
    assert len(frames) == 6
    assert_close(frames[-1], r.fk(np.array(q)), 0, "last frame")


def test_jacobian_against_finite_differences_of_fk():
    r = armcal.phantomx_reactor()
    q = np.array([0.3, -0.4, 0.9, 0.2, -1.1])
    J = r.jacobian(q)
    h = 1e-7
    for i in range(5):
        dq = np.zeros(5)
        dq[i] = h
        dp = (r.fk(q + dq)[:3, 3] - r.fk(q - dq)[:3, 3]) / (2 * h)
        assert_close(J[:3, i], dp, 1e-7, f"linear column {i}")


def test_ik_equals_cli_and_every_solution_reaches_the_target():
    p, a = [0.0334, -0.1908, 0.1834], [0.33983, -0.94049, 0]
    cli = json.loads(run_cli("ik", "--position", *p, "--approach", *a, "--all", "--json", "-").stdout)
    r = armcal.phantomx_reactor()
    ik = r.ik(position=np.array(p), approach=np.array(a))
    assert ik.method == "closed form" and len(ik.solutions) == len(cli["solutions"]) >= 2
    for s, c in zip(ik.solutions, cli["solutions"]):
        assert_close(s.q, c["q"], TOL, "q")
        assert s.branch == c["branch"]
        assert np.linalg.norm(r.fk(s.q)[:3, 3] - p) < 1e-12
    assert len(ik.other_branch) == len(cli["other_branch"])


def test_ik_of_a_full_pose_recovers_the_configuration():
    r = armcal.phantomx_reactor()
    q = np.array([0.4, 0.3, 0.8, -0.5, 0.7])
    ik = r.ik(r.fk(q))
    assert ik.reachable(1e-9, 1e-9)
    assert min(np.max(np.abs(s.q - q)) for s in ik.solutions) < 1e-9
    num = r.ik(r.fk(q), numeric=True, q_reference=q + 0.05)
    assert num.method == "numeric" and num.converged
    assert np.linalg.norm(r.fk(num.solutions[0].q)[:3, 3] - r.fk(q)[:3, 3]) < 1e-9


def test_refined_idealisation_equals_cli(tmp_path: Path):
    # A Reactor with its twists a little off, as identification leaves them: outside the class.
    r = armcal.phantomx_reactor()
    joints = r.joints
    for i, d in enumerate([0.004, -0.003, 0.002, -0.005]):
        joints[i].alpha += d
    r.joints = joints
    armcal.save_robot(str(tmp_path / "near.yaml"), r)
    r = armcal.load_robot(str(tmp_path / "near.yaml"))
    q = np.array([0.3, 1.1, -0.6, -0.4, 0.2])
    T = r.fk(q)
    htm = [f"{v:.17g}" for v in T.reshape(-1)]
    cli = json.loads(run_cli("ik", "--robot", tmp_path / "near.yaml", "--refine-idealised", "--htm", *htm,
                             "--tolerance", 1, "--angle-tolerance-deg", 180, "--json", "-").stdout)
    ik = r.ik(T, refine_idealised=True)
    assert ik.method == "refined closed form" and cli["method"].startswith("refined closed form")
    assert len(ik.solutions) == len(cli["solutions"]) >= 1
    for s, c in zip(ik.solutions, cli["solutions"]):
        assert_close(s.q, c["q"], TOL, "q")
        assert s.branch == c["branch"]
    assert min(np.max(np.abs(s.q - q)) for s in ik.solutions) < 1e-7
    assert r.ik(T).method == "numeric"  # without the option: one numeric solution, as before


def test_robot_files_round_trip(tmp_path: Path):
    r = armcal.phantomx_reactor()
    armcal.save_robot(str(tmp_path / "r.yaml"), r)
    back = armcal.load_robot(str(tmp_path / "r.yaml"))
    assert_close(back.dh_parameters(), r.dh_parameters(), 1e-15, "DH")
    assert "phantomx_reactor" in armcal.robot_preset_names()


def test_kinematics_bad_input_gives_the_cli_message():
    r = armcal.phantomx_reactor()
    with pytest.raises(ValueError) as e:
        r.fk(np.zeros(3))
    cli = run_cli("fk", "--", 0, 0, 0, check=False)
    assert cli.returncode == 2 and "5" in str(e.value)
    with pytest.raises(ValueError, match="not a rotation"):
        r.ik(np.diag([1.0, 2.0, 1.0, 1.0]))
    with pytest.raises(armcal.InputError, match="no such file|robot"):
        armcal.load_robot("/nonexistent/robot.yaml")
