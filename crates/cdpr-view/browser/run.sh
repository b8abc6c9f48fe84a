#!/usr/bin/env bash
# Browser test of `cdpr view` (issue #22), run by .ci/run: makes a pose page, a page from a
# trajectory file, a 10,000-node page, pages of a robot with guide pulleys and the experiment
# report with the release binary, then opens them in headless Debian Chromium through
# playwright-core (view.test.mjs). Installs what it needs: the Debian package `chromium` (as
# root, or through sudo) and playwright-core (npm, into this folder's node_modules). Writes
# the screenshots docs/img/view-tho8-circle.png and docs/img/view-tho8-pulleys.png.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
cd "$root"

if ! command -v chromium >/dev/null 2>&1; then
  sudo=""
  if [ "$(id -u)" != 0 ]; then sudo="sudo"; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq chromium >/dev/null
fi
chromium --version 2>/dev/null || true
(cd "$here" && npm ci --no-audit --no-fund --loglevel=error)

cdpr="${CDPR:-$root/target/release/cdpr}"
if [ ! -x "$cdpr" ]; then cargo build --release -p cdpr-cli; fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$cdpr" view tho8 --pose 0.3,0.2,1.2,0,0,0.05 --out "$work/pose.html"
"$cdpr" trajectory tho8 --path circle --center 0,0,1 --radius 1 --nodes 126 --cable catenary --tension dsa \
  --format jsonl --out "$work/circle.jsonl" 2>/dev/null
"$cdpr" view tho8 --trajectory "$work/circle.jsonl" --out "$work/circle.html"
"$cdpr" view tho8 --path circle --center 0,0,1 --radius 1 --nodes 10000 --out "$work/big.html"
# A robot with guide pulleys (tilted swivel axes): a pose page, the IK's report of that pose
# (its wraps and free spans, to compare with the tooltip), and a circle.
pulleys=examples/robots/tho8-pulleys.toml
"$cdpr" view "$pulleys" --pose 0.3,0.2,1.2,0,0,0.05 --out "$work/pulleys.html"
"$cdpr" ik "$pulleys" --pose 0.3,0.2,1.2,0,0,0.05 --cable catenary --format json >"$work/pulleys-ik.json"
"$cdpr" view "$pulleys" --path circle --center 0,0,1.5 --radius 1 --nodes 126 --out "$work/pulleys-circle.html"
# The report of `cdpr experiment` embeds the large16 circle's view (what `all` writes for it).
"$cdpr" experiment large16-circle --out "$work/experiment" >/dev/null

VIEW_POSE="$work/pose.html" VIEW_TRAJ="$work/circle.html" VIEW_BIG="$work/big.html" \
  VIEW_REPORT="$work/experiment/report.html" \
  VIEW_SHOT="$root/docs/img/view-tho8-circle.png" \
  VIEW_PULLEYS="$work/pulleys.html" VIEW_PULLEYS_IK="$work/pulleys-ik.json" \
  VIEW_PULLEYS_TRAJ="$work/pulleys-circle.html" VIEW_PULLEYS_SHOT="$root/docs/img/view-tho8-pulleys.png" \
  node --test --test-reporter=spec "$here/view.test.mjs"
