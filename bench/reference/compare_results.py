#!/usr/bin/env python3
"""Compares the JSONL of ``cdpr ik … --cable catenary`` with ``pipeline.py batch``, pose by
pose, and prints the speed-up from the measured wall times.

    python compare_results.py RUST.jsonl PY.jsonl [--rust-s 0.21 --python-s 7.9]
                              [--rel-tol 1e-9] [--tension-tol 1e-6] [--out summary.json]

Rules:

* rows are matched by order (both sides write one line per input row); their poses must
  agree to 1e-12;
* statuses are compared (``ok`` vs anything else);
* where both are ``ok``, per cable: ``|L_rust − L_py| ≤ rel_tol · L_py`` for ``length_m``,
  and the tensions are compared with ``tension_tol`` N. A pose whose tensions differ is
  counted apart ("different LP vertex"): the DSA optimum is a vertex, and two exact
  simplex codes may stop at different vertices of a tied optimum; its lengths then differ
  through the sag and are not held to ``rel_tol``.

Exit status 0 when every pose that both solved with the same tensions agrees, 1 otherwise,
2 on unreadable input. Standard library only.
"""

from __future__ import annotations

import argparse
import json
import sys


def _load(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def compare(rust, py, rel_tol=1e-9, tension_tol=1e-6) -> dict:
    """Per-pose comparison; returns the summary dict (see the module docstring)."""
    s = {"rows_rust": len(rust), "rows_python": len(py), "both_ok": 0, "status_mismatch": 0,
         "pose_mismatch": 0, "tension_mismatch": 0, "length_mismatch": 0,
         "max_rel_length_diff": 0.0, "max_abs_length_diff_m": 0.0,
         "max_sag_correction_diff_m": 0.0, "max_tension_diff_n": 0.0, "examples": []}
    for row, (r, p) in enumerate(zip(rust, py)):
        if any(abs(a - b) > 1e-12 for a, b in zip(r.get("pose", []), p.get("pose", []))):
            s["pose_mismatch"] += 1
            continue
        r_ok, p_ok = r.get("status") == "ok", p.get("status") == "ok"
        if r_ok != p_ok:
            s["status_mismatch"] += 1
            if len(s["examples"]) < 5:
                s["examples"].append({"row": row, "rust": r.get("status"),
                                      "python": p.get("status")})
            continue
        if not r_ok:
            continue
        s["both_ok"] += 1
        rc, pc = r["cables"], p["cables"]
        dt = max(abs(a["tension_n"] - b["tension_n"]) for a, b in zip(rc, pc))
        s["max_tension_diff_n"] = max(s["max_tension_diff_n"], dt)
        if dt > tension_tol:
            s["tension_mismatch"] += 1
            continue
        rel = max(abs(a["length_m"] - b["length_m"]) / abs(b["length_m"])
                  for a, b in zip(rc, pc))
        dl = max(abs(a["length_m"] - b["length_m"]) for a, b in zip(rc, pc))
        ds = max((abs(a["sag_correction_m"] - b["sag_correction_m"]) for a, b in zip(rc, pc)
                  if "sag_correction_m" in a and "sag_correction_m" in b), default=0.0)
        s["max_rel_length_diff"] = max(s["max_rel_length_diff"], rel)
        s["max_abs_length_diff_m"] = max(s["max_abs_length_diff_m"], dl)
        s["max_sag_correction_diff_m"] = max(s["max_sag_correction_diff_m"], ds)
        if rel > rel_tol:
            s["length_mismatch"] += 1
            if len(s["examples"]) < 5:
                s["examples"].append({"row": row, "rel_length_diff": rel})
    s["ok"] = (s["rows_rust"] == s["rows_python"] and s["pose_mismatch"] == 0
               and s["length_mismatch"] == 0 and s["status_mismatch"] == 0)
    return s


def compare_fk(rust, py, pos_tol=1e-9, angle_tol=1e-9, tension_tol=1e-6) -> dict:
    """Sagging FK rows: Rust ``cdpr fk --format json`` lines against ``pipeline.py fk``
    lines, in order. Where both are ``ok``: largest |Δ position| (m), |Δ angle| (rad) and
    |Δτ| per cable (N); also each side's distance from the IK pose the lengths came from
    (``ik_pose`` of the Python row)."""
    s = {"rows_rust": len(rust), "rows_python": len(py), "both_ok": 0, "status_mismatch": 0,
         "pose_mismatch": 0, "tension_mismatch": 0, "max_position_diff_m": 0.0,
         "max_angle_diff_rad": 0.0, "max_tension_diff_n": 0.0,
         "max_rust_from_ik_pose_m": 0.0, "max_python_from_ik_pose_m": 0.0, "examples": []}
    def ok(row):  # `cdpr fk` says "converged", pipeline.py "ok"
        return row.get("status") in ("ok", "converged")

    for row, (r, p) in enumerate(zip(rust, py)):
        if ok(r) != ok(p):
            s["status_mismatch"] += 1
            if len(s["examples"]) < 5:
                s["examples"].append({"row": row, "rust": r.get("status"),
                                      "python": p.get("status")})
            continue
        if not ok(r):
            continue
        s["both_ok"] += 1
        dp = max(abs(a - b) for a, b in zip(r["pose"][:3], p["pose"][:3]))
        da = max(abs(a - b) for a, b in zip(r["pose"][3:], p["pose"][3:]))
        dt = max(abs(a["tension_n"] - b["tension_n"]) for a, b in zip(r["cables"], p["cables"]))
        ik = p.get("ik_pose", p["pose"])
        s["max_rust_from_ik_pose_m"] = max(s["max_rust_from_ik_pose_m"], max(
            abs(a - b) for a, b in zip(r["pose"][:3], ik[:3])))
        s["max_python_from_ik_pose_m"] = max(s["max_python_from_ik_pose_m"], max(
            abs(a - b) for a, b in zip(p["pose"][:3], ik[:3])))
        s["max_position_diff_m"] = max(s["max_position_diff_m"], dp)
        s["max_angle_diff_rad"] = max(s["max_angle_diff_rad"], da)
        s["max_tension_diff_n"] = max(s["max_tension_diff_n"], dt)
        if dp > pos_tol or da > angle_tol:
            s["pose_mismatch"] += 1
            if len(s["examples"]) < 5:
                s["examples"].append({"row": row, "position_diff_m": dp, "angle_diff_rad": da})
        elif dt > tension_tol:
            s["tension_mismatch"] += 1
    s["ok"] = (s["rows_rust"] == s["rows_python"] and s["status_mismatch"] == 0
               and s["pose_mismatch"] == 0 and s["tension_mismatch"] == 0)
    return s


def _main_fk(a, rust, py) -> int:
    s = compare_fk(rust, py, a.pos_tol, a.pos_tol, a.tension_tol)
    if a.out:
        with open(a.out, "w") as f:
            json.dump(s, f, indent=2)
    print(f"fk rows: rust {s['rows_rust']}, python {s['rows_python']}; both ok {s['both_ok']}; "
          f"status mismatches {s['status_mismatch']}; pose mismatches (> {a.pos_tol:g}) "
          f"{s['pose_mismatch']}; tension mismatches (> {a.tension_tol:g} N) "
          f"{s['tension_mismatch']}")
    print(f"max |Δr| {s['max_position_diff_m']:.3e} m, max |Δangle| "
          f"{s['max_angle_diff_rad']:.3e} rad, max |Δτ| {s['max_tension_diff_n']:.3e} N; "
          f"from the IK pose: rust {s['max_rust_from_ik_pose_m']:.3e} m, python "
          f"{s['max_python_from_ik_pose_m']:.3e} m")
    for ex in s["examples"]:
        print(f"  e.g. {ex}")
    return 0 if s["ok"] else 1


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="Compare cdpr and SciPy sag-IK JSONL outputs.")
    ap.add_argument("rust")
    ap.add_argument("python")
    ap.add_argument("--rel-tol", type=float, default=1e-9)
    ap.add_argument("--tension-tol", type=float, default=1e-6)
    ap.add_argument("--rust-s", type=float, help="wall time of the Rust run, s")
    ap.add_argument("--python-s", type=float, help="wall time of the Python run, s")
    ap.add_argument("--out", help="write the summary as JSON")
    ap.add_argument("--kind", choices=["ik", "fk"], default="ik",
                    help="ik: `cdpr ik` rows (decoupled or coupled); fk: `cdpr fk` rows")
    ap.add_argument("--pos-tol", type=float, default=1e-9,
                    help="fk: largest |Δ position| (m) and |Δ angle| (rad)")
    a = ap.parse_args(argv)
    try:
        rust, py = _load(a.rust), _load(a.python)
    except (OSError, json.JSONDecodeError) as e:
        print(f"compare_results.py: {e}", file=sys.stderr)
        return 2
    if a.kind == "fk":
        return _main_fk(a, rust, py)
    s = compare(rust, py, a.rel_tol, a.tension_tol)
    n = max(len(py), 1)
    if a.rust_s and a.python_s:
        s.update({"rust_s": a.rust_s, "python_s": a.python_s,
                  "rust_per_pose_us": a.rust_s / n * 1e6,
                  "python_per_pose_us": a.python_s / n * 1e6,
                  "speedup": a.python_s / a.rust_s})
    if a.out:
        with open(a.out, "w") as f:
            json.dump(s, f, indent=2)
    print(f"rows: rust {s['rows_rust']}, python {s['rows_python']}; both ok {s['both_ok']}; "
          f"status mismatches {s['status_mismatch']}; different LP vertex "
          f"{s['tension_mismatch']}; length mismatches (> {a.rel_tol:g} rel) "
          f"{s['length_mismatch']}")
    print(f"max |ΔL|/L {s['max_rel_length_diff']:.3e}, max |ΔL| {s['max_abs_length_diff_m']:.3e}"
          f" m, max |Δ sag| {s['max_sag_correction_diff_m']:.3e} m, max |Δτ| "
          f"{s['max_tension_diff_n']:.3e} N")
    if "speedup" in s:
        print(f"end to end: rust {s['rust_s']:.3f} s ({s['rust_per_pose_us']:.2f} µs/pose), "
              f"python {s['python_s']:.3f} s ({s['python_per_pose_us']:.1f} µs/pose): "
              f"{s['speedup']:.0f}× faster")
    for ex in s["examples"]:
        print(f"  e.g. {ex}")
    return 0 if s["ok"] else 1


if __name__ == "__main__":
    sys.exit(main())
