# Source this file (`source setup.bash`) for a shell where roslaunch, rostest,
# `rosrun kidnap_recovery ...` and the `kidnap_recovery` CLI work. `make setup` must have run.
_kr_root="$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")" && pwd)"
if [ -f /opt/ros/noetic/setup.bash ]; then
  # Ubuntu 20.04 with ROS Noetic
  source /opt/ros/noetic/setup.bash
  export ROS_PACKAGE_PATH="$_kr_root:$ROS_PACKAGE_PATH"
else
  # Debian's ROS 1 lives in /usr; its message and tool packages are in /usr/share
  # (ROS_DISTRO stays unset: Debian's catkin_make fails when it is anything but "Debian")
  export ROS_VERSION=1 ROS_PYTHON_VERSION=3 ROS_ETC_DIR=/etc/ros
  export ROS_PACKAGE_PATH="$_kr_root:/usr/share"
  export ROS_MASTER_URI="${ROS_MASTER_URI:-http://localhost:11311}"
fi
# The venv (system site packages + pinned OpenCV/numpy) must come first: nodes use
# `#!/usr/bin/env python3`.
export VIRTUAL_ENV="$_kr_root/.venv"
export PATH="$VIRTUAL_ENV/bin:$PATH"
export PYTHONPATH="$_kr_root/src${PYTHONPATH:+:$PYTHONPATH}"
export ROS_HOME="${ROS_HOME:-$_kr_root/.ros}"
unset _kr_root
