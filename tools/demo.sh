#!/usr/bin/env bash
# The main job (`make run`): the simulated Broun Hall with a scripted kidnapping. The robot
# starts lost and recovers, is kidnapped twice and recovers each time; each result is printed
# with its error against the simulator's truth. rviz opens when there is a display (RVIZ=false
# to skip it).
set -euo pipefail
cd "$(dirname "$0")/.."
rviz="${RVIZ:-$([ -n "${DISPLAY:-}" ] && echo true || echo false)}"
export ROS_MASTER_URI="${ROS_MASTER_URI:-http://localhost:11311}"
port="${ROS_MASTER_URI##*:}"
exec roslaunch -p "${port%%/*}" kidnap_recovery broun_hall.launch demo:=true rviz:="$rviz" "$@"
