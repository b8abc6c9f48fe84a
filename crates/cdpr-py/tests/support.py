"""Helpers shared by the test files: the `cdpr` command-line binary to compare with, and the
CLI ↔ Python wording of option names."""

from __future__ import annotations

import os
import re
import subprocess
import threading
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]


def cli_path() -> Path | None:
    p = Path(os.environ.get("CDPR_CLI", REPO / "target" / "release" / "cdpr"))
    return p if p.is_file() and os.access(p, os.X_OK) else None


CLI = cli_path()
needs_cli = pytest.mark.skipif(CLI is None, reason="cdpr CLI binary not built")


def run_cli(*args: str, expect_ok: bool = True) -> subprocess.CompletedProcess:
    assert CLI is not None
    r = subprocess.run([str(CLI), *args], capture_output=True, text=True, timeout=600)
    if expect_ok:
        assert r.returncode == 0, r.stderr
    return r


def cli_error(*args: str) -> str:
    """The message of a CLI usage error (exit code 2), without the `error: ` prefix."""
    r = run_cli(*args, expect_ok=False)
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    msg = r.stderr.strip()
    assert msg.startswith("error: "), msg
    return msg[len("error: "):]


# Option values that appear after an option's name inside CLI messages (`--coupling coupled`).
_VALUES = r"(coupled|wfw|capacity|hyperplane|qpa|dsa|cf|icf|catenary\|elastic-catenary|i?cspa:\S*?)"


def as_python(cli_message: str) -> str:
    """A CLI message with the options named as Python keyword arguments: the library's one
    parser words both (`--tension-ref: …` → `tension_ref=: …`, `--cable cspa:F` → `cable='cspa:F'`)."""
    msg = re.sub(r"--([a-z0-9-]+) " + _VALUES + r"(?=[: )]|$)",
                 lambda m: f"{m[1].replace('-', '_')}='{m[2]}'", cli_message)
    return re.sub(r"--([a-z0-9-]+)", lambda m: m[1].replace("-", "_") + "=", msg)


def assert_releases_the_gil(call) -> None:
    """`call()` runs without the GIL: this thread keeps running Python meanwhile (skipped
    when the call is too quick to observe)."""
    done, started, elapsed = threading.Event(), threading.Event(), []

    def work():
        started.set()
        t0 = time.perf_counter()
        call()
        elapsed.append(time.perf_counter() - t0)
        done.set()

    t = threading.Thread(target=work)
    t.start()
    started.wait()
    time.sleep(0.01)  # let the worker enter the call
    ticks = 0
    while not done.is_set():
        ticks += 1
    t.join()
    if elapsed[0] < 0.05:
        pytest.skip("call too fast on this machine to observe")
    # with the GIL held the loop could not run at all while the call computes
    assert ticks > 1000, (ticks, elapsed)
