"""Batch forms: `Robot.fk` over `(N, m)` lengths and `cdpr.sag` over arrays, in parallel
without the GIL, equal (bit for bit) to one call per row and to the `cdpr` command line."""

from __future__ import annotations

import json

import numpy as np
import pytest

import cdpr

from support import assert_releases_the_gil, needs_cli, run_cli


@pytest.fixture(scope="module")
def tho8() -> cdpr.Robot:
    return cdpr.Robot.load("tho8")


def random_poses(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    p = np.zeros((n, 6))
    p[:, 0] = rng.uniform(-0.8, 0.8, n)
    p[:, 1] = rng.uniform(-0.8, 0.8, n)
    p[:, 2] = rng.uniform(0.7, 1.5, n)
    p[:, 3:] = rng.uniform(-0.03, 0.03, (n, 3))
    return p


def lengths_of(robot: cdpr.Robot, poses: np.ndarray, cable: str) -> np.ndarray:
    sol = robot.ik(poses, cable=cable, coupling="coupled" if cable != "straight" else "decoupled")
    assert (sol.status == "ok").all()
    return sol.length_m


@pytest.mark.parametrize("cable", ["straight", "catenary", "elastic-catenary"])
def test_fk_batch_equals_one_call_per_row(tho8, cable):
    poses = random_poses(12, seed=5)
    lengths = lengths_of(tho8, poses, cable)
    b = tho8.fk(lengths, cable=cable)
    m = 0 if cable == "straight" else 8
    assert b.pose.shape == (12, 6) and b.status.shape == (12,) and b.H_n.shape == (12, m)
    assert b.residual.shape == (12,) and b.iterations.shape == (12,)
    assert b.message == [None] * 12
    assert (b.status == "converged").all()
    np.testing.assert_allclose(b.pose, poses, atol=1e-6)
    for i in range(12):
        one = tho8.fk(lengths[i], cable=cable)
        np.testing.assert_array_equal(b.pose[i], one.pose)
        assert b.status[i] == one.status
        assert b.residual[i] == one.residual and b.iterations[i] == one.iterations
        for k in ["H_n", "V_n", "tension_n", "chord_m", "sag_correction_m"]:
            np.testing.assert_array_equal(getattr(b, k)[i], getattr(one, k))


def test_fk_batch_guesses_and_bad_rows(tho8):
    poses = random_poses(4, seed=9)
    lengths = lengths_of(tho8, poses, "straight")
    lengths[2, 3] = np.nan
    guess = poses + 0.01
    guess[1, 5] = np.inf
    b = tho8.fk(lengths, guess=guess)
    assert list(b.status) == ["converged", "error", "error", "converged"]
    assert b.message[1] == "guess=: value 6 `inf` is not finite"
    assert b.message[2] == "lengths=: value 4 `NaN` is not finite"
    assert np.isnan(b.pose[1]).all() and np.isnan(b.residual[2])
    np.testing.assert_array_equal(b.pose[3], tho8.fk(lengths[3], guess=guess[3]).pose)
    # one guess for every row
    shared = tho8.fk(lengths[[0, 3]], guess=poses[0])
    np.testing.assert_array_equal(shared.pose[1], tho8.fk(lengths[3], guess=poses[0]).pose)
    with pytest.raises(cdpr.Error, match=r"guess=: expected shape \(6,\) or \(4, 6\), got shape \(3, 6\)"):
        tho8.fk(lengths, guess=guess[:3])
    with pytest.raises(cdpr.Error, match=r"lengths=: expected an array of shape \(N, 8\) or \(8,\), got shape \(4, 3\)"):
        tho8.fk(lengths[:, :3])
    # a bad single set of lengths raises (as `cdpr fk` exits with a usage error)
    with pytest.raises(cdpr.Error, match="lengths=: value 4 `NaN` is not finite"):
        tho8.fk(lengths[2])


@needs_cli
@pytest.mark.parametrize("cable", ["straight", "elastic-catenary"])
def test_fk_batch_equals_cli(tho8, cable):
    lengths = lengths_of(tho8, random_poses(3, seed=2), cable)
    b = tho8.fk(lengths, cable=cable, payload_kg=2.0)
    for i, row in enumerate(lengths):
        text = ",".join(repr(float(x)) for x in row)
        r = json.loads(run_cli("fk", "tho8", "--lengths", text, "--cable", cable, "--payload-kg", "2",
                               "--format", "json").stdout)
        np.testing.assert_array_equal(b.pose[i], r["pose"])
        assert b.status[i] == r["status"] and b.residual[i] == r["residual"]
        assert b.iterations[i] == r["iterations"]
        if cable != "straight":
            np.testing.assert_array_equal(b.tension_n[i], [c["tension_n"] for c in r["cables"]])


def test_fk_batch_releases_the_gil(tho8):
    lengths = lengths_of(tho8, random_poses(400, seed=4), "elastic-catenary")
    assert_releases_the_gil(lambda: tho8.fk(lengths, cable="elastic-catenary"))


@needs_cli
@pytest.mark.parametrize("model", ["catenary", "elastic-catenary"])
def test_sag_arrays_equal_cli_input_file(tmp_path, model):
    """`cdpr.sag` over arrays (a diameter column) = `cdpr sag --input FILE`, bit for bit."""
    rng = np.random.default_rng(11)
    n = 300
    x, z = rng.uniform(0.3, 8.0, n), rng.uniform(-5.0, 2.0, n)
    t, d = rng.uniform(20.0, 900.0, n), rng.uniform(0.002, 0.008, n)
    d[7] = -0.001  # a bad row: a per-row error on both sides
    f = tmp_path / "cables.csv"
    np.savetxt(f, np.column_stack([x, z, t, d]), delimiter=",", fmt="%.17g",
               header="horizontal_m,vertical_m,tension_n,diameter_m", comments="")
    rows = [json.loads(line) for line in run_cli("sag", "--input", str(f), "--model", model,
                                                 "--format", "jsonl").stdout.splitlines()]
    r = cdpr.sag(x, z, t, diameter_m=d, model=model)
    assert len(rows) == n
    assert list(r.status) == [row["status"] for row in rows]
    assert r.message[7] == rows[7]["message"]
    ok = r.status == "ok"
    for k in ["H_n", "V_n", "chord_m", "length_m", "arc_length_m", "sag_correction_m",
              "elongation_m", "max_deflection_m", "tension_anchor_n"]:
        cli = np.array([row[k] if row[k] is not None else np.nan for row in rows], dtype=float)
        np.testing.assert_array_equal(r[k][ok], cli[ok], err_msg=k)
    np.testing.assert_array_equal(r.iterations[ok], [row["iterations"] for row in rows if row["status"] == "ok"])
