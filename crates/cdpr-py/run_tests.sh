#!/usr/bin/env bash
# Builds the `cdpr` Python module into a virtual environment and runs the pytest suite.
#
#   crates/cdpr-py/run_tests.sh [pytest args…]
#
# Needs python3 (≥ 3.9, with venv) and cargo; fetches maturin, numpy, pytest and
# dask[distributed] (for the cdpr.dask tests) from PyPI. The venv is reused between runs
# ($CDPR_PY_VENV, default target/py-venv). The CLI binary target/release/cdpr is built too
# (unless $CDPR_CLI names one), so the tests can compare against it.
#
# CDPR_PY_WHEEL=1 (CI): build the wheel with `maturin build` and pip-install it, instead of
# `maturin develop` (an editable install of the same build).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="${CDPR_PY_VENV:-$root/target/py-venv}"
python="${PYTHON:-python3}"

start=$(date +%s)
if [ ! -x "$venv/bin/python" ]; then
    "$python" -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --upgrade pip
"$venv/bin/python" -m pip install --quiet "maturin>=1.9.4,<2" numpy pytest "dask[distributed]"
echo "run_tests.sh: venv ready after $(( $(date +%s) - start )) s"

# The CLI to compare with: $CDPR_CLI if given (CI: the binary `cargo test --workspace
# --release` built), else built here.
if [ -z "${CDPR_CLI:-}" ]; then
    cargo build --release -p cdpr-cli --manifest-path "$root/Cargo.toml"
fi
(
    cd "$root"
    export VIRTUAL_ENV="$venv" PATH="$venv/bin:$PATH"
    if [ "${CDPR_PY_WHEEL:-0}" = 1 ]; then
        wheels="$(mktemp -d)"
        maturin build --release -m crates/cdpr-py/Cargo.toml --interpreter "$venv/bin/python" \
            --out "$wheels"
        "$venv/bin/python" -m pip install --quiet --force-reinstall --no-deps "$wheels"/cdpr-*.whl
        rm -rf "$wheels"
    else
        maturin develop --release -m crates/cdpr-py/Cargo.toml
    fi
)
echo "run_tests.sh: module built after $(( $(date +%s) - start )) s"

cd "$root"
status=0
CDPR_CLI="${CDPR_CLI:-$root/target/release/cdpr}" \
    "$venv/bin/python" -m pytest "$here/tests" -q -p no:cacheprovider "$@" || status=$?
echo "run_tests.sh: $(( $(date +%s) - start )) s"
exit "$status"
