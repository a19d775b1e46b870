#!/usr/bin/env bash
# Install everything the attention controller needs, idempotently:
#   1. Debian 12's ROS1 packages (only those missing; apt runs only when one is);
#   2. a venv in .venv made from /usr/bin/python3 with system site packages (where
#      Debian's rospy lives), with this project and its test extras installed;
#   3. the project's ROS interface types generated into .venv/ros (see
#      ros_adapter/msggen.py; a real installed cssr_system/control_msgs is never shadowed).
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
  ros-std-msgs ros-actionlib-msgs ros-geometry-msgs ros-trajectory-msgs ros-sensor-msgs ros-tf2-msgs)

missing=()
for pkg in "${ros_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi

if [ ! -x .venv/bin/python ]; then
  echo "setup: creating .venv from /usr/bin/python3 (with system site packages)"
  /usr/bin/python3 -m venv --system-site-packages .venv
fi

stamp=.venv/.attention-bt-installed
want=$(sha256sum pyproject.toml | cut -d' ' -f1)
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
  echo "setup: installing the project and its test extras into .venv"
  .venv/bin/python -m pip install --quiet --disable-pip-version-check -e ".[test]"
  echo "$want" > "$stamp"
fi

.venv/bin/python -m ros_adapter.msggen --if-changed
.venv/bin/python -m ros_adapter.cfggen --if-changed  # config/Attention.cfg -> attention_cfg

# Let the venv's python find the generated types with no environment set; appended
# after site-packages, so a sourced catkin workspace on PYTHONPATH still wins.
site=$(.venv/bin/python -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
pth="$site/attention_bt_ros_interfaces.pth"
line="$repo/.venv/ros/python"
[ -f "$pth" ] && [ "$(cat "$pth")" = "$line" ] || echo "$line" > "$pth"
