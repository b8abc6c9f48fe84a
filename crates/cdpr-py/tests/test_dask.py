"""`cdpr.dask` on a `LocalCluster` of 2 workers: grids, data sets, sweeps and pose files split
into shards, run on the workers and gathered in order, bit for bit equal to the one-process
calls (and to the `cdpr` command line where it computes the same thing). Also the shard
forms of the bindings that `cdpr.dask` is built on (`shard=(i, n)`, `cdpr.shard_range`)."""

from __future__ import annotations

import json
import pickle

import numpy as np
import pytest

import cdpr

from support import needs_cli, run_cli

distributed = pytest.importorskip("distributed")
import cdpr.dask  # noqa: E402  (needs distributed)


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None, silence_logs=40)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


@pytest.fixture(scope="module")
def tho8() -> cdpr.Robot:
    return cdpr.Robot.load("tho8")


def poses(n: int, seed: int = 1) -> np.ndarray:
    rng = np.random.default_rng(seed)
    p = np.zeros((n, 6))
    p[:, :2] = rng.uniform(-1.3, 1.3, (n, 2))
    p[:, 2] = rng.uniform(0.4, 2.0, n)
    p[:, 3:] = rng.uniform(-0.04, 0.04, (n, 3))
    p[7] = [0.0, 0.0, np.nan, 0.0, 0.0, 0.0]  # an error row
    return p


def assert_same(a, b, keys):
    for k in keys:
        x, y = a[k] if isinstance(a, dict) else getattr(a, k), getattr(b, k)
        if isinstance(y, list):
            assert x == y, k
        else:
            np.testing.assert_array_equal(x, y, err_msg=k)


IK_KEYS = ["status", "message", "pose", "chord_m", "length_m", "arc_length_m", "sag_correction_m",
           "elongation_m", "max_deflection_m", "tension_n", "tension_anchor_n",
           "equilibrium_residual", "iterations"]


# ------------------------------------------------------------------ the bindings' shard forms

def test_shard_range_is_the_cli_rule():
    assert [cdpr.shard_range(10, i, 3) for i in (1, 2, 3)] == [(0, 3), (3, 6), (6, 10)]
    assert cdpr.dask.shard_ranges(2, 5) == [(0, 1), (1, 2)]
    with pytest.raises(cdpr.Error, match=r"shard=: expected \(i, n\) with 1 ≤ i ≤ n, got \(0, 3\)"):
        cdpr.shard_range(10, 0, 3)


def test_robot_pickles_to_the_same_robot(tho8):
    again = pickle.loads(pickle.dumps(tho8))
    assert again.name == "tho8" and again.to_toml() == tho8.to_toml()
    p = poses(50)
    a, b = tho8.ik(p, cable="elastic-catenary"), again.ik(p, cable="elastic-catenary")
    np.testing.assert_array_equal(a.length_m, b.length_m)


def test_workspace_shards_join_to_the_grid(tho8):
    kw = dict(criterion="wfw", grid=((-1.2, 1.2, 9), (-1.2, 1.2, 8), (0.5, 1.8, 30)),
              wrench_box=(5, 5, 5, 1, 1, 1))
    whole = tho8.workspace(**kw)
    parts = [tho8.workspace(shard=(i, 3), **kw) for i in (1, 2, 3)]
    assert parts[1].shard == (2, 3) and parts[1].first_point == 720 and parts[1].grid_points == 2160
    assert parts[0].feasible.shape == (720,)
    np.testing.assert_array_equal(np.concatenate([p.margin for p in parts]), whole.margin.ravel())
    np.testing.assert_array_equal(np.concatenate([p.points for p in parts]), whole.points)
    assert sum(p.feasible_count for p in parts) == whole.feasible_count
    with pytest.raises(cdpr.Error, match="shard="):
        tho8.workspace(shard=(4, 3), **kw)
    # the warm-started LP method (its shards replay the start of their block of points)
    lp = dict(criterion="wfw", grid=((-1.2, 1.2, 5), (-1.2, 1.2, 5), (0.5, 1.8, 4)), method="lp")
    whole = tho8.workspace(**lp)
    parts = [tho8.workspace(shard=(i, 7), **lp) for i in range(1, 8)]
    np.testing.assert_array_equal(np.concatenate([p.margin for p in parts]), whole.margin.ravel())


@needs_cli
def test_datasets_equal_the_cli(tmp_path, tho8):
    f = tmp_path / "icspa.csv"
    run_cli("dataset", "icspa", "--samples", "1200", "--seed", "5", "--out", str(f))
    cli = np.genfromtxt(f, delimiter=",", names=True, skip_header=1)
    d = cdpr.icspa_dataset(samples=1200, seed=5)
    for k in ["chord_m", "vertical_m", "horizontal_m", "tension_n", "diameter_m", "sag_correction_m"]:
        np.testing.assert_array_equal(d[k], cli[k], err_msg=k)
    assert d["draws"] == (0, 1200)
    f = tmp_path / "cspa.csv"
    run_cli("dataset", "cspa", "tho8", "--samples", "400", "--seed", "2", "--tension", "dsa",
            "--box=-1:1,-1:1,0.6:1.6,-0.05:0.05,-0.05:0.05,0:0", "--out", str(f))
    cli = np.loadtxt(f, delimiter=",", skiprows=2)
    box = [(-1, 1), (-1, 1), (0.6, 1.6), (-0.05, 0.05), (-0.05, 0.05), (0, 0)]
    d = tho8.cspa_dataset(samples=400, seed=2, box=box, tension="dsa")
    np.testing.assert_array_equal(d["pose"], cli[:, :6])
    np.testing.assert_array_equal(d["sag_correction_m"], cli[:, 6:])
    with pytest.raises(cdpr.Error, match=r"box=: range 3 has lo > hi \(2 > 1\)"):
        tho8.cspa_dataset(samples=10, box=[(0, 0), (0, 0), (2, 1), (0, 0), (0, 0), (0, 0)])
    with pytest.raises(cdpr.Error, match="samples=: must be at least 1"):
        cdpr.icspa_dataset(samples=0)


# ------------------------------------------------------------------ on the cluster

def test_ik_on_the_cluster_equals_one_process(client, tho8):
    p = poses(3001)
    for kw in [dict(), dict(cable="elastic-catenary", tension="dsa", payload_kg=3.0),
               dict(cable="catenary", coupling="coupled", tension_ref="mid")]:
        one = tho8.ik(p, **kw)
        many = cdpr.dask.ik(client, tho8, p, shards=5, **kw)
        assert_same(many, one, IK_KEYS)
        assert many.cable_model == one.cable_model and many.in_domain is None
    assert many.status[7] == "error"


def test_fk_on_the_cluster_equals_one_process(client, tho8):
    sol = tho8.ik(poses(40)[8:], cable="elastic-catenary", coupling="coupled")
    lengths = sol.length_m[sol.status == "ok"]
    one = tho8.fk(lengths, cable="elastic-catenary")
    many = cdpr.dask.fk(client, tho8, lengths, cable="elastic-catenary", shards=3)
    assert_same(many, one, ["pose", "status", "message", "residual", "iterations", "tension_n"])
    assert len(many.alternative_poses) == len(lengths)
    for a, b in zip(many.alternative_poses, one.alternative_poses):
        np.testing.assert_array_equal(a, b)


@needs_cli
def test_ik_file_on_the_cluster_equals_the_cli(client, tho8, tmp_path):
    p = poses(2000, seed=3)
    p[7] = [0.1, 0.2, 1.0, 0.0, 0.0, 0.0]  # the CLI words bad cells its own way: none here
    f = tmp_path / "poses.csv"
    np.savetxt(f, p, delimiter=",", header="# a comment line\nx,y,z,rx,ry,rz", comments="", fmt="%.17g")
    # small blocks: byte ranges cut lines everywhere
    r = cdpr.dask.ik_file(client, tho8, str(f), block_bytes=9000, cable="elastic-catenary")
    one = tho8.ik(p, cable="elastic-catenary")
    assert_same(r, one, IK_KEYS)
    rows = [json.loads(line) for line in
            run_cli("ik", "tho8", "--poses", str(f), "--cable", "elastic-catenary").stdout.splitlines()]
    assert len(rows) == len(r.status) == 2000
    for i in range(0, 2000, 97):
        assert r.status[i] == rows[i]["status"]
        if rows[i]["status"] == "ok":
            np.testing.assert_array_equal(r.length_m[i], [c["length_m"] for c in rows[i]["cables"]])


def test_workspace_on_the_cluster_equals_one_process(client, tho8):
    kw = dict(criterion="wfw", grid=((-1.2, 1.2, 13), (-1.2, 1.2, 11), (0.5, 1.8, 21)),
              wrench_box=(5, 5, 5, 1, 1, 1))
    one = tho8.workspace(**kw)
    many = cdpr.dask.workspace(client, tho8, shards=4, **kw)
    assert many.feasible.shape == one.feasible.shape == (13, 11, 21)
    assert_same(many, one, ["feasible", "margin", "points", "feasible_count", "points_count",
                            "fraction", "feasible_measure", "box_measure"])
    for other in [dict(criterion="wfw", grid=((-1.0, 1.0, 4), (-1.0, 1.0, 3), (1.0, 1.2, 2)),
                       cable="catenary"),
                  dict(criterion="wfw", grid=((-1.2, 1.2, 5), (-1.2, 1.2, 5), (0.5, 1.8, 4)),
                       method="lp")]:
        assert_same(cdpr.dask.workspace(client, tho8, shards=3, **other), tho8.workspace(**other),
                    ["feasible", "margin"])


def test_datasets_on_the_cluster_equal_one_process(client, tho8):
    one = cdpr.icspa_dataset(samples=2500, seed=7)
    many = cdpr.dask.icspa_dataset(client, samples=2500, seed=7, shards=3)
    for k in ["chord_m", "tension_n", "sag_correction_m"]:
        np.testing.assert_array_equal(many[k], one[k])
    assert many.dropped == one["dropped"]
    one = tho8.cspa_dataset(samples=600, seed=4, tension="dsa")
    many = cdpr.dask.cspa_dataset(client, tho8, samples=600, seed=4, tension="dsa", shards=4)
    np.testing.assert_array_equal(many.pose, one["pose"])
    np.testing.assert_array_equal(many.sag_correction_m, one["sag_correction_m"])


def _largest_sag(r):
    return float(np.nanmax(r.sag_correction_m))


def test_sweep_on_the_cluster_equals_one_process(client, tho8):
    p = poses(500, seed=9)
    thick = cdpr.Robot.from_toml(tho8.to_toml().replace("diameter_m = 0.005", "diameter_m = 0.008"))
    settings = [dict(cable="catenary", payload_kg=m) for m in (0.0, 20.0, 60.0)]
    settings += [dict(cable="catenary", tension="dsa"), dict(cable="catenary", robot=thick)]
    full = cdpr.dask.sweep(client, tho8, p, settings)
    small = cdpr.dask.sweep(client, tho8, p, settings, reduce=_largest_sag)
    for s, r, m in zip(settings, full, small):
        s = dict(s)
        robot = s.pop("robot", tho8)
        one = robot.ik(p, **s)
        assert_same(r, one, ["status", "length_m", "sag_correction_m"])
        assert m == float(np.nanmax(one.sag_correction_m))
    assert small[4] > small[0]  # thicker (heavier) cables sag more
