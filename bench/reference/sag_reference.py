"""Coupled sag IK and the sagging forward problem, written with ``scipy.optimize.fsolve``.

The reference side of the ``bench/compare.sh`` rows for ``cdpr ik --coupling coupled`` and
``cdpr fk --cable catenary|elastic-catenary`` (SPEC §3.4 "coupled", §3.5). Written
independently of the Rust solvers (which use Newton on the whole KKT system): the simplest
correct formulation a SciPy user would write.

* :func:`solve_cable` – one cable, platform-end tension ``τ`` given: thesis eq. 4.38
  (``ea = inf``) or Irvine's elastic catenary (SPEC §3.3: ``H·L0/EA`` added to ``x``,
  ``(V·L0 − w·L0²/2)/EA`` to ``z``), unknowns ``[H, V, L0]``, ``fsolve`` with the analytic
  Jacobian.
* :func:`solve_cable_length` – one cable, unstrained length ``L0`` and end point given:
  the two end-point equations in ``[H, V]`` (``fsolve``, analytic Jacobian).
* :func:`coupled_sag_ik` – the redundancy resolution ``cdpr`` documents
  (``crates/cdpr/src/sag/coupled.rs``): the fixed point ``τ* = T(τ*)`` of the tension
  method ``T`` (dsa: ``linprog`` HiGHS dual simplex; qpa: SLSQP) applied to the frozen
  structure matrix ``A_cat(τ)`` (column i = ``[d_i; (R b_i) × d_i]``, ``d_i`` the unit pull
  of cable i's catenary at its own ``τ_i``), with the upper bound applied to the larger of
  the two end tensions (``τ_i ≤ τ_max − (τ_anchor,i − τ_i)``, evaluated at the iterate).
  Plain fixed-point iteration ``τ ← T(τ)`` from the straight solution, until
  ``max |Δτ| ≤ tol_n`` (1e-9 N).
* :func:`sagging_fk` – ``fsolve`` on the platform's static equilibrium (the pose
  components of the motion pattern are the unknowns; each residual evaluation solves every
  cable for its given ``L0`` with :func:`solve_cable_length`, warm-started from the previous
  evaluation). Start: the caller's pose (``bench/compare.sh`` passes the IK pose the lengths
  came from, perturbed by :data:`FK_PERTURBATION`), not ``cdpr``'s default start.
"""

from __future__ import annotations

import math
from typing import Optional, Sequence

import numpy as np
from scipy.optimize import fsolve

from pipeline import (TENSION_METHODS, Robot, cable_plane, catenary_guess, catenary_jacobian,
                      catenary_residual, gravity_wrench, straight_ik)

#: Fixed-point tolerance of the coupled IK, N (largest tension change of the last step).
COUPLED_TOL_N = 1e-9
#: Iteration cap of the fixed point (a status, not an exception, when reached).
COUPLED_MAX_ITER = 200
#: Offset added to the IK pose to start the FK: x, y, z (m), rx, ry, rz (rad). Larger
#: offsets make fsolve stall on some tho8 poses (the stiff steel cables go slack or taut by
#: mm): measured on 100 coupled-IK poses, (4, −3, 5 mm; 2, −2, 3 mrad) left 4 not converged,
#: (2, −1.5, 2.5 mm; 1, −1, 1.5 mrad) 1, this one none.
FK_PERTURBATION = (0.001, -0.001, 0.001, 0.001, -0.001, 0.001)


def axial_stiffness_n(robot: Robot, material_modulus_pa: Sequence[float]) -> np.ndarray:
    """``EA = E·π d²/4`` per cable."""
    return np.asarray(material_modulus_pa) * math.pi * robot.diameter_m ** 2 / 4.0


def _residual(X, tau, x_m, z_m, w, ea):
    f = catenary_residual(X, tau, x_m, z_m, w)
    if math.isfinite(ea):
        H, V, L = float(X[0]), float(X[1]), float(X[2])
        f[0] += H * L / ea
        f[1] += (V * L - 0.5 * w * L * L) / ea
    return f


def _jacobian(X, tau, x_m, z_m, w, ea):
    J = catenary_jacobian(X, tau, x_m, z_m, w)
    if math.isfinite(ea):
        H, V, L = float(X[0]), float(X[1]), float(X[2])
        J[0][0] += L / ea
        J[0][2] += H / ea
        J[1][1] += L / ea
        J[1][2] += (V - w * L) / ea
    return J


def solve_cable(tau: float, x_m: float, z_m: float, w: float, ea: float = math.inf,
                xtol: float = 1e-13):
    """``(H, V, L0, residual)`` of one cable at platform-end tension ``tau`` (``fsolve``)."""
    x0 = catenary_guess(tau, x_m, z_m, w)
    if math.isfinite(ea):
        x0[2] /= 1.0 + tau / ea
    sol, info, _ier, _msg = fsolve(_residual, x0, args=(tau, x_m, z_m, w, ea),
                                   fprime=_jacobian, full_output=True, xtol=xtol)
    return float(sol[0]), float(sol[1]), float(sol[2]), float(np.max(np.abs(info["fvec"])))


def solve_cable_length(length_m: float, x_m: float, z_m: float, w: float,
                       ea: float = math.inf, guess=None, xtol: float = 1e-13):
    """``(H, V, residual)`` of one cable of unstrained length ``length_m`` whose platform end
    is at ``(x_m, z_m)`` (the end-point equations F1, F2 with ``L0`` fixed)."""
    if guess is None:
        c = math.hypot(x_m, z_m)
        guess = catenary_guess(100.0, x_m, z_m, w)[:2] if c > 0 else [0.0, 100.0]

    def f(hv):
        return _residual([hv[0], hv[1], length_m], 0.0, x_m, z_m, w, ea)[:2]

    def jac(hv):
        J = _jacobian([hv[0], hv[1], length_m], 0.0, x_m, z_m, w, ea)
        return [J[0][:2], J[1][:2]]

    sol, info, _ier, _msg = fsolve(f, guess, fprime=jac, full_output=True, xtol=xtol)
    return float(sol[0]), float(sol[1]), float(np.max(np.abs(info["fvec"])))


def _cables_at(robot, ik, tau, ea):
    """Per cable ``(H, V, L0, residual, xhat)`` at tensions ``tau``."""
    out = []
    for i in range(robot.cable_count):
        x_m, z_m, xhat = cable_plane(robot.anchors[i], ik.platform_points[i])
        out.append(solve_cable(float(tau[i]), x_m, z_m, float(robot.weight_n_per_m[i]),
                               float(ea[i])) + (xhat, x_m, z_m))
    return out


def _forces(cables):
    """Pull of each cable on the platform, ``−(H x̂ + V ẑ)``, (m, 3)."""
    return np.array([[-c[0] * c[4][0], -c[0] * c[4][1], -c[1]] for c in cables])


def coupled_sag_ik(robot: Robot, pose: Sequence[float], tension: str = "dsa",
                   ea: Optional[np.ndarray] = None, tol_n: float = COUPLED_TOL_N,
                   max_iter: int = COUPLED_MAX_ITER) -> dict:
    """Coupled sag IK of one pose: the fixed point ``τ = T(τ)`` (module docstring).

    ``ea`` per cable (``None``: inextensible catenary). Returns a dict shaped like one JSON
    line of ``cdpr ik --coupling coupled``; ``status`` is ``ok``, ``infeasible`` (the
    method has no solution within the bounds at some iterate, the straight one included)
    or ``not_converged`` (``max_iter`` reached).
    """
    ea = np.full(robot.cable_count, math.inf) if ea is None else np.asarray(ea, float)
    method = TENSION_METHODS[tension]
    ik = straight_ik(robot, pose)
    w = gravity_wrench(robot, ik.rotation)
    tmin, tmax = robot.tension_min_n, robot.tension_max_n
    report = {"pose": [float(v) for v in pose], "status": "ok", "tension_method": tension,
              "cable_model": "catenary" if np.all(np.isinf(ea)) else "elastic-catenary",
              "coupling": "coupled"}
    sol = method(ik.structure, w, tmin, tmax)
    iterations = 0
    step = math.inf
    if sol.status == "feasible":
        tau = sol.tensions_n
        while iterations < max_iter:
            cables = _cables_at(robot, ik, tau, ea)
            d = _forces(cables) / tau[:, None]
            A = np.vstack((d.T, np.cross(ik.rb, d).T))[list(robot.rows)]
            anchor = np.array([math.hypot(c[0], c[1] - robot.weight_n_per_m[i] * c[2])
                               for i, c in enumerate(cables)])
            upper = np.minimum(tmax, tmax - (anchor - tau))
            sol = method(A, w, tmin, upper)
            iterations += 1
            if sol.status != "feasible":
                break
            step = float(np.max(np.abs(sol.tensions_n - tau)))
            tau = sol.tensions_n
            if step <= tol_n:
                break
    report["iterations"] = iterations
    report["fixed_point_step_n"] = step
    if sol.status != "feasible":
        report["status"] = "infeasible"
        report["cables"] = [{"index": i, "chord_m": float(c)} for i, c in enumerate(ik.chord_m)]
        return report
    if step > tol_n:
        report["status"] = "not_converged"
    cables = _cables_at(robot, ik, tau, ea)
    f = _forces(cables)
    wrench = np.concatenate((f.sum(axis=0), np.cross(ik.rb, f).sum(axis=0)))
    report["equilibrium_residual"] = float(np.linalg.norm(wrench[list(robot.rows)] + w))
    report["catenary_residual"] = max(c[3] for c in cables)
    report["cables"] = [{
        "index": i, "chord_m": float(ik.chord_m[i]), "length_m": c[2],
        "tension_n": float(tau[i]),
        "tension_anchor_n": math.hypot(c[0], c[1] - robot.weight_n_per_m[i] * c[2]),
        "H_n": c[0], "V_n": c[1]} for i, c in enumerate(cables)]
    return report


def sagging_fk(robot: Robot, lengths_m: Sequence[float], start: Sequence[float],
               ea: Optional[np.ndarray] = None, xtol: float = 1e-13,
               factor: float = 100.0) -> dict:
    """Sagging forward problem: the pose where the platform hangs in equilibrium on cables
    of unstrained lengths ``lengths_m`` (``fsolve`` from ``start``; module docstring).

    Returns ``{"pose", "status" (ok | not_converged), "residual" (‖equilibrium‖, N),
    "nfev", "cables": [{index, H_n, V_n, tension_n, chord_m}]}``.
    """
    ea = np.full(robot.cable_count, math.inf) if ea is None else np.asarray(ea, float)
    rows = list(robot.rows)  # the pose components of the pattern have the rows' indices
    base = np.array(start, dtype=float)
    warm: list = [None] * robot.cable_count

    def cables_at(q):
        pose = base.copy()
        pose[rows] = q
        ik = straight_ik(robot, pose)
        out = []
        for i in range(robot.cable_count):
            x_m, z_m, xhat = cable_plane(robot.anchors[i], ik.platform_points[i])
            H, V, res = solve_cable_length(float(lengths_m[i]), x_m, z_m,
                                           float(robot.weight_n_per_m[i]), float(ea[i]),
                                           warm[i])
            if math.isfinite(H) and math.isfinite(V) and res < 1e-6:
                warm[i] = [H, V]
            out.append((H, V, res, xhat, ik.chord_m[i]))
        return ik, out

    def equilibrium(q):
        ik, cab = cables_at(q)
        f = np.array([[-c[0] * c[3][0], -c[0] * c[3][1], -c[1]] for c in cab])
        wr = np.concatenate((f.sum(axis=0), np.cross(ik.rb, f).sum(axis=0)))
        return (wr + np.concatenate((robot.mass_kg * robot.gravity,
                                     np.cross(ik.rotation @ robot.com_m,
                                              robot.mass_kg * robot.gravity))))[rows]

    q, info, _ier, _msg = fsolve(equilibrium, base[rows], full_output=True, xtol=xtol,
                                 factor=factor)
    pose = base.copy()
    pose[rows] = q
    resid = float(np.linalg.norm(equilibrium(q)))
    _ik, cab = cables_at(q)
    worst_cable = max(c[2] for c in cab)
    return {"pose": [float(v) for v in pose],
            "status": "ok" if resid <= 1e-6 and worst_cable <= 1e-9 else "not_converged",
            "residual": resid, "nfev": int(info["nfev"]),
            "cables": [{"index": i, "H_n": c[0], "V_n": c[1], "tension_n": math.hypot(c[0], c[1]),
                        "chord_m": float(c[4])} for i, c in enumerate(cab)]}


__all__ = ["solve_cable", "solve_cable_length", "coupled_sag_ik", "sagging_fk",
           "axial_stiffness_n", "gravity_wrench", "FK_PERTURBATION"]
