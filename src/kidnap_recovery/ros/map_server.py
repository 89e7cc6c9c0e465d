"""Our map_server, for where ROS's is not installed: the same interface.

`map_server <map.yaml>` (the same command line as map_server's), or the ~map_file parameter.
Publishes latched `map` (nav_msgs/OccupancyGrid) and `map_metadata` (nav_msgs/MapMetaData) in
frame ~frame_id (default `map`), and serves `static_map` (nav_msgs/GetMap).
"""
import sys

import rospy
from nav_msgs.msg import MapMetaData, OccupancyGrid
from nav_msgs.srv import GetMap, GetMapResponse

from ..errors import InputError
from ..gridmap import GridMap
from .conversions import pose_from_xy_yaw


def occupancy_grid(grid, frame_id, stamp):
    msg = OccupancyGrid()
    msg.header.frame_id, msg.header.stamp = frame_id, stamp
    info = MapMetaData()
    info.map_load_time = stamp
    info.resolution = grid.resolution
    info.width, info.height = grid.width, grid.height
    info.origin = pose_from_xy_yaw(*grid.origin)
    msg.info = info
    msg.data = grid.data.ravel().tolist()  # row-major from the origin row, like map_server
    return msg


def main():
    rospy.init_node("map_server")
    argv = rospy.myargv(sys.argv)[1:]
    path = argv[0] if argv else rospy.get_param("~map_file", None)
    if not path:
        rospy.logfatal("usage: map_server <map.yaml> (or set ~map_file)")
        sys.exit(2)
    try:
        grid = GridMap.load(path)
    except InputError as e:
        rospy.logfatal(str(e))
        sys.exit(2)
    msg = occupancy_grid(grid, rospy.get_param("~frame_id", "map"), rospy.Time.now())
    rospy.Service("static_map", GetMap, lambda _req: GetMapResponse(map=msg))
    rospy.Publisher("map_metadata", MapMetaData, queue_size=1, latch=True).publish(msg.info)
    rospy.Publisher("map", OccupancyGrid, queue_size=1, latch=True).publish(msg)
    rospy.loginfo(f"map_server: {path}: {grid.width}x{grid.height} at {grid.resolution} m/cell")
    rospy.spin()
