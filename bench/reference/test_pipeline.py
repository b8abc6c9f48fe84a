#!/usr/bin/env python3
"""Self-checks of the SciPy reference pipeline.

Run with ``python -m pytest`` (from this folder) or plainly ``python test_pipeline.py``
(no pytest needed: the runner at the bottom calls every ``test_*`` function). No network.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
MODELS = ROOT / "models"
sys.path.insert(0, str(HERE))

import make_poses  # noqa: E402
import pipeline as P  # noqa: E402
import compare_results as C  # noqa: E402
import sag_reference as S  # noqa: E402

TOL_EQUILIBRIUM_N = 1e-6
TOL_FSOLVE = 1e-10
#: Python vs Rust ICSPA prediction, m.
TOL_ICSPA_RUST_M = 1e-12


def skip(reason: str):
    """Skips the calling test (pytest reports ``unittest.SkipTest`` as a skip; so does the
    plain runner at the bottom)."""
    raise unittest.SkipTest(reason)


def cdpr_binary():
    """The built ``cdpr`` CLI: ``$CDPR_BIN``, else ``target/release/cdpr`` or
    ``target/debug/cdpr`` under ``$CARGO_TARGET_DIR`` or the repository's ``target/``
    (``None`` if none is built)."""
    if os.environ.get("CDPR_BIN"):
        return os.environ["CDPR_BIN"]
    targets = [Path(os.environ["CARGO_TARGET_DIR"])] if os.environ.get("CARGO_TARGET_DIR") \
        else []
    for target in targets + [ROOT / "target"]:
        for profile in ("release", "debug"):
            exe = target / profile / "cdpr"
            if exe.is_file() and os.access(exe, os.X_OK):
                return str(exe)
    return None


def _model_file(name: str) -> Path:
    path = MODELS / name
    if not path.exists():
        skip(f"{path} not found")
    return path


def _problems(robot_name: str, count: int = 40, seed: int = 7):
    """(robot, pose, ik, wrench) for ``count`` poses of the robot's benchmark box."""
    robot = P.load_robot(robot_name)
    for pose in make_poses.make_poses(robot_name, count, seed):
        ik = P.straight_ik(robot, pose)
        yield robot, pose, ik, P.gravity_wrench(robot, ik.rotation)


# ---------------------------------------------------------------------- kinematics, statics


def test_rotation_is_rz_ry_rx():
    rx, ry, rz = 0.03, -0.05, 0.04

    def rot(axis, a):
        c, s = math.cos(a), math.sin(a)
        i, j = [(1, 2), (2, 0), (0, 1)][axis]
        R = np.eye(3)
        R[i, i] = R[j, j] = c
        R[i, j], R[j, i] = -s, s
        return R

    expected = rot(2, rz) @ rot(1, ry) @ rot(0, rx)
    assert np.allclose(P.rotation(rx, ry, rz), expected, atol=1e-15)


def test_straight_ik_matches_definitions():
    robot = P.load_robot("tho8")
    pose = [0.3, -0.2, 1.1, 0.02, -0.03, 0.05]
    ik = P.straight_ik(robot, pose)
    R = P.rotation(*pose[3:])
    for i in range(robot.cable_count):
        rb = R @ robot.attachments[i]
        l = robot.anchors[i] - np.asarray(pose[:3]) - rb
        u = l / np.linalg.norm(l)
        assert math.isclose(ik.chord_m[i], np.linalg.norm(l), rel_tol=1e-15)
        assert np.allclose(ik.structure[:3, i], u, atol=1e-15)
        assert np.allclose(ik.structure[3:, i], np.cross(rb, u), atol=1e-15)


def test_home_pose_chords_of_tho8():
    ik = P.straight_ik(P.load_robot("tho8"), [0, 0, 1, 0, 0, 0])
    # cable 0: a = (-2.5, -2.25, 4), b = (-0.3, 0.3, 0.2) → l = (-2.2, -2.55, 2.8)
    assert math.isclose(ik.chord_m[0], math.sqrt(2.2**2 + 2.55**2 + 2.8**2), rel_tol=1e-15)


def test_builtin_robots_match_the_rust_crates_toml_files():
    """The SPEC §2 numbers copied here agree with the TOML files the Rust crate embeds
    (skipped when the crate is not next to this folder)."""
    import tomllib

    folder = HERE.parent.parent / "crates" / "cdpr" / "src" / "model" / "builtin"
    for name in P.BUILTIN_ROBOTS:
        path = folder / f"{name}.toml"
        if not path.exists():
            continue
        with open(path, "rb") as f:
            theirs = P.robot_from_spec(tomllib.load(f))
        ours = P.load_robot(name)
        assert ours.motion == theirs.motion and ours.mass_kg == theirs.mass_kg
        for field in ("anchors", "attachments", "com_m", "gravity", "diameter_m",
                      "weight_n_per_m", "tension_min_n", "tension_max_n"):
            assert np.array_equal(getattr(ours, field), getattr(theirs, field)), (name, field)
        assert np.array_equal(P.load_robot(str(path)).anchors, ours.anchors)


def test_gravity_wrench():
    robot = P.load_robot("tho8")
    w = P.gravity_wrench(robot, P.rotation(0.05, 0.0, 0.0))
    assert np.allclose(w, [0, 0, -80 * 9.81, 0, 0, 0], atol=1e-12)
    offset = P.robot_from_spec({**P.BUILTIN_ROBOTS["tho8"],
                                "platform": {"mass_kg": 10.0, "com_m": [0.1, 0.0, 0.0]}})
    w = P.gravity_wrench(offset, np.eye(3))
    assert np.allclose(w, [0, 0, -98.1, 0, 9.81, 0], atol=1e-12)


def test_cable_weights_follow_the_steel_law():
    assert np.allclose(P.load_robot("tho8").weight_n_per_m, 4000 * 0.005**2 * 9.81)
    assert np.allclose(P.load_robot("large16").weight_n_per_m, 4000 * 0.006**2 * 9.81)


def test_planar_robot_keeps_the_rows_of_its_motion_pattern():
    robot = P.load_robot("planar4")
    ik = P.straight_ik(robot, [0, 0, 1, 0, 0.1, 0])
    assert ik.structure.shape == (3, 4)
    sol = P.dsa(ik.structure, P.gravity_wrench(robot, ik.rotation),
                robot.tension_min_n, robot.tension_max_n)
    assert sol.status == "feasible" and sol.residual_n <= TOL_EQUILIBRIUM_N


# ---------------------------------------------------------------------- tension distribution


def test_dsa_equilibrium_bounds_and_optimality():
    for robot, _pose, ik, w in _problems("tho8"):
        A, lo, hi = ik.structure, robot.tension_min_n, robot.tension_max_n
        sol = P.dsa(A, w, lo, hi)
        assert sol.status == "feasible"
        assert sol.residual_n <= TOL_EQUILIBRIUM_N
        assert np.all(sol.tensions_n >= lo - 1e-9) and np.all(sol.tensions_n <= hi + 1e-9)
        # a vertex: at least m − 6 cables at a bound
        at_bound = np.sum(np.isclose(sol.tensions_n, lo, atol=1e-7)
                          | np.isclose(sol.tensions_n, hi, atol=1e-7))
        assert at_bound >= A.shape[1] - A.shape[0]
        # same optimum as HiGHS's interior point method
        from scipy.optimize import linprog
        ipm = linprog(np.ones(A.shape[1]), A_eq=A, b_eq=-w,
                      bounds=np.column_stack((lo, hi)), method="highs-ipm")
        assert math.isclose(sol.objective, ipm.fun, rel_tol=1e-9)


def test_dsa_reports_infeasible_pose():
    robot = P.load_robot("tho8")
    ik = P.straight_ik(robot, [0, 0, 3.95, 0, 0, 0])  # just below the anchors: τ_max exceeded
    sol = P.dsa(ik.structure, P.gravity_wrench(robot, ik.rotation) * 50,
                robot.tension_min_n, robot.tension_max_n)
    assert sol.status == "infeasible" and sol.tensions_n is None


def test_qpa_equilibrium_and_optimality_against_two_other_solvers():
    for name in ("tho8", "large16"):
        for robot, _pose, ik, w in _problems(name, count=15):
            A, lo, hi = ik.structure, robot.tension_min_n, robot.tension_max_n
            sol = P.qpa(A, w, lo, hi)
            assert sol.status == "feasible", sol.message
            assert sol.residual_n <= TOL_EQUILIBRIUM_N
            # exact active-set solution and KKT multiplier signs
            exact, kkt_ok = P.qp_kkt_check(A, w, lo, hi, sol.tensions_n)
            assert kkt_ok
            assert np.max(np.abs(exact - sol.tensions_n)) <= 1e-8
            # an independent solver: trust-constr (interior point); looser, it is less exact
            other = P.qpa_trust_constr(A, w, lo, hi)
            assert np.max(np.abs(other.tensions_n - sol.tensions_n)) <= 1e-4
            assert sol.objective <= other.objective + 1e-6


def test_qpa_with_active_bounds_and_mid_reference():
    robot = P.load_robot("tho8")
    lo, hi = robot.tension_min_n, robot.tension_max_n
    hits = 0
    for pose in ([1.2, 1.2, 0.6, 0.06, -0.06, 0.06], [-1.2, 0.9, 1.6, -0.06, 0.06, 0.0]):
        ik = P.straight_ik(robot, pose)
        w = P.gravity_wrench(robot, ik.rotation)
        for ref in ("min", "mid"):
            sol = P.qpa(ik.structure, w, lo, hi, tref=ref)
            assert sol.status == "feasible" and sol.residual_n <= TOL_EQUILIBRIUM_N
            exact, ok = P.qp_kkt_check(ik.structure, w, lo, hi, sol.tensions_n, tref=ref)
            assert ok and np.max(np.abs(exact - sol.tensions_n)) <= 1e-8
            hits += int(np.any(np.isclose(sol.tensions_n, lo, atol=1e-6)))
    assert hits >= 1  # at least one case exercises an active lower bound


# ---------------------------------------------------------------------- catenary (TRDA)


def test_catenary_jacobian_matches_central_differences():
    cases = [((120.0, -80.0, 4.0), (150.0, 3.0, -2.5, 0.98)),
             ((30.0, 40.0, 6.0), (50.0, 5.0, 1.0, 2.0)),       # lowest point inside the span
             ((90.0, -300.0, 10.0), (320.0, 2.0, -9.5, 1.4))]
    for X, args in cases:
        X = np.asarray(X)
        J = np.asarray(P.catenary_jacobian(X, *args))
        Jn = np.zeros((3, 3))
        for j in range(3):
            h = 1e-6 * max(1.0, abs(X[j]))
            e = np.zeros(3)
            e[j] = h
            Jn[:, j] = (np.asarray(P.catenary_residual(X + e, *args))
                        - np.asarray(P.catenary_residual(X - e, *args))) / (2 * h)
        assert np.allclose(J, Jn, rtol=1e-7, atol=1e-8), (J, Jn)


def test_stable_forms_equal_thesis_eq_4_38():
    H, V, L, w = 37.0, -33.0, 4.65, 0.981
    f1 = abs(H) / w * (math.asinh(V / H) - math.asinh((V - w * L) / H))
    f2 = (math.hypot(H, V) - math.hypot(H, V - w * L)) / w
    x, z = P.catenary_endpoint(H, V, L, w)
    assert math.isclose(x, f1, rel_tol=1e-12) and math.isclose(z, f2, rel_tol=1e-12)
    r = P.catenary_residual([H, V, L], 50.0, f1, f2, w)
    assert abs(r[0]) < 1e-12 and abs(r[1]) < 1e-12


def test_fsolve_residual_and_sign_conventions_on_all_cables():
    for name in ("tho8", "large16"):
        for robot, _pose, ik, w in _problems(name, count=20):
            sol = P.dsa(ik.structure, w, robot.tension_min_n, robot.tension_max_n)
            for i in range(robot.cable_count):
                wi = float(robot.weight_n_per_m[i])
                tau = float(sol.tensions_n[i])
                x_m, z_m, _ = P.cable_plane(robot.anchors[i], ik.platform_points[i])
                cat = P.solve_catenary(tau, x_m, z_m, wi)
                assert cat.ier == 1 or cat.residual <= TOL_FSOLVE
                assert cat.residual <= TOL_FSOLVE, cat
                x, z = P.catenary_endpoint(cat.H, cat.V, cat.length_m, wi)
                assert abs(x - x_m) <= TOL_FSOLVE and abs(z - z_m) <= TOL_FSOLVE
                assert math.isclose(math.hypot(cat.H, cat.V), tau, rel_tol=1e-12)
                # platform below the anchor: H > 0, V < 0 (tangent away from the anchor)
                assert cat.H > 0 and cat.V < 0
                # sag correction ≥ 0 and small; tho8: sub-mm to ~1.5 mm at 50–300 N
                assert 0.0 <= cat.sag_correction_m < (2e-3 if name == "tho8" else 0.2)
                # catenary property: T_anchor − T_platform = w·(z_anchor − z_platform)
                t_anchor = math.hypot(cat.H, cat.V - wi * cat.length_m)
                assert math.isclose(t_anchor - tau, -wi * z_m, rel_tol=1e-9)


def test_sag_of_tho8_at_150_n_is_a_fraction_of_a_millimetre():
    robot = P.load_robot("tho8")
    ik = P.straight_ik(robot, [0, 0, 1, 0, 0, 0])
    x_m, z_m, _ = P.cable_plane(robot.anchors[0], ik.platform_points[0])
    cat = P.solve_catenary(150.0, x_m, z_m, float(robot.weight_n_per_m[0]))
    # parabolic estimate w² c³ cos²θ / (24 τ²)
    c = math.hypot(x_m, z_m)
    est = robot.weight_n_per_m[0] ** 2 * c**3 * (x_m / c) ** 2 / (24 * 150.0**2)
    assert 1e-5 < cat.sag_correction_m < 1e-3
    assert math.isclose(cat.sag_correction_m, est, rel_tol=0.05)


def test_sag_vanishes_as_w_goes_to_zero():
    x_m, z_m, tau = 3.4, -2.8, 150.0
    chord = math.hypot(x_m, z_m)
    previous = None
    for w in (1.0, 1e-1, 1e-2, 1e-3):
        cat = P.solve_catenary(tau, x_m, z_m, w)
        assert cat.residual <= TOL_FSOLVE
        assert cat.sag_correction_m > 0.0
        if previous is not None:  # ΔL ∝ w²: 10× less weight, 100× less sag
            assert math.isclose(previous / cat.sag_correction_m, (prev_w / w) ** 2, rel_tol=0.02)
        previous, prev_w = cat.sag_correction_m, w
    for w in (1e-7, 1e-9, 1e-12):
        # ΔL ≈ 1e-4·w² is below the rounding of L itself: L = chord to a few ulps
        cat = P.solve_catenary(tau, x_m, z_m, w)
        assert cat.residual <= TOL_FSOLVE
        assert abs(cat.sag_correction_m) <= 4 * math.ulp(chord)
        assert math.isclose(cat.H, tau * x_m / chord, rel_tol=2 * w)
        assert math.isclose(cat.V, tau * z_m / chord, rel_tol=2 * w)
    straight = P.solve_catenary(tau, x_m, z_m, 0.0)
    assert straight.length_m == chord and straight.sag_correction_m == 0.0


def test_level_span_closed_form():
    w, l, H = 0.62784, 10.0, 100.0
    arc = 2 * H / w * math.sinh(w * l / (2 * H))
    sag = H / w * (math.cosh(w * l / (2 * H)) - 1)
    assert math.isclose(arc - l, 1.64251037e-3, rel_tol=1e-8)
    # the platform end of a level span: V = w·arc/2 upward (tangent away from the anchor)
    tau = math.hypot(H, w * arc / 2)
    cat = P.solve_catenary(tau, l, 0.0, w)
    assert cat.residual <= TOL_FSOLVE
    assert math.isclose(cat.H, H, rel_tol=1e-11)
    assert abs(cat.sag_correction_m - (arc - l)) <= 1e-12
    deflection = P.catenary_max_deflection(cat.H, cat.V, cat.length_m, w, l, 0.0)
    assert math.isclose(deflection, sag, rel_tol=1e-9)


def test_fsolve_agrees_with_an_independent_solver():
    """Same system with MINPACK's Levenberg–Marquardt (lmder) instead of the dogleg, and a
    1-D bracketing solve on H (brentq) with V from τ: lengths agree to 1e-9 m."""
    from scipy.optimize import brentq, root

    for x_m, z_m, tau, w in ((3.4, -2.8, 150.0, 0.981), (4.1, -2.5, 50.0, 0.981),
                             (10.5, -5.0, 60.0, 1.41), (6.0, 1.5, 80.0, 1.41)):
        cat = P.solve_catenary(tau, x_m, z_m, w)
        lm = root(P.catenary_residual, P.catenary_guess(tau, x_m, z_m, w),
                  args=(tau, x_m, z_m, w), jac=P.catenary_jacobian, method="lm",
                  options={"xtol": 1e-15, "ftol": 1e-15})
        assert abs(lm.x[2] - cat.length_m) <= 1e-9

        # for a given H: V = ±√(τ² − H²) (sign of the chord slope for these cases) and L
        # from F2 by a nested bracket; then F1(H) = 0 by brentq.
        sign = -1.0 if z_m < 0 else 1.0

        def length_for(H):
            V = sign * math.sqrt(tau * tau - H * H)
            # z(L) falls monotonically for V < 0; for V > 0 it rises until L = V/w
            top = 3 * math.hypot(x_m, z_m) if V < 0 else V / w
            return V, brentq(lambda L: P.catenary_endpoint(H, V, L, w)[1] - z_m,
                             1e-9, top, xtol=1e-15, rtol=1e-15)

        def f1(H):
            V, L = length_for(H)
            return P.catenary_endpoint(H, V, L, w)[0] - x_m

        H = brentq(f1, 0.99 * cat.H, min(tau * (1 - 1e-12), 1.01 * cat.H), xtol=1e-13,
                   rtol=1e-15)
        assert abs(length_for(H)[1] - cat.length_m) <= 1e-9


def test_max_deflection_against_a_sampled_curve():
    for x_m, z_m, tau, w in ((4.1, -2.5, 50.0, 0.981), (10.5, -5.0, 60.0, 1.41),
                             (6.0, 1.5, 80.0, 1.41)):
        cat = P.solve_catenary(tau, x_m, z_m, w)
        chord = math.hypot(x_m, z_m)
        best = 0.0
        for s in np.linspace(0.0, cat.length_m, 20001)[1:]:
            # the piece [0, s] of the cable is a catenary whose far end carries V(s)
            x, z = P.catenary_endpoint(cat.H, cat.V - w * (cat.length_m - s), s, w)
            best = max(best, abs(x * z_m - z * x_m) / chord)
        d = P.catenary_max_deflection(cat.H, cat.V, cat.length_m, w, x_m, z_m)
        assert best <= d + 1e-12 and math.isclose(d, best, rel_tol=1e-6)


def test_vertical_cable_is_handled():
    cat = P.solve_catenary(100.0, 0.0, -3.0, 1.0)
    assert cat.H == 0.0 and cat.V == -100.0 and cat.length_m == 3.0
    nearly = P.solve_catenary(100.0, 1e-9, -3.0, 1.0)
    assert abs(nearly.length_m - 3.0) < 1e-9


# ---------------------------------------------------------------------- decoupled sag IK


def test_sag_ik_report():
    robot = P.load_robot("tho8")
    rep = P.sag_ik(robot, [0.2, -0.1, 1.0, 0.01, 0.0, -0.02])
    assert rep["status"] == "ok" and len(rep["cables"]) == 8
    for c in rep["cables"]:
        assert set(c) >= {"index", "chord_m", "length_m", "sag_correction_m", "tension_n"}
        assert math.isclose(c["length_m"] - c["chord_m"], c["sag_correction_m"], abs_tol=1e-15)
        assert c["max_deflection_m"] > 0 and c["tension_anchor_n"] > c["tension_n"]
    # the decoupled method leaves a residual of the order of the cable weights, not zero
    cable_weight = float(np.sum(robot.weight_n_per_m * [c["length_m"] for c in rep["cables"]]))
    assert 0.0 < rep["equilibrium_residual"] < cable_weight
    assert rep["catenary_residual"] <= TOL_FSOLVE


def test_sag_ik_infeasible_pose_is_a_status():
    robot = P.robot_from_spec({**P.BUILTIN_ROBOTS["tho8"],
                               "platform": {"mass_kg": 2000.0, "com_m": [0, 0, 0]}})
    rep = P.sag_ik(robot, [0, 0, 1, 0, 0, 0])
    assert rep["status"] == "infeasible" and "length_m" not in rep["cables"][0]


# ---------------------------------------------------------------------- ANFIS hook


def _tiny_model():
    return {
        "inputs": [{"name": "chord_m", "min": 0.0, "max": 10.0},
                   {"name": "tension_n", "min": 0.0, "max": 1000.0}],
        "normalize": True,
        "membership": [[{"type": "gbell", "a": 0.5, "b": 2.0, "c": 0.0},
                        {"type": "gbell", "a": 0.5, "b": 2.0, "c": 1.0}],
                       [{"type": "gaussian", "c": 0.0, "sigma": 0.4},
                        {"type": "gaussian", "c": 1.0, "sigma": 0.4}]],
        "consequents": [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 2.0], [1.0, 1.0, -1.0]],
    }


def test_anfis_evaluation_by_hand():
    model = P.AnfisModel(_tiny_model())
    x = np.array([[4.0, 300.0]])
    y = model.evaluate(x)[0]
    u, v = 0.4, 0.3
    bell = [1 / (1 + abs((u - c) / 0.5) ** 4) for c in (0.0, 1.0)]
    gau = [math.exp(-0.5 * ((v - c) / 0.4) ** 2) for c in (0.0, 1.0)]
    strengths = [bell[0] * gau[0], bell[0] * gau[1], bell[1] * gau[0], bell[1] * gau[1]]
    outs = [u, v, 2.0, u + v - 1.0]
    expected = sum(s * o for s, o in zip(strengths, outs)) / sum(strengths)
    assert math.isclose(y, expected, rel_tol=1e-12)


def test_bad_model_is_skipped_gracefully():
    import contextlib
    import io

    err = io.StringIO()
    with tempfile.TemporaryDirectory() as d, contextlib.redirect_stderr(err):
        bad = Path(d) / "bad.json"
        bad.write_text('{"something": "else"}')
        assert P._load_model(str(bad)) is None
        assert P._load_model(str(Path(d) / "missing.json")) is None
    assert P._load_model(None) is None
    assert err.getvalue().count("reported as n/a") == 2


def _crate_model(layout: str) -> dict:
    """A small model in the Rust ``anfis`` crate's JSON layout."""
    if layout == "grid":
        membership = [[{"type": "generalized_bell", "a": 0.4, "b": 1.5, "c": 0.0},
                       {"type": "generalized_bell", "a": 0.6, "b": 2.5, "c": 1.0}],
                      [{"type": "generalized_bell", "a": 0.5, "b": 2.0, "c": 0.2},
                       {"type": "generalized_bell", "a": 0.3, "b": 1.0, "c": 0.5},
                       {"type": "generalized_bell", "a": 0.5, "b": 3.0, "c": 0.9}]]
        lay = {"grid": {"mfs_per_input": [2, 3]}}
    else:
        membership = [[{"type": "gaussian", "c": 0.1, "sigma": 0.3},
                       {"type": "gaussian", "c": 0.8, "sigma": 0.5}],
                      [{"type": "generalized_bell", "a": 0.5, "b": 2.0, "c": 0.3},
                       {"type": "gaussian", "c": 0.7, "sigma": 0.2}]]
        lay = {"clustered": {"clusters": 2}}
    rules = 6 if layout == "grid" else 2
    return {"format": "anfis-takagi-sugeno", "version": 1,
            "inputs": [{"name": "p", "unit": "", "min": -1.0, "max": 3.0},
                       {"name": "q", "unit": "m", "min": 10.0, "max": 20.0}],
            "output": {"name": "y", "unit": "", "min": 0.0, "max": 1.0},
            "normalization": "min_max",
            "input_scalers": [{"offset": -1.0, "scale": 4.0}, {"offset": 10.0, "scale": 10.0}],
            "output_scaler": {"offset": 0.25, "scale": 2.0},
            "layout": lay, "membership": membership,
            "consequents": [[0.3 * r - 0.5, 1.0 - 0.2 * r, 0.1 * r] for r in range(rules)],
            "training": None}


def test_anfis_reads_the_crates_layout_by_hand():
    for layout in ("grid", "clustered"):
        spec = _crate_model(layout)
        model = P.AnfisModel(spec)
        assert model.names == ["p", "q"] and model.output_name == "y"
        X = np.array([[0.2, 13.0], [2.9, 19.5], [-1.0, 10.0]])
        y = model.evaluate(X)
        mfs = spec["membership"]

        def mu(mf, z):
            if mf["type"] == "gaussian":
                return math.exp(-0.5 * ((z - mf["c"]) / mf["sigma"]) ** 2)
            return 1.0 / (1.0 + abs((z - mf["c"]) / mf["a"]) ** (2.0 * mf["b"]))

        for row, got in zip(X, y):
            z = [(row[0] + 1.0) / 4.0, (row[1] - 10.0) / 10.0]
            if layout == "grid":  # rule index in mixed radix, last input fastest
                pairs = [(i, j) for i in range(2) for j in range(3)]
            else:
                pairs = [(0, 0), (1, 1)]
            ws = [mu(mfs[0][i], z[0]) * mu(mfs[1][j], z[1]) for i, j in pairs]
            fs = [c[0] * z[0] + c[1] * z[1] + c[2] for c in spec["consequents"]]
            expected = sum(w * f for w, f in zip(ws, fs)) / sum(ws) * 2.0 + 0.25
            assert math.isclose(got, expected, rel_tol=1e-13), (layout, row, got, expected)
    # a non-finite input gives NaN, like the crate's error
    assert np.isnan(P.AnfisModel(_crate_model("grid")).evaluate([[np.nan, 12.0]])[0])
    bad = _crate_model("grid")
    bad["layout"] = {"grid": {"mfs_per_input": [2, 2]}}
    try:
        P.AnfisModel(bad)
        raise AssertionError("grid counts not checked")
    except ValueError:
        pass


def test_icspa_model_files_predict_the_catenary_sag():
    """models/icspa.json and models/icspa-scaled.json through :class:`IcspaModel`, against
    this module's TRDA on the same cables: ≤ 0.01 mm where in the domain (the models reach
    ~0.001 mm); large16's long, slack cables leave the domain (λ = w·L/τ > 0.2)."""
    for name in ("icspa.json", "icspa-scaled.json"):
        model = P.load_model(_model_file(name))
        assert isinstance(model, P.IcspaModel) and model.kind == name[:-5]
        for robot_name in ("tho8", "large16"):
            inside_count, outside = 0, 0
            for robot, _pose, ik, w in _problems(robot_name, count=15):
                sol = P.dsa(ik.structure, w, robot.tension_min_n, robot.tension_max_n)
                X = P.icspa_inputs(robot, ik, sol.tensions_n, model.names)
                sag, inside = model.predict(*X.T)
                assert np.array_equal(model.evaluate(X), sag)
                for i in range(robot.cable_count):
                    x_m, z_m, _ = P.cable_plane(robot.anchors[i], ik.platform_points[i])
                    wi = float(robot.weight_n_per_m[i])
                    tau = float(sol.tensions_n[i])
                    truth = P.solve_catenary(tau, x_m, z_m, wi).sag_correction_m
                    lam = wi * ik.chord_m[i] / tau
                    assert bool(inside[i]) == (lam <= 0.2), (name, robot_name, i, lam)
                    if inside[i]:
                        assert abs(sag[i] - truth) <= 1e-5, (name, robot_name, sag[i], truth)
                        inside_count += 1
                    else:
                        outside += 1
            assert inside_count > 0
            assert robot_name == "large16" or outside == 0
    # a scalar call, and the floor at 0 for a negative raw output
    model = P.load_model(_model_file("icspa.json"))
    sag, inside = model.predict(5.0, 4.0, -3.0, 150.0, 0.981)
    assert sag.shape == () and 0.0 < float(sag) < 1e-3 and bool(inside)
    assert np.isnan(model.predict(5.0, 4.0, -3.0, np.nan, 0.981)[0])
    assert not model.predict(5.0, 4.0, -3.0, 30.0, 0.981)[1]  # τ below the domain


def test_cspa_and_foreign_files_are_not_icspa_models():
    import contextlib
    import io

    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        for name in ("cspa-tho8-dsa.json", "cspa-tho8-qpa.json"):
            if (MODELS / name).exists():
                assert P._load_model(str(MODELS / name)) is None
    assert all("not a per-cable ICSPA" in line for line in err.getvalue().splitlines())
    spec = json.loads(_model_file("icspa.json").read_text())
    for key, value in (("version", 2), ("kind", "cspa"), ("ground_truth", "elastic")):
        try:
            P.IcspaModel({**spec, key: value})
            raise AssertionError(f"{key}={value!r} accepted")
        except ValueError:
            pass
    wrong = json.loads(json.dumps(spec))
    wrong["models"][0]["output"]["name"] = "sag_over_parabolic_sag"
    try:
        P.IcspaModel(wrong)
        raise AssertionError("plain ICSPA with a scaled target accepted")
    except ValueError:
        pass


def _rust_icspa_rows(binary: str, robot_name: str, model: Path, poses: np.ndarray) -> list:
    with tempfile.TemporaryDirectory() as d:
        csv_path = Path(d) / "poses.csv"
        with open(csv_path, "w") as f:
            make_poses.write_csv(poses, f)
        out = subprocess.run([binary, "ik", robot_name, "--poses", str(csv_path), "--tension",
                              "dsa", "--cable", f"icspa:{model}", "--format", "jsonl"],
                             check=True, capture_output=True, text=True).stdout
    return [json.loads(line) for line in out.splitlines() if line.strip()]


def test_icspa_prediction_equals_the_rust_binary():
    """The Python ICSPA equals ``cdpr ik --cable icspa:FILE`` per cable to ≤ 1e-12 m, both
    model files, tho8 and large16 (in and out of the domain, same ``in_domain`` flags).
    Python's own geometry with the Rust row's tensions (so that a tied LP optimum cannot
    split the two); then once more with Python's own DSA tensions where they agree."""
    binary = cdpr_binary()
    if binary is None:
        skip("the cdpr binary is not built (cargo build --release -p cdpr-cli)")
    for name in ("icspa.json", "icspa-scaled.json"):
        path = _model_file(name)
        model = P.IcspaModel.load(path)
        for robot_name, count, seed in (("tho8", 60, 11), ("large16", 30, 12)):
            robot = P.load_robot(robot_name)
            poses = make_poses.make_poses(robot_name, count, seed)
            rows = _rust_icspa_rows(binary, robot_name, path, poses)
            assert len(rows) == count
            assert all(r["cable_model"] == model.kind for r in rows)
            ok = [r for r in rows if r["status"] == "ok"]
            assert len(ok) >= count // 2
            result = P.icspa_agreement(robot, model, rows)
            assert result["cables"] == len(ok) * robot.cable_count
            assert result["max_abs_diff_m"] <= TOL_ICSPA_RUST_M, (name, robot_name, result)
            assert result["in_domain_mismatch"] == 0, (name, robot_name, result)
            if robot_name == "large16":
                assert any(not r["in_domain"] for r in ok)
            # the whole Python chain (own DSA) where both distributions agree
            same = 0
            for row, pose in zip(rows, poses):
                assert np.array_equal(row["pose"], pose)
                if row["status"] != "ok":
                    continue
                ik = P.straight_ik(robot, pose)
                sol = P.dsa(ik.structure, P.gravity_wrench(robot, ik.rotation),
                            robot.tension_min_n, robot.tension_max_n)
                rust_tau = np.array([c["tension_n"] for c in row["cables"]])
                if np.max(np.abs(sol.tensions_n - rust_tau)) > 1e-9:
                    continue
                same += 1
                sag = model.evaluate(P.icspa_inputs(robot, ik, sol.tensions_n, model.names))
                rust = np.array([c["sag_correction_m"] for c in row["cables"]])
                assert np.max(np.abs(sag - rust)) <= TOL_ICSPA_RUST_M
                assert np.allclose([c["chord_m"] for c in row["cables"]], ik.chord_m,
                                   rtol=1e-14, atol=0)
            assert same >= len(ok) // 2


# ---------------------------------------------------------------------- scripts


def test_compare_results_flags_disagreements():
    import compare_results as C

    robot = P.load_robot("tho8")
    rows = [P.sag_ik(robot, p.tolist()) for p in make_poses.make_poses("tho8", 4, seed=2)]
    same = C.compare(rows, json.loads(json.dumps(rows)))
    assert same["ok"] and same["both_ok"] == 4 and same["max_rel_length_diff"] == 0.0
    off = json.loads(json.dumps(rows))
    off[1]["cables"][3]["length_m"] *= 1 + 1e-8
    assert C.compare(rows, off)["length_mismatch"] == 1
    off = json.loads(json.dumps(rows))
    off[2]["status"] = "infeasible"
    assert C.compare(rows, off)["status_mismatch"] == 1
    off = json.loads(json.dumps(rows))
    off[0]["cables"][0]["tension_n"] += 1.0
    r = C.compare(rows, off)
    assert r["tension_mismatch"] == 1 and r["ok"]


def test_make_poses_is_deterministic_and_in_the_box():
    a = make_poses.make_poses("tho8", 200, seed=3)
    b = make_poses.make_poses("tho8", 200, seed=3)
    assert np.array_equal(a, b)
    lo, hi = (np.asarray(v) for v in make_poses.BOXES["tho8"])
    assert np.all(a >= lo) and np.all(a <= hi)
    assert not np.array_equal(a, make_poses.make_poses("tho8", 200, seed=4))


def test_command_line_batch_and_kernels():
    with tempfile.TemporaryDirectory() as d:
        d = Path(d)
        poses = d / "p.csv"
        with open(poses, "w") as f:
            make_poses.write_csv(make_poses.make_poses("tho8", 6, seed=1), f)
        assert P.read_poses(poses).shape == (6, 6)
        model = d / "m.json"
        model.write_text(json.dumps({**_tiny_model(), "inputs": [
            {"name": "chord_m", "min": 0.0, "max": 10.0},
            {"name": "tension_n", "min": 0.0, "max": 1000.0}]}))
        run = [sys.executable, str(HERE / "pipeline.py")]
        subprocess.run(run + ["batch", "--poses", str(poses), "--out", str(d / "o.jsonl")],
                       check=True, capture_output=True)
        lines = [json.loads(s) for s in (d / "o.jsonl").read_text().splitlines()]
        assert len(lines) == 6 and all(r["status"] == "ok" for r in lines)
        subprocess.run(run + ["kernels", "--poses", str(poses), "--robot", "tho8", "--warmup",
                              "2", "--out", str(d / "k.json"), "--model", str(model)],
                       check=True, capture_output=True)
        k = json.loads((d / "k.json").read_text())
        assert k["kernels"]["dsa"]["samples"] == 6
        assert k["kernels"]["icspa_cable"]["samples"] == 6
        subprocess.run(run + ["kernels", "--poses", str(poses), "--warmup", "0",
                              "--out", str(d / "k2.json")], check=True, capture_output=True)
        assert json.loads((d / "k2.json").read_text())["kernels"]["icspa_cable"] == "n/a"
        icspa = MODELS / "icspa.json"
        if icspa.exists():
            subprocess.run(run + ["kernels", "--poses", str(poses), "--warmup", "1", "--out",
                                  str(d / "k3.json"), "--model", str(icspa)],
                           check=True, capture_output=True)
            k = json.loads((d / "k3.json").read_text())
            assert k["kernels"]["icspa_cable"]["samples"] == 6
            assert 0.0 < k["counts"]["max_icspa_sag_correction_m"] < 2e-3
            assert k["method"]["icspa_cable"].startswith("IcspaModel")


# ----------------------------------------------------------------------------------------
# Coupled sag IK and sagging FK (sag_reference.py)
# ----------------------------------------------------------------------------------------

def _tho8_ea():
    robot = P.load_robot("tho8")
    return robot, S.axial_stiffness_n(robot, [P.MATERIALS["steel"]["youngs_modulus_pa"]] * 8)


def test_elastic_cable_jacobian_and_limits():
    robot, ea = _tho8_ea()
    w = float(robot.weight_n_per_m[0])
    args = (150.0, 4.0, -3.0, w, float(ea[0]))
    X = [119.0, -91.0, 5.0]
    J = np.array(S._jacobian(X, *args))
    for k in range(3):
        h = 1e-6 * max(1.0, abs(X[k]))
        xp, xm = list(X), list(X)
        xp[k] += h
        xm[k] -= h
        fd = (np.array(S._residual(xp, *args)) - np.array(S._residual(xm, *args))) / (2 * h)
        assert np.allclose(J[:, k], fd, rtol=1e-6, atol=1e-9), (k, J[:, k], fd)
    H, V, L0, res = S.solve_cable(*args)
    assert res <= TOL_FSOLVE
    cat = P.solve_catenary(150.0, 4.0, -3.0, w)
    # stretch: L0 ≈ L (1 − τ̄/EA); a huge EA gives the inextensible catenary
    assert 0.0 < cat.length_m - L0 < 2.0 * cat.length_m * 160.0 / ea[0]
    H2, V2, L2, _ = S.solve_cable(150.0, 4.0, -3.0, w, 1e18)
    assert abs(L2 - cat.length_m) <= 1e-12 * cat.length_m and abs(H2 - cat.H) <= 1e-7
    # the given-length inverse recovers (H, V)
    h, v, r = S.solve_cable_length(L0, 4.0, -3.0, w, float(ea[0]))
    assert r <= TOL_FSOLVE and abs(h - H) <= 1e-6 and abs(v - V) <= 1e-6


def test_coupled_sag_ik_is_the_fixed_point():
    robot, ea = _tho8_ea()
    for pose in ([0.1, 0.2, 1.0, 0.05, -0.03, 0.1], [-0.6, 0.4, 0.5, 0.0, 0.08, -0.1]):
        for cable_ea in (None, ea):
            rep = S.coupled_sag_ik(robot, pose, "dsa", cable_ea)
            assert rep["status"] == "ok", rep
            assert rep["equilibrium_residual"] <= 1e-8
            assert rep["equilibrium_residual"] < 1e-6 * P.sag_ik(robot, pose)[
                "equilibrium_residual"]
            tau = np.array([c["tension_n"] for c in rep["cables"]])
            assert np.all(tau >= robot.tension_min_n - 1e-9)
            assert all(c["tension_anchor_n"] <= robot.tension_max_n[c["index"]] + 1e-9
                       for c in rep["cables"])
            # T(τ*) = τ*: the method on the frozen A_cat(τ*) returns τ*
            ik = P.straight_ik(robot, pose)
            eav = np.full(8, math.inf) if cable_ea is None else cable_ea
            cab = S._cables_at(robot, ik, tau, eav)
            d = S._forces(cab) / tau[:, None]
            A = np.vstack((d.T, np.cross(ik.rb, d).T))
            again = P.dsa(A, P.gravity_wrench(robot, ik.rotation), robot.tension_min_n,
                          robot.tension_max_n)
            assert np.max(np.abs(again.tensions_n - tau)) <= 1e-7
    # massless cables: the coupled IK is the straight DSA
    light = P.Robot(**{**robot.__dict__, "weight_n_per_m": robot.weight_n_per_m * 1e-9})
    pose = [0.1, 0.2, 1.0, 0.05, -0.03, 0.1]
    ik = P.straight_ik(light, pose)
    straight = P.dsa(ik.structure, P.gravity_wrench(light, ik.rotation), light.tension_min_n,
                     light.tension_max_n)
    rep = S.coupled_sag_ik(light, pose)
    assert np.max(np.abs(np.array([c["tension_n"] for c in rep["cables"]])
                         - straight.tensions_n)) <= 1e-5


def test_sagging_fk_returns_the_ik_pose():
    robot, ea = _tho8_ea()
    pose = np.array([0.1, 0.2, 1.0, 0.05, -0.03, 0.1])
    rep = S.coupled_sag_ik(robot, pose.tolist(), "dsa", ea)
    lengths = [c["length_m"] for c in rep["cables"]]
    fk = S.sagging_fk(robot, lengths, pose + np.array(S.FK_PERTURBATION), ea)
    assert fk["status"] == "ok" and fk["residual"] <= 1e-8
    assert np.max(np.abs(np.array(fk["pose"]) - pose)) <= 1e-9
    assert max(abs(a["tension_n"] - b["tension_n"])
               for a, b in zip(fk["cables"], rep["cables"])) <= 1e-6
    # 1 mm longer cables: the platform hangs lower
    fk2 = S.sagging_fk(robot, [v + 1e-3 for v in lengths], pose, ea)
    assert fk2["status"] == "ok" and fk2["pose"][2] < pose[2] - 5e-4


def test_compare_fk_flags_differences():
    row = {"pose": [0.0, 0.0, 1.0, 0.0, 0.0, 0.0], "status": "ok",
           "cables": [{"index": 0, "tension_n": 100.0}]}
    rust = dict(row, status="converged")
    assert C.compare_fk([rust], [row])["ok"]
    moved = dict(row, pose=[0.0, 0.0, 1.0 + 1e-6, 0.0, 0.0, 0.0])
    assert C.compare_fk([rust], [moved])["pose_mismatch"] == 1
    assert C.compare_fk([dict(row, status="not_converged")], [row])["status_mismatch"] == 1


if __name__ == "__main__":
    tests = [(n, f) for n, f in sorted(globals().items()) if n.startswith("test_")
             and callable(f)]
    failed = skipped = 0
    for name, fn in tests:
        try:
            fn()
            print(f"PASS {name}")
        except unittest.SkipTest as e:
            skipped += 1
            print(f"SKIP {name}: {e}")
        except Exception as e:  # noqa: BLE001 – report every failure, keep going
            failed += 1
            print(f"FAIL {name}: {type(e).__name__}: {e}")
    print(f"{len(tests) - failed - skipped} passed, {failed} failed, {skipped} skipped")
    sys.exit(1 if failed else 0)
