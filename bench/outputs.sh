#!/usr/bin/env bash
# Writes the output of a fixed set of `cdpr` commands into a folder, so that two builds can
# be compared byte for byte (`diff -r A B`): the check behind "output of every command
# byte-identical before and after" of a refactor. Timing lines are dropped.
#
#   bash bench/outputs.sh target/release/cdpr out-new
#   bash bench/outputs.sh /path/to/old/cdpr out-old && diff -r out-old out-new
set -uo pipefail
BIN="$(realpath "$1")"
OUT="$2"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mkdir -p "$OUT"
cd "$OUT"
run() { # NAME ARGS…: stdout+stderr and the exit code into NAME.txt
    local name=$1
    shift
    "$BIN" "$@" > "$name.txt" 2>&1
    echo "exit $?" >> "$name.txt"
}
python3 - <<'PY' > poses.csv
import random
random.seed(11)
print("x,y,z,rx,ry,rz")
for _ in range(20000):
    print(f"{random.uniform(-1.4,1.4):.6f},{random.uniform(-1.4,1.4):.6f},{random.uniform(0.4,1.8):.6f},"
          f"{random.uniform(-0.1,0.1):.6f},{random.uniform(-0.1,0.1):.6f},{random.uniform(-0.1,0.1):.6f}")
PY
head -2001 poses.csv > poses2k.csv
run robots robots
for r in tho8 large16 planar4 camera4; do run "show-$r" show "$r"; done
P=0.5,-0.3,1.2,0,0,0.05
for t in dsa qpa cf icf; do
  for c in straight elastic catenary elastic-catenary; do
    for k in decoupled coupled; do
      run "ik-$t-$c-$k" ik tho8 --pose "$P" --tension "$t" --cable "$c" --coupling "$k" --format json
    done
  done
  run "tension-$t" tension tho8 --pose "$P" --tension "$t"
done
run ik-table ik tho8 --pose "$P" --tension qpa --cable elastic-catenary --coupling coupled
run ik-mid ik large16 --pose=1,-2,3,0.02,0,0 --tension qpa --tension-ref mid --cable elastic-catenary --coupling coupled --format json
run ik-icspa ik tho8 --pose "$P" --cable "icspa:$ROOT/models/icspa.json" --format json
run ik-cspa ik tho8 --pose "$P" --cable "cspa:$ROOT/models/cspa-tho8-qpa.json" --format json
run ik-planar ik planar4 --pose 0.1,0,1,0,0.05,0 --cable catenary --format json
run ik-camera ik camera4 --pose 1,1,2,0,0,0 --cable elastic-catenary --coupling coupled --format json
run batch-dsa-cat ik tho8 --poses poses.csv --tension dsa --cable catenary --format jsonl
run batch-qpa-ec-coupled ik tho8 --poses poses2k.csv --tension qpa --cable elastic-catenary --coupling coupled --format jsonl
run batch-csv ik tho8 --poses poses2k.csv --tension qpa --cable elastic-catenary --format csv
run sag sag --horizontal-m 12 --vertical-m -6 --tension-n 200 --diameter-m 0.006 --model elastic-catenary
run fk fk tho8 --lengths 4.3,4.4,4.3,4.4,4.3,4.4,4.3,4.4 --cable elastic-catenary
run fk-straight fk tho8 --lengths 4.3,4.4,4.3,4.4,4.3,4.4,4.3,4.4
run workspace workspace tho8 --criterion wfw --grid=-1:1:9,-1:1:9,0.5:1.5:5 --out ws.csv
run workspace-sag workspace large16 --criterion wfw --grid 5.8:6.1:13,0:0:1,0.5:0.5:1 --cable elastic-catenary --out ws-sag.csv
run trajectory trajectory tho8 --path circle --center 0,0,1 --radius 1 --nodes 40 --tension qpa --cable elastic-catenary --out traj.csv
run trajectory-coupled trajectory tho8 --path circle --center 0,0,1 --radius 1 --nodes 20 --tension qpa --cable elastic-catenary --coupling coupled --out traj-c.csv
run simulate simulate large16 --path circle --center 0,0,2 --radius 2.5 --tilt-x-deg 5 --nodes 30 --compensation elastic-trda --quasi-static --out sim.csv
run simulate-dyn simulate tho8 --path circle --center 0,0,1 --radius 0.5 --nodes 20 --compensation coupled --out sim-dyn.csv
run experiment experiment all --out report
rm -f report/*.png report/*.svg report/report.html
# timings differ from run to run: drop the lines and columns that hold them
sed -i -E 's/\([0-9.]+ s\)//g; s/[0-9.]+ (µs|ms|s)\b/T/g' *.txt report/*.md 2>/dev/null
rm -f report/*timing* 2>/dev/null
echo "outputs in $OUT"
