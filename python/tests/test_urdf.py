"""URDF robots from Python: load/save, FK against the CLI, numeric IK, Jacobian."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

import armcal
from conftest import TOL, assert_close, run_cli


def test_urdf_round_trip_and_fk_equals_cli(tmp_path: Path):
    ur = armcal.ur5e()
    path = tmp_path / "ur5e.urdf"
    armcal.save_urdf(str(path), ur)
    assert armcal.looks_like_urdf(str(path))
    back = armcal.load_robot(str(path))
    assert not back.is_dh() and back.dof == ur.dof
    q = np.linspace(-0.9, 1.1, ur.dof)
    assert_close(back.fk(q), ur.fk(q), 1e-12, "URDF round trip")
    cli = json.loads(run_cli("fk", "--robot", path, "--json", "-", "--", *q).stdout)
    assert_close(back.fk(q), np.reshape(cli["base_T_ee"], (4, 4)), TOL, "fk vs CLI")


def test_urdf_numeric_ik_and_jacobian():
    ur = armcal.ur5e()
    q = np.linspace(-0.7, 0.9, ur.dof)
    ik = ur.ik(ur.fk(q), q_reference=q + 0.05)
    assert ik.method == "numeric" and ik.converged
    assert np.linalg.norm(ur.fk(ik.solutions[0].q)[:3, 3] - ur.fk(q)[:3, 3]) < 1e-9
    J = ur.jacobian(q)
    h = 1e-7
    for i in range(ur.dof):
        dq = np.zeros(ur.dof)
        dq[i] = h
        assert_close(J[:3, i], (ur.fk(q + dq)[:3, 3] - ur.fk(q - dq)[:3, 3]) / (2 * h), 1e-7, f"column {i}")


def test_dh_robot_as_urdf_keeps_its_kinematics():
    r = armcal.phantomx_reactor()
    back = armcal.robot_from_urdf(armcal.robot_urdf(r))
    q = np.array([0.3, -0.2, 0.5, 0.1, -0.4])
    assert_close(back.fk(q), r.fk(q), 1e-12, "DH → URDF")
