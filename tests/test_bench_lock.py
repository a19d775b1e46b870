"""The machine-wide benchmark lock: a second holder waits for the first, and says how
long it waited; switched off, it takes nothing."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from ros_adapter.tools.bench_lock import bench_lock

HOLD = """
import sys, time
from ros_adapter.tools.bench_lock import bench_lock
with bench_lock(path=sys.argv[1]):
    print("held", flush=True)
    time.sleep(0.5)
"""


def test_a_second_benchmark_waits_for_the_first_and_says_how_long(tmp_path: Path) -> None:
    path = str(tmp_path / "bench.lock")
    first = subprocess.Popen([sys.executable, "-c", HOLD, path], stdout=subprocess.PIPE, text=True)
    try:
        assert first.stdout is not None and first.stdout.readline().strip() == "held"
        with bench_lock(path=path) as waited:
            pass
        assert 0.3 <= waited <= 2.0  # the first held it for 0.5 s after saying so
    finally:
        first.wait(timeout=5)


def test_switched_off_it_takes_no_lock(tmp_path: Path) -> None:
    path = tmp_path / "bench.lock"
    with bench_lock(False, path=str(path)) as waited:
        assert waited == 0.0
    assert not path.exists()
