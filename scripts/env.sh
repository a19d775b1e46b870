# Source this to use the project from a shell: `source scripts/env.sh`.
# It activates the venv and lets the ROS command-line tools (rostopic, rosservice,
# rosmsg, which run under /usr/bin/python3) resolve cssr_system and control_msgs.
# The generated types are appended to PYTHONPATH and ROS_PACKAGE_PATH, so a real
# cssr_system from a sourced catkin workspace always comes first.
_attention_repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck disable=SC1091
. "$_attention_repo/.venv/bin/activate"
case ":${PYTHONPATH:-}:" in
  *":$_attention_repo/.venv/ros/python:"*) ;;
  *) export PYTHONPATH="${PYTHONPATH:+$PYTHONPATH:}$_attention_repo/.venv/ros/python" ;;
esac
case ":${ROS_PACKAGE_PATH:-}:" in
  *":$_attention_repo/.venv/ros/share:"*) ;;
  *) export ROS_PACKAGE_PATH="${ROS_PACKAGE_PATH:+$ROS_PACKAGE_PATH:}$_attention_repo/.venv/ros/share:$_attention_repo:/usr/share" ;;
esac
unset _attention_repo
