"""Tests of `Robot.calibrate` (SPEC §7.6) in the installed `cdpr` module.

The robot "as built" is tho8 with winch zero offsets and shifted anchors; its measurements
are made with the module itself: commands from the true robot's coupled sag IK, the pose
where the true robot settles (sagging forward kinematics), plus tracker noise.
"""

from __future__ import annotations

import numpy as np
import pytest

import cdpr

OFFSETS = [0.012, -0.018, 0.007, 0.015, -0.004, -0.011, 0.019, -0.009]
SHIFT = [0.004, -0.003, 0.002]


def truth() -> cdpr.Robot:
    text = cdpr.Robot.load("tho8").to_toml()
    parts = text.split("[[cables]]\n")
    head, cables = parts[0], parts[1:]
    out = [head]
    for k, c in enumerate(cables):
        lines = c.splitlines()
        for i, line in enumerate(lines):
            if line.startswith("anchor_m = "):
                a = [float(v) for v in line[len("anchor_m = [") : -1].split(",")]
                if k == 2:
                    a = [a[j] + SHIFT[j] for j in range(3)]
                lines[i] = "anchor_m = [" + ", ".join(repr(v) for v in a) + "]"
        lines.append(f"length_offset_m = {OFFSETS[k]!r}")
        out.append("\n".join(lines) + "\n")
    return cdpr.Robot.from_toml("[[cables]]\n".join(out), "truth.toml")


def measurements(robot: cdpr.Robot, n: int, seed: int = 1) -> np.ndarray:
    rng = np.random.default_rng(seed)
    poses = np.column_stack(
        [
            rng.uniform(-1.2, 1.2, n),
            rng.uniform(-1.2, 1.2, n),
            rng.uniform(0.6, 1.6, n),
            rng.uniform(-0.05, 0.05, (n, 3)),
        ]
    )
    ik = robot.ik(poses, tension_ref="mid", cable="elastic-catenary", coupling="coupled")
    assert all(str(s) == "ok" for s in ik.status)
    rows = []
    for pose, lengths in zip(poses, ik.length_m):
        fk = robot.fk(lengths, cable="elastic-catenary", guess=pose)
        assert fk.status == "converged"
        measured = fk.pose + np.concatenate([rng.normal(0, 1e-4, 3), rng.normal(0, 2e-4, 3)])
        rows.append(np.concatenate([lengths, measured]))
    return np.array(rows)


def test_calibrate_recovers_offsets_and_anchors():
    meas = measurements(truth(), 40)
    nominal = cdpr.Robot.load("tho8")
    calibrated, report = nominal.calibrate(meas, holdout_fraction=0.25)
    assert isinstance(calibrated, cdpr.Robot)
    assert report["status"] == "converged"
    assert report["parameter_count"] == 32
    assert report["rms_residual_m"]["before"] > 5e-3
    assert report["rms_residual_m"]["after"] < 3e-4
    assert report["holdout"]["rms_position_m"]["after"] < 4e-4
    by_name = {p["name"]: p for p in report["parameters"]}
    for k, off in enumerate(OFFSETS):
        p = by_name[f"cables[{k}].length_offset_m"]
        assert abs(p["value"] - off) < 5 * p["std"], (k, p, off)
    a = by_name["cables[2].anchor_m.x"]
    assert abs(a["value"] - (2.25 + SHIFT[0])) < 5 * a["std"]
    # The calibrated robot carries the estimates and round-trips through TOML.
    assert "length_offset_m" in calibrated.to_toml()
    again = cdpr.Robot.from_toml(calibrated.to_toml())
    assert again.to_toml() == calibrated.to_toml()


def test_calibrate_options_and_errors():
    meas = measurements(truth(), 12, seed=2)
    nominal = cdpr.Robot.load("tho8")
    payload = np.column_stack([meas, np.zeros(len(meas))])
    _, report = nominal.calibrate(
        payload, params=["length-offsets", "linear-density"], cable="straight"
    )
    assert report["identified"] == 8
    assert any("does not use it" in d["description"] for d in report["unidentifiable"])
    with pytest.raises(cdpr.Error, match="distinct"):
        nominal.calibrate(meas[:3])
    with pytest.raises(cdpr.Error, match="params"):
        nominal.calibrate(meas, params="anchors,pulleys")
    with pytest.raises(cdpr.Error, match="shape"):
        nominal.calibrate(meas[:, :10])
    bad = meas.copy()
    bad[4, 0] = -1.0
    with pytest.raises(cdpr.Error, match="row 4"):
        nominal.calibrate(bad)
