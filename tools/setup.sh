#!/usr/bin/env bash
# Installs what kidnap_recovery needs; safe to run again (`make setup` calls it).
# Debian 12: ROS 1 from Debian's own packages. Ubuntu 20.04 with /opt/ros/noetic: ROS Noetic's.
# Then a venv from the system Python (with its site packages, for rospy and cv_bridge) holding
# the pinned PyPI packages of requirements.txt and this package (for the `kidnap_recovery` CLI).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"

debian_pkgs=(python3-rospy python3-roslaunch python3-rostest python3-rosunit python3-rosnode
  python3-rostopic python3-rosservice python3-rosparam python3-rosmsg python3-tf2-ros
  python3-cv-bridge python3-std-msgs python3-sensor-msgs python3-geometry-msgs python3-nav-msgs
  python3-std-srvs python3-visualization-msgs python3-rosgraph-msgs python3-tf2-msgs
  python3-diagnostic-msgs python3-rosbag python3-tf2 ros-std-msgs ros-sensor-msgs ros-geometry-msgs ros-nav-msgs
  ros-std-srvs ros-visualization-msgs ros-rosgraph-msgs ros-tf2-msgs ros-diagnostic-msgs
  catkin librostest-dev rosbash rosout rviz tf2-tools xvfb xauth
  python3-venv python3-yaml python3-numpy cmake make)
noetic_pkgs=(ros-noetic-ros-base ros-noetic-rostest ros-noetic-tf2-ros ros-noetic-cv-bridge
  ros-noetic-sensor-msgs ros-noetic-geometry-msgs ros-noetic-nav-msgs ros-noetic-std-srvs
  ros-noetic-visualization-msgs ros-noetic-diagnostic-msgs ros-noetic-rosbag ros-noetic-tf2-py ros-noetic-rviz xvfb xauth python3-venv python3-yaml python3-numpy
  # what localizer:=amcl, map_server:=ros and sim:=false start (package.xml's exec_depends)
  ros-noetic-amcl ros-noetic-map-server ros-noetic-urg-node ros-noetic-usb-cam)

if [ -f /opt/ros/noetic/setup.bash ]; then
  pkgs=("${noetic_pkgs[@]}")
else
  pkgs=("${debian_pkgs[@]}")
  echo "setup: Debian has no amcl, map_server, urg_node or usb_cam: the launch files start the built-in localizer and map server (sim:=false needs Noetic: docs/turtlebot.md)"
fi

missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: installing system packages with sudo: ${missing[*]}"
    sudo=(sudo)
  else
    echo "setup: installing system packages: ${missing[*]}"
  fi
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

venv="$root/.venv"
if [ ! -x "$venv/bin/python3" ]; then
  echo "setup: creating $venv from /usr/bin/python3 (with system site packages)"
  /usr/bin/python3 -m venv --system-site-packages "$venv"
fi
stamp="$venv/.requirements.sha"
want="$(cat "$root/requirements.txt" "$root/setup.py" | sha256sum | cut -d' ' -f1)"
if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  "$venv/bin/pip" install -q --disable-pip-version-check -r "$root/requirements.txt"
  "$venv/bin/pip" install -q --disable-pip-version-check --no-deps -e "$root"
  echo "$want" > "$stamp"
fi
echo "setup: done. For a ROS shell: source $root/setup.bash"
