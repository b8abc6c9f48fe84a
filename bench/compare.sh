#!/usr/bin/env bash
# Side-by-side benchmark: the `cdpr` CLI and per-kernel Rust timings against the SciPy
# reference pipeline, same poses, same machine, one run each (SPEC §6: ≥ 500× faster per
# pose).
#
#   bash bench/compare.sh                      # tho8, 20000 poses, all cores for the batch
#   ROBOT=large16 COUNT=2000 bash bench/compare.sh
#
# Environment: ROBOT (tho8|large16), COUNT (batch poses, default 20000), KERNEL_COUNT
# (poses for the per-kernel timings, default min(COUNT, 2000): SciPy's QPA alone takes
# milliseconds a pose), SEED, THREADS (Rust batch worker threads, default: all cores; the
# output order is preserved and does not depend on it), PASSES (Rust kernel passes, 15),
# RUNS (runs of the Rust batch, default 5: one lasts ~0.1 s, so a single run is at the
# mercy of a neighbour's burst; the median wall and CPU times are reported, every run
# printed), MODEL (ICSPA model JSON, default models/icspa.json if it exists, else n/a),
# OUT (results folder, default bench/out), SAG_COUNT (poses of the coupled-IK rows, default
# min(COUNT, 200): SciPy's fixed point takes ~30 ms a pose), FK_COUNT (rows of the sagging-FK
# comparison, default min(SAG_COUNT, 100): ~0.1 s a pose in SciPy), FK_BENCH (1: the Rust FK
# time from `cargo bench --bench sag`, tho8 only; 0: skipped). Steps:
#   1. bench/reference/setup.sh          – the pinned numpy/scipy venv (network only here)
#   2. make_poses.py                      – the deterministic pose set (and its first
#                                           KERNEL_COUNT rows for the kernel timings)
#   3. `python pipeline.py batch`, timed end to end (interpreter start and numpy/scipy
#      imports included; its in-process time per pose is printed too)
#   4. cargo build --release (not timed), then `target/release/cdpr ik ROBOT --poses P.csv
#      --tension dsa --cable catenary --format jsonl`, timed end to end the same way
#      (process start, CSV parsed, solved, JSONL written to a new file, after a `sync`
#      so that no writeback of earlier output runs meanwhile), RUNS times
#   5. compare_results.py                 – per-pose agreement (lengths ≤ 1e-9 relative
#                                           where both are ok) and the speed-ups
#   6. `pipeline.py kernels` and the Rust `kernels` example (crates/cdpr/examples/kernels.rs)
#      on the same poses: per-kernel medians (ICSPA per cable with MODEL); with MODEL, also
#      `cdpr ik --cable icspa:MODEL` on the kernel poses against `pipeline.py icspa-check`
#      (the two ICSPA predictions must agree per cable to ≤ 1e-12 m)
#   7. coupled sag IK (dsa; catenary and elastic catenary) and sagging FK (elastic catenary)
#      against bench/reference/sag_reference.py (fsolve), row by row (details below)
#   8. one table (stdout and OUT/compare-ROBOT.md): SciPy, Rust and the ratio per kernel, for
#      the batch, the coupled IK and the sagging FK, with the load average and the largest
#      row-by-row differences.
# Exit status: 0 when both ran and agree; 1 when the Rust side is missing or disagrees.
set -euo pipefail

BENCH="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$BENCH/.." && pwd)"
REF="$BENCH/reference"
ROBOT="${ROBOT:-tho8}"
COUNT="${COUNT:-20000}"
KERNEL_COUNT="${KERNEL_COUNT:-$((COUNT < 2000 ? COUNT : 2000))}"
SEED="${SEED:-1}"
THREADS="${THREADS:-$(nproc)}"
PASSES="${PASSES:-15}"
OUT="${OUT:-$BENCH/out}"
MODEL="${MODEL:-}"
if [ -z "$MODEL" ] && [ -f "$ROOT/models/icspa.json" ]; then
    MODEL="$ROOT/models/icspa.json"
fi
PY="$REF/.venv/bin/python"
mkdir -p "$OUT"

# timed NAME CMD…: runs CMD (stdout and stderr as the caller redirects them inside CMD),
# sets NAME_S (wall seconds) and NAME_CPU (user + system seconds of CMD and its children).
# CPU time is printed too: on a shared machine the wall clock also counts other processes.
timed() {
    local name=$1 tf rc=0
    shift
    tf=$(mktemp)
    { TIMEFORMAT='%R %U %S'; time "$@"; } 2>"$tf" || rc=$?
    read -r real user sys < <(tail -n 1 "$tf")
    rm -f "$tf"
    printf -v "${name}_S" '%s' "$real"
    printf -v "${name}_CPU" '%s' "$(awk -v u="$user" -v s="$sys" 'BEGIN { print u + s }')"
    return "$rc"
}
load() { cut -d' ' -f1-3 /proc/loadavg; }

bash "$REF/setup.sh"
POSES="$OUT/poses-$ROBOT.csv"
KPOSES="$OUT/poses-$ROBOT-kernels.csv"
"$PY" "$REF/make_poses.py" --robot "$ROBOT" --count "$COUNT" --seed "$SEED" --out "$POSES"
head -n "$((KERNEL_COUNT + 1))" "$POSES" >"$KPOSES"
echo "poses: $POSES ($COUNT, seed $SEED); kernels on the first $KERNEL_COUNT"
echo "machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores; load $(load)"

status=0
# Rust first (build not timed), so a build failure is reported before the long Python run.
if ! (cd "$ROOT" && cargo build --release --quiet -p cdpr-cli &&
      cargo build --release --quiet -p cdpr --example kernels); then
    echo "compare.sh: cargo build --release failed; no Rust side to compare" >&2
    status=1
fi

PY_OUT="$OUT/python-$ROBOT.jsonl"
PY_SUMMARY="$OUT/python-$ROBOT.summary.json"
python_batch() {
    "$PY" "$REF/pipeline.py" batch --robot "$ROBOT" --poses "$POSES" --tension dsa \
        --out "$PY_OUT" 2>"$PY_SUMMARY"
}
LOAD_PY_BEFORE=$(load)
rm -f "$PY_OUT"
sync
timed PY python_batch
LOAD_PY_AFTER=$(load)
echo "python batch end to end: wall $PY_S s, cpu $PY_CPU s (load $LOAD_PY_BEFORE → $LOAD_PY_AFTER)"
echo "  in-process: $(cat "$PY_SUMMARY")"

RUST_OUT="$OUT/rust-$ROBOT.jsonl"
IK_ARGS=(ik "$ROBOT" --poses "$POSES" --tension dsa --cable catenary --format jsonl)
binary_ik() {
    RAYON_NUM_THREADS="$THREADS" "$ROOT/target/release/cdpr" "${IK_ARGS[@]}" >"$RUST_OUT"
}
RUNS="${RUNS:-5}"
# rust_batch: RUNS timed runs of binary_ik, each into a fresh file (truncating the previous
# run's 50 MB would be timed too); RUST_S / RUST_CPU = the medians.
rust_batch() {
    local walls=() cpus=() k
    for ((k = 0; k < RUNS; k++)); do
        # A fresh file, and no writeback of earlier output (the previous run's 50 MB, the
        # SciPy results) competing for the two cores during the timed run.
        rm -f "$RUST_OUT"
        sync
        timed RUST binary_ik || return 1
        walls+=("$RUST_S") cpus+=("$RUST_CPU")
    done
    echo "rust batch runs, wall s: ${walls[*]}; cpu s: ${cpus[*]}"
    median() { printf '%s\n' "$@" | sort -g | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }
    RUST_S=$(median "${walls[@]}") RUST_CPU=$(median "${cpus[@]}")
}
RUST_S=nan RUST_CPU=nan LOAD_RS_BEFORE=$(load) LOAD_RS_AFTER=
if [ "$status" = 0 ]; then
    if rust_batch; then
        LOAD_RS_AFTER=$(load)
        echo "rust batch end to end ($THREADS threads), median of $RUNS: wall $RUST_S s," \
             "cpu $RUST_CPU s (load $LOAD_RS_BEFORE → $LOAD_RS_AFTER)"
        echo "-- agreement, and speed-up by CPU time:"
        { "$PY" "$REF/compare_results.py" "$RUST_OUT" "$PY_OUT" --rust-s "$RUST_CPU" \
            --python-s "$PY_CPU" | grep '^end to end'; } || true
        echo "-- agreement, and speed-up by wall clock (end to end, both processes):"
        "$PY" "$REF/compare_results.py" "$RUST_OUT" "$PY_OUT" --rust-s "$RUST_S" \
            --python-s "$PY_S" --out "$OUT/compare-$ROBOT.json" || status=$?
    else
        echo "compare.sh: the Rust command failed" >&2
        status=1
    fi
fi

MODEL_ARGS=()
[ -n "$MODEL" ] && MODEL_ARGS=(--model "$MODEL")
"$PY" "$REF/pipeline.py" kernels --robot "$ROBOT" --poses "$KPOSES" "${MODEL_ARGS[@]}" \
    --out "$OUT/kernels-$ROBOT.json"
RUST_KERNELS="$OUT/kernels-rust-$ROBOT.json"
if [ "$status" = 0 ] || [ -x "$ROOT/target/release/examples/kernels" ]; then
    "$ROOT/target/release/examples/kernels" "$KPOSES" "$ROBOT" "$PASSES" ${MODEL:+"$MODEL"} \
        >"$RUST_KERNELS" || { echo "compare.sh: Rust kernels failed" >&2; status=1; }
fi

# ICSPA agreement: the CLI's per-cable predictions against the Python IcspaModel.
ICSPA_CHECK="$OUT/icspa-check-$ROBOT.json"
rm -f "$ICSPA_CHECK"
if [ -n "$MODEL" ] && [ -x "$ROOT/target/release/cdpr" ]; then
    RUST_ICSPA="$OUT/rust-icspa-$ROBOT.jsonl"
    if "$ROOT/target/release/cdpr" ik "$ROBOT" --poses "$KPOSES" --tension dsa \
        --cable "icspa:$MODEL" --format jsonl >"$RUST_ICSPA"; then
        "$PY" "$REF/pipeline.py" icspa-check --robot "$ROBOT" --model "$MODEL" \
            --rust "$RUST_ICSPA" >"$ICSPA_CHECK" ||
            { echo "compare.sh: ICSPA check failed: $(cat "$ICSPA_CHECK")" >&2; status=1; }
        echo "ICSPA agreement (Python vs cdpr ik --cable icspa): $(cat "$ICSPA_CHECK")"
    else
        echo "compare.sh: cdpr ik --cable icspa:$MODEL failed" >&2
        status=1
    fi
fi

# Coupled sag IK and sagging FK against pipeline.py's fsolve formulations (sag_reference.py),
# on the first SAG_COUNT poses (SciPy's coupled IK costs ~30 ms a pose, its FK ~0.1 s).
#   coupled IK, dsa, catenary and elastic catenary: `pipeline.py coupled` on the subset;
#     `cdpr ik --coupling coupled` with RAYON_NUM_THREADS=1, timed end to end on all COUNT
#     poses (one thread, process start included: the per-pose figure is wall / COUNT), its
#     first SAG_COUNT rows compared row by row (lengths ≤ 1e-9 relative, tensions ≤ 1e-6 N);
#   sagging FK, elastic catenary: the lengths of the first FK_COUNT ok rows of the Rust
#     coupled elastic-catenary IK; `pipeline.py fk` (fsolve from the IK pose + FK_PERTURBATION)
#     against `cdpr fk --cable elastic-catenary --format json` per row (default start);
#     poses ≤ 1e-9 m / rad, tensions ≤ 1e-6 N. The per-row `cdpr fk` process is not timed:
#     the Rust FK time per pose is the criterion median of `cargo bench -p cdpr --bench sag
#     sagging_fk_per_pose/tho8/elastic-catenary` (its own 64 cold poses; FK_BENCH=0 skips).
SAG_COUNT="${SAG_COUNT:-$((COUNT < 200 ? COUNT : 200))}"
FK_COUNT="${FK_COUNT:-$((SAG_COUNT < 100 ? SAG_COUNT : 100))}"
FK_BENCH="${FK_BENCH:-1}"
SPOSES="$OUT/poses-$ROBOT-sag.csv"
head -n "$((SAG_COUNT + 1))" "$POSES" >"$SPOSES"
SAG_JSON="$OUT/sag-rows-$ROBOT.json"
echo "{}" >"$SAG_JSON"
sag_row() {  # sag_row KEY JSON: adds one entry to SAG_JSON
    "$PY" - "$SAG_JSON" "$1" "$2" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); d[sys.argv[2]] = json.loads(sys.argv[3])
json.dump(d, open(sys.argv[1], "w"), indent=2)
PY
}
for CABLE in catenary elastic-catenary; do
    PYC="$OUT/python-coupled-$CABLE-$ROBOT.jsonl"
    RSC="$OUT/rust-coupled-$CABLE-$ROBOT.jsonl"
    LOAD_A=$(load)
    "$PY" "$REF/pipeline.py" coupled --robot "$ROBOT" --poses "$SPOSES" --tension dsa \
        --cable "$CABLE" --out "$PYC" 2>"$PYC.summary.json" ||
        { echo "compare.sh: pipeline.py coupled failed: $(cat "$PYC.summary.json")" >&2; status=1; continue; }
    echo "python coupled $CABLE ($SAG_COUNT poses, load $LOAD_A → $(load)): $(cat "$PYC.summary.json")"
    [ -x "$ROOT/target/release/cdpr" ] || continue
    coupled_ik() {
        RAYON_NUM_THREADS=1 "$ROOT/target/release/cdpr" ik "$ROBOT" --poses "$POSES" \
            --tension dsa --coupling coupled --cable "$CABLE" --format jsonl >"$RSC"
    }
    walls=()
    for ((k = 0; k < 3; k++)); do
        rm -f "$RSC"; sync
        timed RC coupled_ik || { echo "compare.sh: cdpr ik --coupling coupled failed" >&2; status=1; break; }
        walls+=("$RC_S")
    done
    [ "${#walls[@]}" = 3 ] || continue
    RC_S=$(printf '%s\n' "${walls[@]}" | sort -g | sed -n 2p)
    echo "rust coupled $CABLE, $COUNT poses, one thread, wall s: ${walls[*]} (median $RC_S; load $(load))"
    head -n "$SAG_COUNT" "$RSC" >"$RSC.subset"
    "$PY" "$REF/compare_results.py" "$RSC.subset" "$PYC" --out "$OUT/compare-coupled-$CABLE-$ROBOT.json" ||
        status=1
    sag_row "coupled-$CABLE" "$("$PY" - "$PYC.summary.json" "$OUT/compare-coupled-$CABLE-$ROBOT.json" "$RC_S" "$COUNT" "$LOAD_A → $(load)" <<'PY'
import json, sys
py, cmp = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
print(json.dumps({"python_median_us": py["median_us"], "python_poses": py["poses"],
                  "rust_us": float(sys.argv[3]) / int(sys.argv[4]) * 1e6, "compare": cmp,
                  "load": sys.argv[5]}))
PY
)"
done

RSE="$OUT/rust-coupled-elastic-catenary-$ROBOT.jsonl.subset"
if [ -f "$RSE" ] && [ -x "$ROOT/target/release/cdpr" ]; then
    FKIN="$OUT/fk-lengths-$ROBOT.jsonl"
    grep '"status":"ok"' "$RSE" | head -n "$FK_COUNT" >"$FKIN" || true
    PYF="$OUT/python-fk-$ROBOT.jsonl" RSF="$OUT/rust-fk-$ROBOT.jsonl"
    LOAD_A=$(load)
    "$PY" "$REF/pipeline.py" fk --robot "$ROBOT" --lengths "$FKIN" --cable elastic-catenary \
        --out "$PYF" 2>"$PYF.summary.json" || status=1
    echo "python sagging FK ($(wc -l <"$FKIN") rows, load $LOAD_A → $(load)): $(cat "$PYF.summary.json")"
    "$PY" - "$FKIN" >"$OUT/fk-lengths-$ROBOT.txt" <<'PY'
import json, sys
for line in open(sys.argv[1]):
    print(",".join(repr(c["length_m"]) for c in json.loads(line)["cables"]))
PY
    : >"$RSF"
    while read -r LENGTHS; do
        "$ROOT/target/release/cdpr" fk "$ROBOT" --lengths "$LENGTHS" --cable elastic-catenary \
            --format json | tr -d ' \n' >>"$RSF" || echo -n '{"status":"cli_error"}' >>"$RSF"
        echo >>"$RSF"
    done <"$OUT/fk-lengths-$ROBOT.txt"
    "$PY" "$REF/compare_results.py" --kind fk "$RSF" "$PYF" --out "$OUT/compare-fk-$ROBOT.json" ||
        status=1
    FK_US=null
    if [ "$FK_BENCH" = 1 ] && [ "$ROBOT" = tho8 ]; then
        (cd "$ROOT" && cargo bench -q -p cdpr --bench sag -- --measurement-time 2 \
            --warm-up-time 1 'sagging_fk_per_pose/tho8/elastic-catenary$' >/dev/null 2>&1) &&
        FK_US=$(find "$ROOT/target/criterion/sagging_fk_per_pose" -path '*elastic-catenary/new/estimates.json' \
            -newer "$FKIN" -print0 | xargs -0 -r "$PY" -c '
import json, sys
print(json.load(open(sys.argv[1]))["median"]["point_estimate"] / 1e3)') || FK_US=null
        [ -n "$FK_US" ] || FK_US=null
    fi
    sag_row fk-elastic-catenary "$("$PY" - "$PYF.summary.json" "$OUT/compare-fk-$ROBOT.json" "$FK_US" "$LOAD_A → $(load)" <<'PY'
import json, sys
py, cmp = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
print(json.dumps({"python_median_us": py["median_us"], "python_poses": py["poses"],
                  "rust_us": json.loads(sys.argv[3]), "compare": cmp, "load": sys.argv[4]}))
PY
)"
    echo "rust sagging FK per pose (criterion median, cargo bench --bench sag): $FK_US µs"
fi

"$PY" - "$OUT/kernels-$ROBOT.json" "$RUST_KERNELS" "$PY_SUMMARY" "$COUNT" "$PY_S" "$PY_CPU" \
    "$RUST_S" "$RUST_CPU" "$THREADS" "$LOAD_PY_BEFORE → $LOAD_PY_AFTER" \
    "$LOAD_RS_BEFORE → $LOAD_RS_AFTER" "$(load)" "$OUT/compare-$ROBOT.md" "$ICSPA_CHECK" \
    "$SAG_JSON" <<'PY'
import json, math, os, sys
(pyk, rsk, pys, count, py_s, py_cpu, rs_s, rs_cpu, threads, load_py, load_rs, load_now,
 md, icspa_check, sag_json) = sys.argv[1:]
count = int(count)
py = json.load(open(pyk))
try:
    rs_all = json.load(open(rsk))
    rs = rs_all["kernels"]
except (OSError, ValueError, KeyError):
    rs_all, rs = {}, {}
summary = json.load(open(pys))

def pyv(k):
    v = py["kernels"].get(k)
    return v["median_us"] if isinstance(v, dict) else None

def rsv(k):
    v = rs.get(k)
    return v["median_us"] if isinstance(v, dict) else None

def f(x, unit="µs"):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "n/a"
    return f"{x:.3g} {unit}" if x < 100 else f"{x:,.0f} {unit}"

rows = [
    ("straight IK + A, per pose", pyv("straight_ik"), rsv("straight_ik")),
    ("DSA (dual simplex), per pose", pyv("dsa"), rsv("dsa")),
    ("QPA, per pose", pyv("qpa"), rsv("qpa")),
    ("TRDA, per cable", pyv("trda_cable"), rsv("trda_cable")),
    ("decoupled sag IK (DSA + catenary), per pose", pyv("sag_ik_dsa_catenary"),
     rsv("sag_ik_dsa_catenary")),
    ("ICSPA, per cable", pyv("icspa_cable"), rsv("icspa_cable")),
]
rs_s, rs_cpu = float(rs_s), float(rs_cpu)
rows += [
    (f"batch, {count} poses, in-process (SciPy) vs end to end (cdpr, {threads} threads, "
     f"median of {os.environ.get('RUNS', '5')} runs), wall per pose", summary["per_pose_us"], rs_s / count * 1e6),
    ("batch, end to end (both processes), wall per pose", float(py_s) / count * 1e6,
     rs_s / count * 1e6),
    ("batch, end to end, CPU (user + sys) per pose", float(py_cpu) / count * 1e6,
     rs_cpu / count * 1e6),
]
try:
    sag = json.load(open(sag_json))
except (OSError, ValueError):
    sag = {}
for key, label in (("coupled-catenary", "coupled sag IK (DSA + catenary)"),
                   ("coupled-elastic-catenary", "coupled sag IK (DSA + elastic catenary)")):
    if key in sag:
        rows.append((f"{label}, per pose: SciPy fixed point (median of "
                     f"{sag[key]['python_poses']}) vs `cdpr ik --coupling coupled` end to end, "
                     f"one thread, wall / {count}", sag[key]["python_median_us"],
                     sag[key]["rust_us"]))
if "fk-elastic-catenary" in sag:
    rows.append((f"sagging FK (elastic catenary), per pose: SciPy fsolve (median of "
                 f"{sag['fk-elastic-catenary']['python_poses']}) vs criterion median "
                 "(`cargo bench --bench sag`, tho8, cold)",
                 sag["fk-elastic-catenary"]["python_median_us"],
                 sag["fk-elastic-catenary"]["rust_us"]))
lines = ["| kernel | SciPy | Rust | SciPy / Rust |", "|---|---:|---:|---:|"]
for name, a, b in rows:
    ratio = (f"{a / b:,.0f}×" if a / b >= 10 else f"{a / b:.2g}×") \
        if a and b and not math.isnan(b) else "n/a"
    lines.append(f"| {name} | {f(a)} | {f(b)} | {ratio} |")
env = py.get("environment", {})
lines += ["",
          f"Kernels: medians over {py['counts']['poses']} poses (SciPy: per pose, "
          "`time.perf_counter`; Rust: median over 64-unit blocks of the mean per unit, "
          "one thread, `crates/cdpr/examples/kernels.rs`). Cold starts on both sides.",
          f"Load average (1/5/15 min): SciPy batch {load_py}; cdpr batch {load_rs}; "
          f"after the kernels {load_now}. SciPy kernels: {env.get('load_average_1_5_15min')}"
          f" → {env.get('load_average_after')}.",
          f"Python {env.get('python')}, numpy {env.get('numpy')}, scipy {env.get('scipy')}."]
if isinstance(py["kernels"].get("icspa_cable"), dict) or isinstance(rs.get("icspa_cable"), dict):
    lines.append(f"ICSPA per cable ({rs_all.get('icspa_model', 'n/a')} model): SciPy side "
                 f"{py.get('method', {}).get('icspa_cable', 'n/a')}; Rust "
                 "`IcspaModel::predict_weight` per cable, the call `cdpr ik --cable "
                 "icspa:FILE` makes (domain flag included).")
try:
    chk = json.load(open(icspa_check))
    lines.append(f"ICSPA agreement (Python vs `cdpr ik --cable icspa`): largest |Δ| "
                 f"{chk['max_abs_diff_m']:.3g} m over {chk['cables']} cables, "
                 f"{chk['in_domain_mismatch']} in-domain flag mismatches "
                 f"({'ok' if chk['ok'] else 'DISAGREE'}, tolerance {chk['tol_m']:g} m).")
except (OSError, ValueError, KeyError):
    pass
for key in ("coupled-catenary", "coupled-elastic-catenary"):
    if key in sag:
        c = sag[key]["compare"]
        lines.append(f"Agreement, {key} (first {c['rows_python']} rows, load {sag[key]['load']}):"
                     f" both ok {c['both_ok']}, status mismatches {c['status_mismatch']}, "
                     f"tension mismatches {c['tension_mismatch']}, length mismatches "
                     f"{c['length_mismatch']}; max |ΔL|/L {c['max_rel_length_diff']:.2g}, "
                     f"max |ΔL| {c['max_abs_length_diff_m']:.2g} m, max |Δτ| "
                     f"{c['max_tension_diff_n']:.2g} N.")
if "fk-elastic-catenary" in sag:
    c = sag["fk-elastic-catenary"]["compare"]
    lines.append(f"Agreement, sagging FK (elastic catenary, the lengths of the coupled IK, "
                 f"load {sag['fk-elastic-catenary']['load']}): {c['rows_python']} rows, both "
                 f"ok {c['both_ok']}, status mismatches {c['status_mismatch']}, pose "
                 f"mismatches {c['pose_mismatch']}; max |Δr| {c['max_position_diff_m']:.2g} m,"
                 f" max |Δangle| {c['max_angle_diff_rad']:.2g} rad, max |Δτ| "
                 f"{c['max_tension_diff_n']:.2g} N; distance from the IK pose: cdpr "
                 f"{c['max_rust_from_ik_pose_m']:.2g} m, SciPy "
                 f"{c['max_python_from_ik_pose_m']:.2g} m.")
text = "\n".join(lines)
print(text)
open(md, "w").write(text + "\n")
PY
echo "results in $OUT"
exit "$status"
