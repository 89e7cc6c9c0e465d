"""The robot's body, as the core and the simulator both need it (REP 103 metres)."""

ROBOT_RADIUS = 0.18  # m, a Kobuki base: beams shorter than this met the robot itself
