"""Uses ros_adapter.tools.launcher as the demo and the benchmarks do: a master of its own and
one node on it (``status_publisher.py``), then prints ``ready <master URI>`` and sleeps
until a signal stops it. ``test_launcher`` sends SIGTERM, SIGINT or SIGHUP and checks
that nothing it started is left running, and that it exits with 128 + the signal."""

import sys
import time
from pathlib import Path

from ros_adapter.tools.launcher import Launcher, Stopped

NODES = Path(__file__).resolve().parent

try:
    with Launcher.private() as launcher:
        launcher.start_master()
        launcher.start([sys.executable, str(NODES / "status_publisher.py")], log="publisher")
        print(f"ready {launcher.uri}", flush=True)
        time.sleep(600)
except Stopped as stop:
    sys.exit(stop.exit_code)
