#!/usr/bin/env bash
# The README's test command: install what is missing, then lint, type-check and run
# the whole suite (core, behaviour and real-roscore tests). Extra arguments go to pytest.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$repo/scripts/setup.sh"
cd "$repo"
.venv/bin/ruff check .
.venv/bin/mypy
# Two workers (the machine's two cores), a test module per worker at a time: the ROS
# tests mostly wait on processes and clocks, and a module's fixtures stay together.
exec .venv/bin/python -m pytest -n 2 --dist loadfile "$@"
