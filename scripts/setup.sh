#!/usr/bin/env bash
# Install everything the attention controller needs, idempotently:
#   1. Debian 12's ROS1 packages, and tmux (only those missing; apt runs only when one
#      is), then a check that each is there, naming any that is not and the command to
#      install it;
#   2. a venv in .venv made from /usr/bin/python3 with system site packages (where
#      Debian's rospy lives), holding exactly the locked PyPI packages of
#      requirements.txt (pip --require-hashes) and this project (editable, built with
#      the locked setuptools, so nothing outside the lock is resolved). The venv is
#      made anew whenever requirements.txt or pyproject.toml changes, so it never keeps
#      a package that the lock no longer has;
#   3. the project's ROS interface types generated into .venv/ros (see
#      ros_adapter/codegen/msggen.py; a real installed cssr_system/control_msgs is
#      never shadowed).
# A second run finds everything in place and changes nothing.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo"

ros_packages=(python3-venv python3-rospy python3-roslaunch python3-rosmaster python3-rostopic
  python3-rosservice python3-rosmsg python3-actionlib python3-actionlib-msgs python3-std-msgs
  python3-sensor-msgs python3-geometry-msgs python3-trajectory-msgs python3-genpy python3-genmsg
  python3-diagnostic-updater python3-diagnostic-msgs python3-rosbag python3-rosgraph-msgs
  python3-tf2-ros python3-tf2-geometry-msgs python3-tf2-msgs
  python3-dynamic-reconfigure libdynamic-reconfigure-config-init-mutex-dev
  ros-std-msgs ros-actionlib-msgs ros-geometry-msgs ros-trajectory-msgs ros-sensor-msgs ros-tf2-msgs
  tmux)  # not ROS: the terminal the watcher's real-terminal test runs it in

missing_packages() {
  local pkg
  for pkg in "${ros_packages[@]}"; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || echo "$pkg"
  done
}

mapfile -t missing < <(missing_packages)
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  if [ -n "$sudo" ] && ! command -v sudo >/dev/null; then
    echo "setup: missing Debian packages: ${missing[*]}" >&2
    echo "setup: as root, run: apt-get update && apt-get install -y ${missing[*]}" >&2
    exit 1
  fi
  echo "setup: installing Debian packages: ${missing[*]}"
  $sudo apt-get update -qq || true
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null || true
  mapfile -t missing < <(missing_packages)
  if [ ${#missing[@]} -gt 0 ]; then
    echo "setup: these Debian packages are still missing: ${missing[*]}" >&2
    echo "setup: install them with: sudo apt-get update && sudo apt-get install -y ${missing[*]}" >&2
    exit 1
  fi
fi

stamp=.venv/.attention-bt-installed
want=$(cat requirements.txt pyproject.toml | sha256sum | cut -d' ' -f1)
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
  [ -d .venv ] && echo "setup: the lock or pyproject.toml changed: making .venv anew"
  rm -rf .venv
  echo "setup: creating .venv from /usr/bin/python3 (with system site packages)"
  /usr/bin/python3 -m venv --system-site-packages .venv
  echo "setup: installing the locked packages (requirements.txt) and the project into .venv"
  pip=(.venv/bin/python -m pip install --quiet --disable-pip-version-check)
  "${pip[@]}" --require-hashes -r requirements.txt
  "${pip[@]}" --no-deps --no-build-isolation -e .
  echo "$want" > "$stamp"
fi

.venv/bin/python -m ros_adapter.codegen.msggen --if-changed
.venv/bin/python -m ros_adapter.codegen.cfggen --if-changed  # config/Attention.cfg -> attention_cfg

# Let the venv's python find the generated types with no environment set; appended
# after site-packages, so a sourced catkin workspace on PYTHONPATH still wins.
site=$(.venv/bin/python -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
pth="$site/attention_bt_ros_interfaces.pth"
line="$repo/.venv/ros/python"
[ -f "$pth" ] && [ "$(cat "$pth")" = "$line" ] || echo "$line" > "$pth"
