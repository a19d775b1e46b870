"""The README's main job, headless: it runs every phase, says what happened, exits 0,
and leaves nothing running."""

from __future__ import annotations

import os
import re
import subprocess
import tempfile
from pathlib import Path

from .harness import REPO, free_port, master_answers, ros_environment

DURATION = "40"
"""The demo's phases fit into about 40 s: the shortest, disabled, then lasts 2 s, in which
its status must come (a phase does not end early when it does: this is not a wait, and
25 s left the disabled phase 1.3 s, a tight window on a loaded machine)."""


def processes_using(master_uri: str) -> list[int]:
    """PIDs of processes whose environment points at ``master_uri``."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit() or int(entry.name) == os.getpid():
            continue
        try:
            env = (entry / "environ").read_bytes()
        except OSError:
            continue
        if f"ROS_MASTER_URI={master_uri}".encode() in env.split(b"\0"):
            found.append(int(entry.name))
    return found


def test_headless_demo_runs_every_mode_and_cleans_up() -> None:
    home = Path(tempfile.mkdtemp(prefix="attention-demo-"))
    uri = f"http://127.0.0.1:{free_port()}/"
    env = ros_environment(uri, home)  # no master runs there: the demo starts its own
    done = subprocess.run(
        [str(REPO / ".venv" / "bin" / "attention-demo"), "--headless", "--duration", DURATION],
        env=env,
        capture_output=True,
        text=True,
        timeout=240,
        check=False,
    )
    out = done.stdout
    assert done.returncode == 0, out + done.stderr
    assert f"started a ROS master at {uri}" in out
    for mode in ("social", "scanning", "seeking", "location", "disabled"):
        assert f"--- {mode}:" in out, f"{mode} phase missing:\n{out}"
        assert f"status {mode}/" in out, f"no {mode} status seen:\n{out}"
    assert "social: camera on a person" in out
    assert "disabled: 0 head goals after centring" in out
    # location ends with the camera on the point (the simulator's truth): a phase that
    # planned with the previous simulator's pose once ended 168 deg off
    ray = re.search(r"location: camera ray ([\d.]+) deg from the point", out)
    assert ray is not None and float(ray.group(1)) <= 2.0, out
    assert "summary:" in out
    assert not master_answers(uri), "the demo's master is still running"
    assert processes_using(uri) == [], "the demo left processes behind"
