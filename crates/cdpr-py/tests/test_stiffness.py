"""`cdpr.stiffness`: shapes, statuses, K δx = δw, and agreement with `cdpr stiffness`."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import cdpr

REPO = Path(__file__).resolve().parents[3]
CLI = Path(os.environ.get("CDPR_CLI", REPO / "target" / "release" / "cdpr"))


def test_shapes_statuses_and_compliance():
    robot = cdpr.Robot.load("tho8")
    poses = np.array(
        [
            [0.1, -0.2, 1.0, 0.01, 0.02, -0.03],
            [2.4, 0.0, 0.2, 0.0, 0.0, 0.0],
            [np.nan, 0.0, 1.0, 0.0, 0.0, 0.0],
        ]
    )
    dw = np.array([0.0, 0.0, -100.0, 2.0, 0.0, 0.0])
    r = cdpr.stiffness(robot, poses, wrench=dw)
    assert len(r) == 3
    assert list(r.status) == ["ok", "infeasible", "error"]
    assert r.stiffness_matrix.shape == (3, 6, 6)
    assert r.length_m.shape == (3, 8)
    assert r.natural_frequencies_hz.shape == (3, 6)
    assert np.all(np.diff(r.natural_frequencies_hz[0]) >= 0)
    k = r.stiffness_matrix[0]
    np.testing.assert_allclose(k @ r.compliance_displacement[0], dw, atol=1e-8)
    assert np.isnan(r.stiffness_matrix[1]).all() and r.message[1]
    assert r.cable_model == "elastic-catenary" and r.coupling == "coupled"
    assert cdpr.stiffness(robot, poses[0]).compliance_displacement is None
    method = robot.stiffness(poses, wrench=dw)
    np.testing.assert_array_equal(method.stiffness_matrix, r.stiffness_matrix)
    np.testing.assert_array_equal(method.compliance_displacement, r.compliance_displacement)
    assert list(method.status) == list(r.status)
    planar = cdpr.stiffness(cdpr.Robot.load("planar4"), [0.1, 0, 1.1, 0, 0.05, 0], cable="elastic")
    assert planar.stiffness_matrix.shape == (1, 3, 3)


def test_bad_options_raise_the_shared_parser_message():
    robot = cdpr.Robot.load("tho8")
    with pytest.raises(cdpr.Error, match="rigid"):
        cdpr.stiffness(robot, [0, 0, 1, 0, 0, 0], cable="straight")
    with pytest.raises(cdpr.Error, match="coupling="):
        cdpr.stiffness(robot, [0, 0, 1, 0, 0, 0], coupling="loose")
    with pytest.raises(cdpr.Error, match="wrench="):
        cdpr.stiffness(robot, [0, 0, 1, 0, 0, 0], wrench=[1, 2])


@pytest.mark.skipif(not CLI.is_file(), reason="cdpr CLI binary not built")
def test_matches_the_command_line():
    pose = [0.3, 0.1, 1.2, 0.0, 0.02, -0.01]
    out = subprocess.run(
        [str(CLI), "stiffness", "tho8", "--pose=" + ",".join(map(str, pose)), "--format", "json"],
        capture_output=True,
        text=True,
        check=True,
    )
    cli = json.loads(out.stdout)
    r = cdpr.stiffness(cdpr.Robot.load("tho8"), pose)
    np.testing.assert_array_equal(r.stiffness_matrix[0], np.array(cli["stiffness_matrix"]))
    np.testing.assert_array_equal(r.natural_frequencies_hz[0], cli["natural_frequencies_hz"])
    np.testing.assert_array_equal(r.length_m[0], cli["length_m"])
