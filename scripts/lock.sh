#!/usr/bin/env bash
# Refresh the lock on purpose: requirements.txt pins every PyPI package the venv gets
# (pyproject.toml's dependencies, its test extras and the build backend in
# [build-system]) to exact versions with the hashes of all their files, resolved by uv
# for Debian 12's /usr/bin/python3. scripts/setup.sh installs exactly that set and
# nothing else; pyproject.toml keeps compatible ranges for those who install the
# package into an environment of their own.
#
#   ./scripts/lock.sh              # every package to the newest release the ranges admit
#   ./scripts/lock.sh --keep       # keep the locked versions; only resolve what changed
#                                  # in pyproject.toml (a new or narrowed dependency)
#
# Then run ./scripts/test.sh (set-up sees the new lock and remakes .venv), update the
# tables of tested versions (docs/dependencies.md, the README's "tested" column), and
# commit requirements.txt with the change.
# uv itself comes from scripts/lock-tool.txt (locked the same way, refreshed here too)
# into a throw-away venv: it is never part of the project's venv. So does py-spy, for
# benchmarks/profile_node.py (scripts/profile-tools.txt, into build/tools-venv).
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo"

upgrade=(--upgrade)
case "${1:-}" in
  "") ;;
  --keep) upgrade=() ;;
  *) echo "usage: scripts/lock.sh [--keep]" >&2; exit 2 ;;
esac

tool=$(mktemp -d)
trap 'rm -rf "$tool"' EXIT
/usr/bin/python3 -m venv "$tool/venv"
"$tool/venv/bin/python" -m pip install --quiet --disable-pip-version-check --require-hashes \
  --no-deps -r scripts/lock-tool.txt
uv="$tool/venv/bin/uv"

# The build backend is installed into the venv too (set-up builds the editable
# install without build isolation, so nothing unlocked is fetched for it).
build_requires=$(/usr/bin/python3 -c '
import tomllib
with open("pyproject.toml", "rb") as f:
    print("\n".join(tomllib.load(f)["build-system"]["requires"]))')

compile=("$uv" pip compile --quiet --generate-hashes --python /usr/bin/python3
  --custom-compile-command "./scripts/lock.sh" "${upgrade[@]}")
echo "$build_requires" | "${compile[@]}" pyproject.toml - --extra test -o requirements.txt
echo "uv" | "${compile[@]}" - -o scripts/lock-tool.txt
echo "py-spy" | "${compile[@]}" - -o scripts/profile-tools.txt

echo "lock: requirements.txt"
grep -E '^[A-Za-z0-9._-]+==' requirements.txt | sed 's/ .*//; s/^/  /'
echo "lock: scripts/lock-tool.txt: $(grep -E '^uv==' scripts/lock-tool.txt | sed 's/ .*//')"
echo "lock: scripts/profile-tools.txt: $(grep -E '^py-spy==' scripts/profile-tools.txt | sed 's/ .*//')"
