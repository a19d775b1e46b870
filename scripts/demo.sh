#!/usr/bin/env bash
# The README's main command: install what is missing, then run the simulated demo.
# Arguments go to attention-demo (see `scripts/demo.sh --help`).
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$repo/scripts/setup.sh"
exec "$repo/.venv/bin/attention-demo" "$@"
