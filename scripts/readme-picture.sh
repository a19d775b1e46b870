#!/usr/bin/env bash
# The README's picture of the live tree (docs/img/live-tree.png), from a real run: the
# demo's social phase in a detached 110x48 tmux session, captured with its colours and
# drawn with Pillow (ros_adapter/tools/readme_picture.py). It runs this checkout's code
# and stops everything it started, also on Ctrl-C or SIGTERM. Needs what
# scripts/setup.sh installs (the venv, tmux); arguments go to the tool (--help).
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo"
PYTHONPATH="$repo${PYTHONPATH:+:$PYTHONPATH}" exec "$repo/.venv/bin/python" -m ros_adapter.tools.readme_picture "$@"
