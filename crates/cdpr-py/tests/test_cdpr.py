"""Tests of the installed `cdpr` Python module (build it first: see run_tests.sh).

Where the `cdpr` command-line binary is available (``$CDPR_CLI``, or ``target/release/cdpr``
of this repository), results and error messages are compared with it; otherwise those tests
are skipped.
"""

from __future__ import annotations

import json
from pathlib import Path
import os
import subprocess
import sys

import numpy as np
import pytest

import cdpr

from support import REPO, as_python, assert_releases_the_gil, cli_error, needs_cli, run_cli


def test_as_python():
    assert as_python("--tension-ref: expected min") == "tension_ref=: expected min"
    assert as_python("--cable cspa:a/b.json: the model was trained with --tension qpa (and its reference)") == \
        "cable='cspa:a/b.json': the model was trained with tension='qpa' (and its reference)"
    assert as_python("--wrench, --wrench-box and --payload-kg apply to --criterion wfw only") == \
        "wrench=, wrench_box= and payload_kg= apply to criterion='wfw' only"


@pytest.fixture(scope="module")
def tho8() -> cdpr.Robot:
    return cdpr.Robot.load("tho8")


# Poses: feasible ones on a circle, one above the anchors, one with a NaN, one with the wrong
# orientation range for nothing in particular (large tilt: infeasible tensions).
def circle_poses(n: int, radius: float = 0.8, z: float = 1.0) -> np.ndarray:
    t = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    p = np.zeros((n, 6))
    p[:, 0] = radius * np.cos(t)
    p[:, 1] = radius * np.sin(t)
    p[:, 2] = z
    return p


MIXED = np.vstack(
    [
        circle_poses(5),
        [[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]],
        [[0.0, 0.0, 1.0, 0.9, 0.0, 0.0]],  # large tilt
        [[2.4, 2.4, 0.2, 0.0, 0.0, 0.0]],  # corner, low: infeasible
        [[0.0, 0.0, np.nan, 0.0, 0.0, 0.0]],  # error
    ]
)

PER_CABLE = [
    "chord_m",
    "length_m",
    "arc_length_m",
    "sag_correction_m",
    "elongation_m",
    "max_deflection_m",
    "tension_n",
    "tension_anchor_n",
]


# --------------------------------------------------------------------------- robots


def test_builtin_robots_listed():
    names = cdpr.robots()
    assert {"tho8", "large16", "planar4", "camera4"} <= set(names)


def test_robot_attributes(tho8):
    assert tho8.name == "tho8"
    assert tho8.cable_count == 8
    assert tho8.dof == 6
    assert tho8.motion == "3R3T"
    assert tho8.mass_kg == 80.0
    a, b = tho8.anchors_m, tho8.attachments_m
    assert a.shape == (8, 3) and b.shape == (8, 3)
    assert a.dtype == np.float64
    # SPEC §2
    np.testing.assert_array_equal(a[0], [-2.5, -2.25, 4.0])
    np.testing.assert_array_equal(a[5], [2.25, 2.5, 4.0])
    np.testing.assert_array_equal(b[1], [0.3, -0.3, -0.2])
    np.testing.assert_array_equal(tho8.tension_min_n, np.full(8, 50.0))
    np.testing.assert_array_equal(tho8.tension_max_n, np.full(8, 1000.0))
    np.testing.assert_array_equal(tho8.diameters_m, np.full(8, 0.005))


def test_robot_toml_round_trip(tmp_path, tho8):
    text = tho8.to_toml()
    again = cdpr.Robot.from_toml(text)
    np.testing.assert_array_equal(again.anchors_m, tho8.anchors_m)
    f = tmp_path / "copy.toml"
    f.write_text(text)
    loaded = cdpr.Robot.load(str(f))
    assert loaded.name == "tho8"
    np.testing.assert_array_equal(loaded.attachments_m, tho8.attachments_m)


def test_load_unknown_robot_raises():
    with pytest.raises(cdpr.Error) as e:
        cdpr.Robot.load("no-such-robot")
    assert isinstance(e.value, ValueError)
    assert "no-such-robot" in str(e.value)


@needs_cli
def test_load_errors_match_cli(tmp_path):
    assert issubclass(cdpr.Error, ValueError)
    bad = tmp_path / "bad.toml"
    bad.write_text(cdpr.Robot.load("tho8").to_toml().replace("mass_kg = 80", "mass_kg = -1"))
    for arg in ["no-such-robot", str(bad)]:
        with pytest.raises(cdpr.Error) as e:
            cdpr.Robot.load(arg)
        assert str(e.value) == cli_error("show", arg)


# --------------------------------------------------------------------------- ik


def test_ik_shapes_and_dtypes(tho8):
    sol = tho8.ik(circle_poses(7), cable="catenary")
    assert len(sol) == 7
    assert sol.status.shape == (7,)
    assert sol.status.dtype.kind == "U"
    assert list(sol.status) == ["ok"] * 7
    assert sol.ok.dtype == np.bool_ and sol.ok.all()
    for k in PER_CABLE:
        arr = getattr(sol, k)
        assert arr.shape == (7, 8), k
        assert arr.dtype == np.float64
    assert sol.pose.shape == (7, 6)
    assert sol.equilibrium_residual.shape == (7,)
    assert sol.iterations.shape == (7,)
    assert (sol.sag_correction_m > 0).all()
    assert sol.tension_method == "qpa" and sol.cable_model == "catenary"
    assert sol.coupling == "decoupled"


def test_ik_single_pose_and_list_input(tho8):
    one = tho8.ik([0.1, 0.0, 1.0, 0.0, 0.0, 0.0], cable="elastic-catenary")
    assert one.length_m.shape == (1, 8)
    many = tho8.ik(np.array([[0.1, 0.0, 1.0, 0.0, 0.0, 0.0]] * 3), cable="elastic-catenary")
    np.testing.assert_array_equal(many.length_m, np.repeat(one.length_m, 3, axis=0))
    # integer arrays are cast
    ints = tho8.ik(np.array([0, 0, 1, 0, 0, 0]))
    assert ints.status[0] == "ok"


def test_ik_straight_lengths_are_chords(tho8):
    p = circle_poses(4)
    sol = tho8.ik(p)
    np.testing.assert_array_equal(sol.length_m, sol.chord_m)
    # chords from the geometry: |a_i - r - R b_i| with R = I
    expect = np.linalg.norm(
        tho8.anchors_m[None, :, :] - p[:, None, :3] - tho8.attachments_m[None, :, :], axis=2
    )
    np.testing.assert_allclose(sol.chord_m, expect, rtol=1e-14)
    np.testing.assert_array_equal(sol.sag_correction_m, 0.0)


def test_ik_nan_where_not_ok(tho8):
    sol = tho8.ik(MIXED, cable="elastic-catenary")
    status = list(sol.status)
    assert status[:6] == ["ok"] * 6
    assert status[8] == "error"
    assert "infeasible" in status[6:8]
    assert sol.message[8].startswith("pose: ")
    for i, s in enumerate(status):
        for k in PER_CABLE:
            row = getattr(sol, k)[i]
            if s == "ok":
                assert np.isfinite(row).all(), (i, k)
                assert sol.message[i] is None
            else:
                assert np.isnan(row).all(), (i, k)
                assert sol.message[i]


def test_ik_order_preserved_in_parallel(tho8):
    p = circle_poses(2000)
    sol = tho8.ik(p, cable="elastic-catenary")
    rev = tho8.ik(p[::-1].copy(), cable="elastic-catenary")
    np.testing.assert_array_equal(sol.length_m, rev.length_m[::-1])
    np.testing.assert_array_equal(sol.pose, p)


def test_ik_tension_ref_forms(tho8):
    p = circle_poses(3)
    mid = tho8.ik(p, tension_ref="mid")
    given = tho8.ik(p, tension_ref=np.full(8, 525.0))
    text = tho8.ik(p, tension_ref=",".join(["525"] * 8))
    np.testing.assert_array_equal(mid.tension_n, given.tension_n)
    np.testing.assert_array_equal(mid.tension_n, text.tension_n)
    low = tho8.ik(p)
    assert (mid.tension_n.sum(axis=1) > low.tension_n.sum(axis=1)).all()


def test_ik_payload_raises_tensions(tho8):
    p = circle_poses(3)
    a = tho8.ik(p, tension="dsa")
    b = tho8.ik(p, tension="dsa", payload_kg=20.0)
    assert (b.tension_n.sum(axis=1) > a.tension_n.sum(axis=1)).all()


IK_CASES = [
    dict(),
    dict(tension="qpa", tension_ref="mid", cable="elastic-catenary"),
    dict(tension="dsa", cable="catenary"),
    dict(tension="icf", cable="elastic"),
    dict(tension="qpa", cable="elastic-catenary", coupling="coupled"),
    dict(tension="qpa", cable="catenary", payload_kg=15.0, wrench=[5, 0, 0, 0, 0, 1]),
]


def cli_flags(kw: dict) -> list[str]:
    out = []
    for k, v in kw.items():
        if k == "wrench":
            v = ",".join(str(x) for x in v)
        out.append(f"--{k.replace('_', '-')}={v}")
    return out


def assert_rows_equal(sol, i, r, rtol=0.0, atol=0.0):
    """Row `i` of an IkSolution against one CLI JSON object."""
    assert sol.status[i] == r["status"], (i, r.get("message"))
    assert sol.message[i] == r.get("message")
    assert sol.tension_method == r["tension_method"]
    assert sol.cable_model == r["cable_model"]
    assert sol.coupling == r["coupling"]
    if r["status"] != "ok":
        return
    np.testing.assert_allclose(sol.equilibrium_residual[i], r["equilibrium_residual"],
                               rtol=max(rtol, 1e-9), atol=1e-12)
    for k in PER_CABLE:
        cli = np.array([c[k] for c in r["cables"]], dtype=float)
        np.testing.assert_allclose(getattr(sol, k)[i], cli, rtol=rtol, atol=atol, err_msg=k)


@needs_cli
@pytest.mark.parametrize("kw", IK_CASES, ids=lambda kw: ",".join(f"{k}={v}" for k, v in kw.items()) or "defaults")
def test_ik_equals_cli_json_per_pose(tho8, kw):
    """One pose per call on both sides (cold solvers): the same numbers, bit for bit."""
    for pose in MIXED[:-1]:  # the CLI refuses a NaN in --pose (usage error), tested below
        text = ",".join(repr(float(v)) for v in pose)
        r = json.loads(run_cli("ik", "tho8", f"--pose={text}", "--format", "json", *cli_flags(kw)).stdout)
        sol = tho8.ik(pose, **kw)
        np.testing.assert_array_equal(sol.pose[0], r["pose"])
        assert_rows_equal(sol, 0, r)


@needs_cli
@pytest.mark.parametrize("kw", IK_CASES, ids=lambda kw: ",".join(f"{k}={v}" for k, v in kw.items()) or "defaults")
def test_ik_equals_cli_jsonl_batch(tmp_path, tho8, kw):
    """A file of poses through both batch pipelines (each pose cold-started)."""
    f = tmp_path / "poses.csv"
    np.savetxt(f, MIXED, delimiter=",", header="x,y,z,rx,ry,rz", comments="", fmt="%.17g")
    out = run_cli("ik", "tho8", "--poses", str(f), "--format", "jsonl", *cli_flags(kw)).stdout
    rows = [json.loads(line) for line in out.splitlines()]
    sol = tho8.ik(MIXED, **kw)
    assert len(rows) == len(sol) == len(MIXED)
    for i, r in enumerate(rows):
        if r["status"] == "error":  # the CLI's CSV reader words a NaN cell its own way
            assert sol.status[i] == "error" and "`z`" in r["message"] and "`z`" in sol.message[i]
            continue
        assert_rows_equal(sol, i, r)


def test_ik_batch_independent_of_thread_count(tmp_path, tho8):
    """Results depend on the input only: a one-thread process gives the same bits."""
    p = circle_poses(3000, radius=1.1)
    script = (
        "import sys, numpy as np, cdpr\n"
        "p = np.load(sys.argv[1])\n"
        "s = cdpr.Robot.load('tho8').ik(p, tension='dsa', cable='elastic-catenary')\n"
        "np.save(sys.argv[2], np.stack([s.length_m, s.tension_n]))\n"
    )
    np.save(tmp_path / "p.npy", p)
    env = dict(os.environ, RAYON_NUM_THREADS="1")
    subprocess.run([sys.executable, "-c", script, str(tmp_path / "p.npy"), str(tmp_path / "o.npy")],
                   check=True, env=env, timeout=600)
    one = np.load(tmp_path / "o.npy")
    s = tho8.ik(p, tension="dsa", cable="elastic-catenary")
    np.testing.assert_array_equal(one[0], s.length_m)
    np.testing.assert_array_equal(one[1], s.tension_n)


def test_ik_bad_options_raise(tho8):
    p = circle_poses(2)
    cases = [
        (dict(tension="foo"), "tension=: unknown tension method `foo` (expected dsa, qpa, cf, fcdf or icf)"),
        (dict(cable="rope"), "cable=: unknown cable model `rope` (expected straight, elastic, catenary, elastic-catenary, icspa:FILE or cspa:FILE)"),
        (dict(coupling="tight"), "coupling=: unknown value `tight` (expected decoupled or coupled)"),
        (dict(tension_ref=[1.0, 2.0]), "tension_ref=: expected min, mid or 8 comma-separated tensions, got 2 values"),
        (dict(tension_ref="low"), "tension_ref=: value 1 `low` is not a number"),
        (dict(payload_kg=-1.0), "payload_kg=: must be a finite number ≥ 0, got -1"),
        (dict(wrench=[1, 2, 3]), "wrench=: expected 6 comma-separated numbers, got 3"),
        (dict(wrench=np.zeros((2, 3))), "wrench=: expected a sequence of numbers, got shape (2, 3)"),
    ]
    for kw, msg in cases:
        with pytest.raises(cdpr.Error) as e:
            tho8.ik(p, **kw)
        assert str(e.value) == msg, kw
        assert isinstance(e.value, ValueError)
    with pytest.raises(ValueError, match=r"poses=: expected an array of shape \(N, 6\) or \(6,\), got shape \(3, 5\)"):
        tho8.ik(np.zeros((3, 5)))


@needs_cli
def test_ik_error_messages_equal_cli(tho8):
    pose = "--pose=0,0,1,0,0,0"
    same = [
        (dict(cable="rope"), ["--cable", "rope"]),
        (dict(coupling="tight"), ["--coupling", "tight"]),
        (dict(tension_ref=[1.0, 2.0]), ["--tension-ref", "1,2"]),
        (dict(tension_ref="low"), ["--tension-ref", "low"]),
        (dict(payload_kg=-1.0), ["--payload-kg=-1"]),
        (dict(wrench=[1, 2, 3]), ["--wrench", "1,2,3"]),
    ]
    for kw, flags in same:
        with pytest.raises(cdpr.Error) as e:
            tho8.ik(np.zeros(6) + [0, 0, 1, 0, 0, 0], **kw)
        assert str(e.value) == as_python(cli_error("ik", "tho8", pose, *flags)), kw
    # clap reports the tension method through its own frame; the reason is the same text
    with pytest.raises(cdpr.Error) as e:
        tho8.ik([0, 0, 1, 0, 0, 0], tension="foo")
    reason = str(e.value).split(": ", 1)[1]
    assert reason in cli_error("ik", "tho8", pose, "--tension", "foo")
    assert str(e.value).startswith("tension=: ")


def test_ik_releases_the_gil(tho8):
    """A batch runs without the GIL: the main thread keeps running Python meanwhile."""
    poses = circle_poses(80000)
    assert_releases_the_gil(lambda: tho8.ik(poses, cable="elastic-catenary"))


# --------------------------------------------------------------------------- fk


def test_fk_inverts_straight_ik(tho8):
    pose = np.array([0.3, -0.2, 1.1, 0.02, -0.01, 0.03])
    lengths = tho8.ik(pose).length_m[0]
    fk = tho8.fk(lengths)
    assert fk.pose.shape == (6,)
    assert fk.status == "converged"
    np.testing.assert_allclose(fk.pose, pose, atol=1e-9)
    assert fk.residual < 1e-9


def test_fk_sagging_inverts_coupled_ik(tho8):
    pose = np.array([0.2, 0.1, 1.0, 0.0, 0.0, 0.0])
    sol = tho8.ik(pose, cable="elastic-catenary", coupling="coupled")
    assert sol.status[0] == "ok"
    fk = tho8.fk(sol.length_m[0], cable="elastic-catenary")
    assert fk.status == "converged"
    np.testing.assert_allclose(fk.pose, pose, atol=1e-6)
    assert fk.H_n.shape == (8,) and fk.tension_n.shape == (8,)
    np.testing.assert_allclose(fk.tension_n, sol.tension_n[0], rtol=1e-4)


@needs_cli
def test_fk_equals_cli(tho8):
    lengths = tho8.ik([0.1, 0.0, 1.0, 0, 0, 0], cable="catenary").length_m[0]
    text = ",".join(repr(float(x)) for x in lengths)
    for cable in ["straight", "catenary"]:
        r = json.loads(run_cli("fk", "tho8", "--lengths", text, "--cable", cable, "--format", "json").stdout)
        fk = tho8.fk(lengths, cable=cable)
        assert fk.status == r["status"]
        np.testing.assert_allclose(fk.pose, r["pose"], rtol=1e-13, atol=1e-15)


def test_fk_ambiguous_carries_the_other_pose(tho8):
    """Lengths with two stable rest poses (tests/data/ambiguous_fk.toml): `ambiguous`, the
    other pose in `alternative_pose` (and every other in `alternative_poses`, as the CLI
    prints them), where Newton from it stays; a batch row carries the same, rows that are
    not ambiguous NaN (and no poses)."""
    path = Path(__file__).parent / "data" / "ambiguous_fk.toml"
    line = next(l for l in path.read_text().splitlines() if l.startswith("# lengths_m = "))
    lengths = np.array(json.loads(line.split("=", 1)[1]))
    robot = cdpr.Robot.load(str(path))
    fk = robot.fk(lengths, cable="catenary")
    assert fk.status == "ambiguous"
    other = fk.alternative_pose
    assert other.shape == (6,) and np.abs(other - fk.pose).max() > 1e-3
    # Every other rest pose, the first `alternative_pose` (as the CLI's `alternative_poses`).
    assert fk.alternative_poses.ndim == 2 and fk.alternative_poses.shape[1] == 6
    np.testing.assert_array_equal(fk.alternative_poses[0], other)
    cli = json.loads(run_cli("fk", str(path), "--lengths", ",".join(repr(float(x)) for x in lengths),
                             "--cable", "catenary", "--format", "json").stdout)
    np.testing.assert_array_equal(fk.alternative_poses, np.array(cli["alternative_poses"]))
    again = robot.fk(lengths, cable="catenary", guess=other)
    assert again.status == "converged" and again.alternative_pose is None
    assert again.alternative_poses.shape == (0, 6)
    np.testing.assert_allclose(again.pose, other, atol=1e-9)
    rows = robot.fk(np.stack([lengths, lengths]), cable="catenary")
    np.testing.assert_array_equal(rows.alternative_pose, np.stack([other, other]))
    assert len(rows.alternative_poses) == 2
    for per_row in rows.alternative_poses:
        np.testing.assert_array_equal(per_row, fk.alternative_poses)
    plain = tho8.fk(np.stack([tho8.ik([0.1, 0.0, 1.0, 0, 0, 0]).length_m[0]] * 2))
    assert plain.alternative_pose.shape == (2, 6) and np.isnan(plain.alternative_pose).all()
    assert [a.shape for a in plain.alternative_poses] == [(0, 6), (0, 6)]


def test_fk_spread_starts_agree_with_the_cli(tho8):
    """`spread_starts` is `cdpr fk --spread-starts`: the same status and pose; on tho8's
    lengths no second rest pose, so the default search's answer."""
    lengths = np.ravel(tho8.ik([0.1, 0.0, 1.0, 0, 0, 0], cable="catenary", coupling="coupled").length_m)
    text = ",".join(repr(float(v)) for v in lengths)
    fk = tho8.fk(lengths, cable="catenary", spread_starts=6)
    r = json.loads(run_cli("fk", "tho8", "--lengths", text, "--cable", "catenary",
                           "--spread-starts", "6", "--format", "json").stdout)
    assert fk.status == r["status"] == "converged"
    np.testing.assert_allclose(fk.pose, r["pose"], rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(fk.pose, tho8.fk(lengths, cable="catenary").pose, atol=1e-12)
    with pytest.raises(OverflowError):
        tho8.fk(lengths, cable="catenary", spread_starts=-1)
    with pytest.raises(cdpr.Error, match="spread_starts=: at most 10000"):
        tho8.fk(lengths, cable="catenary", spread_starts=10001)


def test_fk_bad_input(tho8):
    with pytest.raises(cdpr.Error, match="lengths=: robot tho8 has 8 cables, got 3 lengths"):
        tho8.fk([4.0, 4.0, 4.0])
    with pytest.raises(cdpr.Error, match="guess=: expected 6 comma-separated numbers, got 2"):
        tho8.fk(np.full(8, 4.0), guess=[0, 0])


# --------------------------------------------------------------------------- sag


def test_sag_vectorised_equals_scalar():
    rng = np.random.default_rng(7)
    x = rng.uniform(0.5, 6.0, 40)
    z = rng.uniform(-4.0, 1.0, 40)
    t = rng.uniform(60.0, 900.0, 40)
    for model in ["catenary", "elastic-catenary", "elastic", "straight"]:
        r = cdpr.sag(x, z, t, model=model)
        assert r.length_m.shape == (40,)
        assert (r.status == "ok").all()
        for i in range(0, 40, 7):
            s = cdpr.sag(float(x[i]), float(z[i]), float(t[i]), model=model)
            assert s.length_m.shape == ()
            for k in ["H_n", "V_n", "length_m", "sag_correction_m", "tension_anchor_n"]:
                assert r[k][i] == s[k], (model, k, i)


def test_sag_broadcasting_and_keys():
    r = cdpr.sag(np.array([[1.0], [2.0], [3.0]]), -1.0, np.array([100.0, 200.0, 300.0, 400.0]))
    assert r.status.shape == (3, 4)
    assert r.H_n.shape == (3, 4)
    assert set(["H_n", "V_n", "length_m", "sag_correction_m", "status"]) <= set(r.keys())
    assert "H_n" in r
    np.testing.assert_array_equal(r["sag_correction_m"], r.sag_correction_m)
    d = r.to_dict()
    np.testing.assert_array_equal(d["V_n"], r.V_n)
    # more tension, less sag
    assert (np.diff(r.sag_correction_m, axis=1) < 0).all()
    with pytest.raises(KeyError):
        r["nope"]
    with pytest.raises(ValueError, match="cannot be broadcast"):
        cdpr.sag(np.zeros(3), np.zeros(4), 100.0)


def test_sag_physics():
    # catenary tends to the straight cable as the tension grows
    r = cdpr.sag(3.0, -2.0, np.array([50.0, 500.0, 5000.0]))
    chord = np.hypot(3.0, 2.0)
    np.testing.assert_allclose(r.chord_m, chord, rtol=1e-15)
    assert (np.diff(r.sag_correction_m) < 0).all()
    assert r.sag_correction_m[-1] < 1e-5
    np.testing.assert_allclose(np.hypot(r.H_n, r.V_n), r.tension_n, rtol=1e-10)
    # dyneema is lighter: less sag at the same tension
    steel = cdpr.sag(3.0, -2.0, 100.0)
    dyneema = cdpr.sag(3.0, -2.0, 100.0, material="dyneema")
    assert dyneema.sag_correction_m < steel.sag_correction_m


def test_sag_statuses_and_errors():
    r = cdpr.sag([3.0, 3.0], [-2.0, -2.0], [100.0, 100.0], diameter_m=[0.005, -0.001])
    assert list(r.status) == ["ok", "error"]
    assert r.message == [None, "column `diameter_m`: must be positive, got -0.001"]
    assert np.isnan(r.length_m[1])
    with pytest.raises(cdpr.Error, match="material=: unknown material `gold` \\(expected steel or dyneema\\)"):
        cdpr.sag(3.0, -2.0, 100.0, material="gold")
    with pytest.raises(cdpr.Error, match="model=: unknown cable model `x`"):
        cdpr.sag(3.0, -2.0, 100.0, model="x")
    with pytest.raises(cdpr.Error, match="diameter_m=: must be a finite positive number, got -1"):
        cdpr.sag(3.0, -2.0, 100.0, diameter_m=-1.0)


@needs_cli
def test_sag_equals_cli():
    cases = [
        ([], {}),
        (["--model", "elastic-catenary", "--diameter-m", "0.004"], dict(model="elastic-catenary", diameter_m=0.004)),
        (["--linear-density-kg-per-m", "0.2"], dict(linear_density_kg_per_m=0.2)),
        (["--material", "dyneema", "--diameter-m", "0.006", "--model", "elastic-catenary"],
         dict(material="dyneema", diameter_m=0.006, model="elastic-catenary")),
    ]
    for flags, kw in cases:
        if "--diameter-m" not in flags and "--linear-density-kg-per-m" not in flags:
            flags = flags + ["--diameter-m", "0.005"]
        r = json.loads(
            run_cli("sag", "--horizontal-m", "3.5", "--vertical-m=-2.5", "--tension-n", "150",
                    "--format", "json", *flags).stdout
        )
        s = cdpr.sag(3.5, -2.5, 150.0, **kw)
        assert s.status == r["status"]
        for k in ["H_n", "V_n", "length_m", "arc_length_m", "sag_correction_m", "elongation_m",
                  "max_deflection_m", "tension_anchor_n"]:
            assert float(s[k]) == pytest.approx(r[k], rel=1e-13, abs=1e-15), (flags, k)
    for flags, kw, msg_flags in [
        ([], dict(material="gold"), ["--diameter-m", "0.005", "--material", "gold"]),
        ([], dict(diameter_m=-1.0), ["--diameter-m=-1"]),
    ]:
        with pytest.raises(cdpr.Error) as e:
            cdpr.sag(3.0, -2.0, 100.0, **kw)
        assert str(e.value) == as_python(cli_error("sag", "--horizontal-m", "3", "--vertical-m=-2",
                                                   "--tension-n", "100", *msg_flags))


def test_robot_sag_uses_robot_cable(tho8):
    a = tho8.sag(3.0, -2.0, [100.0, 200.0], cable_index=2, model="elastic-catenary")
    b = cdpr.sag(3.0, -2.0, [100.0, 200.0], diameter_m=0.005, model="elastic-catenary")
    np.testing.assert_array_equal(a.length_m, b.length_m)
    with pytest.raises(cdpr.Error, match="cable_index=: robot tho8 has 8 cables, got index 8"):
        tho8.sag(3.0, -2.0, 100.0, cable_index=8)


def test_sag_matches_ik_cable(tho8):
    """IK's per-cable sag equals the one-cable solver at the same plane coordinates."""
    pose = np.array([0.4, -0.3, 1.2, 0.0, 0.0, 0.0])
    sol = tho8.ik(pose, cable="catenary")
    pts = pose[:3] + tho8.attachments_m  # R = I
    d = pts - tho8.anchors_m
    r = tho8.sag(np.hypot(d[:, 0], d[:, 1]), d[:, 2], sol.tension_n[0], model="catenary")
    np.testing.assert_allclose(r.sag_correction_m, sol.sag_correction_m[0], rtol=1e-9)


# --------------------------------------------------------------------------- surrogate

MODEL = {
    "format": "anfis-takagi-sugeno",
    "version": 1,
    "inputs": [{"name": "x", "unit": "m", "min": 0.0, "max": 2.0}],
    "output": {"name": "y", "unit": "m", "min": 0.0, "max": 5.0},
    "normalization": "none",
    "input_scalers": [{"offset": 0.0, "scale": 1.0}],
    "output_scaler": {"offset": 0.0, "scale": 1.0},
    "layout": {"grid": {"mfs_per_input": [2]}},
    "membership": [[{"type": "gaussian", "c": 0.0, "sigma": 1.0},
                    {"type": "gaussian", "c": 2.0, "sigma": 1.0}]],
    "consequents": [[1.0, 0.0], [0.0, 5.0]],
    "training": None,
}


def test_surrogate_predicts_takagi_sugeno(tmp_path):
    f = tmp_path / "model.json"
    f.write_text(json.dumps(MODEL))
    s = cdpr.Surrogate.load(str(f))
    assert s.kind == "anfis" and s.n_inputs == 1 and s.n_outputs == 1
    assert s.input_names == ["x"] and s.robot is None
    x = np.linspace(-1.0, 3.0, 41)
    y = s.predict(x[:, None])
    w1 = np.exp(-x**2 / 2)
    w2 = np.exp(-(x - 2) ** 2 / 2)
    np.testing.assert_allclose(y, (w1 * x + w2 * 5.0) / (w1 + w2), rtol=1e-12)
    inside = s.in_domain(x[:, None])
    np.testing.assert_array_equal(inside, (x >= 0) & (x <= 2))
    np.testing.assert_array_equal(s.input_ranges, [[0.0, 2.0]])
    assert np.isnan(s.predict([[np.nan]]))[0]
    with pytest.raises(cdpr.Error, match=r"x=: expected an array of shape \(N, 1\)"):
        s.predict(np.zeros((3, 4)))


def test_surrogate_bad_file(tmp_path):
    missing = tmp_path / "missing.json"
    with pytest.raises(cdpr.Error, match="cannot read"):
        cdpr.Surrogate.load(str(missing))
    f = tmp_path / "bad.json"
    f.write_text(json.dumps({**MODEL, "format": "other"}))
    with pytest.raises(cdpr.Error) as e:
        cdpr.Surrogate.load(str(f))
    assert str(f) in str(e.value)


MODELS = REPO / "models"
needs_models = pytest.mark.skipif(not (MODELS / "icspa.json").is_file(), reason="no shipped models")


def icspa_inputs(n: int, seed: int = 3) -> np.ndarray:
    """Columns chord_m, vertical_m, tension_n, diameter_m inside the ICSPA domain."""
    rng = np.random.default_rng(seed)
    chord = rng.uniform(1.0, 8.0, n)
    slope = rng.uniform(-0.9, 0.6, n)
    return np.column_stack([chord, slope * chord, rng.uniform(100.0, 900.0, n), rng.uniform(0.003, 0.007, n)])


@needs_models
@pytest.mark.parametrize("name", ["icspa", "icspa-scaled"])
def test_shipped_icspa_against_trda(name):
    s = cdpr.Surrogate.load(str(MODELS / f"{name}.json"))
    assert s.kind == name and s.n_inputs == 4 and s.n_outputs == 1
    assert s.input_names == ["chord_m", "vertical_m", "tension_n", "diameter_m"]
    x = icspa_inputs(400)
    y = s.predict(x)
    assert y.shape == (400,)
    assert s.in_domain(x).all()
    chord, vert, tension, d = x.T
    horizontal = np.sqrt(chord**2 - vert**2)
    truth = cdpr.sag(horizontal, vert, tension, diameter_m=d, model="catenary")
    assert (truth.status == "ok").all()
    rmse = np.sqrt(np.mean((y - truth.sag_correction_m) ** 2))
    assert rmse < 1e-4, rmse  # SPEC §6: ICSPA RMSE ≤ 0.1 mm
    # outside the domain: still computed, flagged
    far = np.array([[30.0, 0.0, 100.0, 0.005]])
    assert not s.in_domain(far)[0] and np.isfinite(s.predict(far)[0])


@needs_models
@needs_cli
def test_surrogate_predict_equals_cli(tmp_path):
    for name, x in [("icspa.json", icspa_inputs(50)), ("cspa-tho8-qpa.json", circle_poses(20, 0.9))]:
        cols = "chord_m,vertical_m,tension_n,diameter_m" if name.startswith("icspa") else "x,y,z,rx,ry,rz"
        f = tmp_path / "in.csv"
        np.savetxt(f, x, delimiter=",", header=cols, comments="", fmt="%.17g")
        out = run_cli("predict", "--model", str(MODELS / name), "--input", str(f)).stdout
        data = np.genfromtxt(out.splitlines(), delimiter=",", names=True, dtype=None, encoding="utf-8")
        s = cdpr.Surrogate.load(str(MODELS / name))
        y = s.predict(x)
        if y.ndim == 1:
            np.testing.assert_array_equal(y, data["sag_correction_m"])
        else:
            assert y.shape == (20, 8)
            for i in range(8):
                np.testing.assert_array_equal(y[:, i], data[f"sag_correction_m_{i}"])
        np.testing.assert_array_equal(s.in_domain(x), data["in_domain"])


@needs_models
def test_ik_with_surrogate(tho8):
    model = MODELS / "icspa.json"
    p = circle_poses(30)
    sol = tho8.ik(p, cable=f"icspa:{model}")
    trda = tho8.ik(p, cable="catenary")
    assert sol.cable_model == "icspa"
    assert sol.in_domain.shape == (30,) and sol.in_domain.all()
    assert trda.in_domain is None
    np.testing.assert_allclose(sol.sag_correction_m, trda.sag_correction_m, atol=1e-5)
    np.testing.assert_array_equal(sol.length_m, sol.chord_m + sol.sag_correction_m)
    with pytest.raises(cdpr.Error, match="coupling='coupled' needs a physical cable model"):
        tho8.ik(p, cable=f"icspa:{model}", coupling="coupled")
    with pytest.raises(cdpr.Error, match="the file holds a icspa model"):
        tho8.ik(p, cable=f"cspa:{model}")


@needs_models
@needs_cli
def test_ik_surrogate_equals_cli(tho8):
    for kw in [dict(cable=f"icspa:{MODELS / 'icspa.json'}"),
               dict(cable=f"cspa:{MODELS / 'cspa-tho8-qpa.json'}"),
               dict(cable=f"cspa:{MODELS / 'cspa-tho8-dsa.json'}", tension="dsa")]:
        for pose in MIXED[:4]:
            text = ",".join(repr(float(v)) for v in pose)
            r = json.loads(run_cli("ik", "tho8", f"--pose={text}", "--format", "json", *cli_flags(kw)).stdout)
            sol = tho8.ik(pose, **kw)
            assert_rows_equal(sol, 0, r)
            assert bool(sol.in_domain[0]) == r["in_domain"]
    for kw, flags in [
        (dict(cable=f"cspa:{MODELS / 'cspa-tho8-qpa.json'}", tension="dsa"), []),
        (dict(cable=f"cspa:{MODELS / 'cspa-tho8-qpa.json'}", payload_kg=5.0), []),
        (dict(cable="icspa:"), []),
    ]:
        with pytest.raises(cdpr.Error) as e:
            tho8.ik([0, 0, 1, 0, 0, 0], **kw)
        assert str(e.value) == as_python(cli_error("ik", "tho8", "--pose=0,0,1,0,0,0", *cli_flags(kw)))


# --------------------------------------------------------------------------- workspace

GRID = ((-1.0, 1.0, 5), (-1.0, 1.0, 4), (0.5, 1.5, 3))


def test_workspace_grid_shape(tho8):
    ws = tho8.workspace(criterion="wfw", grid=GRID)
    assert ws.feasible.shape == (5, 4, 3)
    assert ws.margin.shape == (5, 4, 3)
    assert ws.points.shape == (60, 6)
    np.testing.assert_array_equal(ws.axes[0], np.linspace(-1, 1, 5))
    assert ws.points_count == 60
    assert ws.feasible_count == int(ws.feasible.sum())
    assert ws.fraction == pytest.approx(ws.feasible_count / 60)
    assert ws.box_measure == pytest.approx(2.0 * 2.0 * 1.0)
    # grid order: x outermost
    np.testing.assert_array_equal(ws.points[1, :3], [-1.0, -1.0, 1.0])
    np.testing.assert_array_equal(ws.feasible, ws.margin > 0)
    assert ws.feasible.any()


def test_workspace_options(tho8):
    wcw = tho8.workspace(criterion="wcw", grid=GRID)
    wfw = tho8.workspace(criterion="wfw", grid=GRID)
    # every wrench-feasible pose is wrench-closure for a suspended robot's interior
    assert wfw.feasible_count <= wcw.points_count
    heavy = tho8.workspace(criterion="wfw", grid=GRID, payload_kg=300.0)
    assert heavy.feasible_count <= wfw.feasible_count
    ori = tho8.workspace(criterion="wfw", position=(0, 0, 1), orientation_grid=((-0.1, 0.1, 3),) * 3)
    assert ori.feasible.shape == (3, 3, 3)
    with pytest.raises(cdpr.Error, match="margin= applies to criterion='wfw' only"):
        tho8.workspace(criterion="wcw", grid=GRID, margin="capacity")
    with pytest.raises(cdpr.Error, match="grid=: grid axis `x`: end -1 < start 1"):
        tho8.workspace(grid=((1.0, -1.0, 3), (0, 0, 1), (1, 1, 1)))


@needs_cli
def test_workspace_equals_cli(tmp_path, tho8):
    out = tmp_path / "ws.csv"
    run_cli("workspace", "tho8", "--criterion", "wfw", "--grid=-1:1:5,-1:1:4,0.5:1.5:3", "--out", str(out))
    data = np.genfromtxt(out, delimiter=",", names=True, dtype=None, encoding="utf-8")
    ws = tho8.workspace(criterion="wfw", grid=GRID)
    np.testing.assert_array_equal(ws.points[:, 0], data["x"])
    np.testing.assert_array_equal(ws.feasible.ravel(), data["feasible"])
    np.testing.assert_allclose(ws.margin.ravel(), data["margin"], rtol=1e-12)
    with pytest.raises(cdpr.Error) as e:
        tho8.workspace(criterion="wcw", grid=GRID, payload_kg=5.0)
    assert str(e.value) == as_python(cli_error("workspace", "tho8", "--criterion", "wcw",
                                               "--grid=-1:1:5,-1:1:4,0.5:1.5:3", "--payload-kg", "5",
                                               "--out", str(out)))


def test_workspace_sagging_cables(tho8):
    grid = ((-1.0, 1.0, 3), (-1.0, 1.0, 3), (1.0, 1.0, 1))
    sag = tho8.workspace(criterion="wfw", grid=grid, cable="catenary", tension="qpa")
    assert sag.feasible.shape == (3, 3, 1)
    assert sag.feasible[1, 1, 0]  # the centre holds its weight with sagging cables too
    with pytest.raises(cdpr.Error, match="tension= applies to sagging cables"):
        tho8.workspace(criterion="wfw", grid=grid, tension="dsa")
    with pytest.raises(cdpr.Error, match="sagging cables apply to criterion='wfw' only"):
        tho8.workspace(criterion="wcw", grid=grid, cable="catenary")


@needs_cli
def test_workspace_sagging_equals_cli(tmp_path, tho8):
    out = tmp_path / "ws.csv"
    run_cli("workspace", "tho8", "--criterion", "wfw", "--grid=-1:1:3,-1:1:3,1:1:1", "--cable", "catenary",
            "--out", str(out))
    data = np.genfromtxt(out, delimiter=",", names=True, dtype=None, encoding="utf-8")
    ws = tho8.workspace(criterion="wfw", grid=((-1.0, 1.0, 3), (-1.0, 1.0, 3), (1.0, 1.0, 1)), cable="catenary")
    np.testing.assert_array_equal(ws.feasible.ravel(), data["feasible"])
    with pytest.raises(cdpr.Error) as e:
        tho8.workspace(criterion="wcw", grid=((-1.0, 1.0, 3), (-1.0, 1.0, 3), (1.0, 1.0, 1)), cable="catenary")
    assert str(e.value) == as_python(cli_error("workspace", "tho8", "--criterion", "wcw",
                                               "--grid=-1:1:3,-1:1:3,1:1:1", "--cable", "catenary",
                                               "--out", str(out)))
