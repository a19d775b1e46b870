"""``scripts/setup.sh`` on a machine where a Debian package cannot be had: it stops
before touching the venv, naming the package and the command that installs it.

``dpkg-query`` and ``apt-get`` are replaced, on ``PATH``, by scripts that play a
machine where ``python3-rospy`` is not installed and apt installs nothing (no network,
no such package): the real ones are never run."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

FAKE_DPKG_QUERY = """#!/bin/sh
# dpkg-query -W -f='${Status}' PKG: every package installed but python3-rospy
for last; do :; done
[ "$last" = python3-rospy ] && exit 1
printf 'install ok installed'
"""

FAKE_APT_GET = """#!/bin/sh
echo "apt-get $*" >> "$(dirname "$0")/apt-calls"
exit 100
"""


def test_a_package_that_stays_missing_stops_set_up_with_the_command_to_install_it(
    tmp_path: Path,
) -> None:
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    for name, text in (("dpkg-query", FAKE_DPKG_QUERY), ("apt-get", FAKE_APT_GET)):
        (bin_dir / name).write_text(text)
        (bin_dir / name).chmod(0o755)
    # a stand-in for sudo too, should set-up not run as root here
    (bin_dir / "sudo").write_text('#!/bin/sh\nexec "$@"\n')
    (bin_dir / "sudo").chmod(0o755)
    stamp = REPO / ".venv" / ".attention-bt-installed"
    before = stamp.stat().st_mtime_ns if stamp.exists() else None
    done = subprocess.run(
        ["bash", str(REPO / "scripts" / "setup.sh")],
        env={**os.environ, "PATH": f"{bin_dir}:{os.environ['PATH']}"},
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert done.returncode == 1, done.stdout + done.stderr
    assert "still missing: python3-rospy" in done.stderr
    assert "apt-get install -y python3-rospy" in done.stderr
    calls = (bin_dir / "apt-calls").read_text()
    assert "install" in calls and "python3-rospy" in calls  # it did try, once
    assert "python3-roslaunch" not in calls  # only what was missing
    after = stamp.stat().st_mtime_ns if stamp.exists() else None
    assert after == before, "the venv was touched before the Debian side was complete"
