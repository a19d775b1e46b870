"""The README's main job, headless and short (``--duration 30``): it runs every phase,
says at each what to watch for, shows every mode's outcome (seeking ends found or
failed, never still going), exits 0, and leaves nothing running.

It runs this checkout's demo (``REPO`` first on the Python path, so the simulator and
the node it starts do too), not the venv's console script, which imports whatever
checkout the venv was installed from.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

from ros_adapter.tools.launcher import processes_using

from .harness import REPO, free_port, master_answers, ros_environment

DURATION = "30"
"""The short demo the README offers. Each phase then gets the least time it needs to
show its outcome: disabled 3 s, in which its status must come (a phase does not end
early when it does: this is not a wait; 1.3 s was once a tight window on a loaded
machine), and seeking 16 s, for a search that meets its person after 12.4 s."""

WATCH_FOR = {
    "social": ("turning to a visitor who starts to speak", "glancing at the others"),
    "scanning": ("salient spot", "never straight back"),
    "seeking": ("sweeping right and left", "the base turning", "stopping on the person"),
    "location": ("turning left and down to the point", "holding there"),
    "disabled": ("centring", "staying still"),
}
"""What the narration of each phase must tell a newcomer to watch for."""

SEEK_OUTCOME = re.compile(r"seeking: (found mutual gaze|nobody found) after [\d.]+ s")


def phase_text(out: str, mode: str) -> str:
    """The narration from ``mode``'s first line to the next phase's (or the end)."""
    start = out.index(f"--- {mode}:")
    nxt = out.find("] --- ", start + 1)
    return out[start:] if nxt < 0 else out[start:nxt]


def test_short_headless_demo_shows_every_outcome_and_cleans_up() -> None:
    home = Path(tempfile.mkdtemp(prefix="attention-demo-"))
    uri = f"http://127.0.0.1:{free_port()}/"
    env = ros_environment(uri, home)  # no master runs there: the demo starts its own
    env["PYTHONPATH"] = os.pathsep.join([str(REPO), env["PYTHONPATH"]])
    done = subprocess.run(
        [sys.executable, "-m", "ros_adapter.tools.demo", "--headless", "--duration", DURATION],
        cwd=REPO,
        env=env,
        capture_output=True,
        text=True,
        timeout=240,
        check=False,
    )
    out = done.stdout
    assert done.returncode == 0, out + done.stderr
    assert f"started a ROS master at {uri}" in out
    for mode, phrases in WATCH_FOR.items():
        assert f"--- {mode}:" in out, f"{mode} phase missing:\n{out}"
        assert f"status {mode}/" in out, f"no {mode} status seen:\n{out}"
        lines = phase_text(out, mode).splitlines()
        assert "watch for" in lines[1], f"{mode}: no watch-for line:\n{out}"
        for phrase in phrases:
            assert phrase in lines[1], f"{mode}: {phrase!r} not in {lines[1]!r}"
    # what the narration promised happened (the simulator's ground truth)
    assert "looking at person 2 (speaking: 2)" in phase_text(out, "social"), out
    seeking = phase_text(out, "seeking")
    assert re.search(r"the base turned \d+ deg to the left", seeking), seeking
    assert "still going" not in out, out
    assert SEEK_OUTCOME.search(seeking), seeking
    assert "social: camera on a person" in out
    assert "disabled: 0 head goals after centring" in out
    # location ends with the camera on the point (the simulator's truth): a phase that
    # planned with the previous simulator's pose once ended 168 deg off
    ray = re.search(r"location: camera ray ([\d.]+) deg from the point", out)
    assert ray is not None and float(ray.group(1)) <= 2.0, out
    summary = [line for line in out.splitlines() if "] summary: " in line]
    assert len(summary) == 1, out
    assert SEEK_OUTCOME.search(summary[0]), summary[0]
    for mode in WATCH_FOR:
        assert f" {mode}: " in summary[0], f"{mode} missing from {summary[0]!r}"
    assert not master_answers(uri), "the demo's master is still running"
    assert processes_using(uri) == [], "the demo left processes behind"
