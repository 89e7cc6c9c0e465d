# A drive past every place of Broun Hall (kidnap_recovery record --route): the robot stops
# 2.5-3.5 m in front of each trigger marker (A to F, and F's room marker), facing it, for 1 s,
# and drives the hallways' centre lines in between. Map frame, metres, radians (REP 103).
# About 75 m: 4 minutes at 0.4 m/s with the turns.
speed: 0.4
waypoints:
  - {x: 4.0, y: 1.6, yaw: 3.1416, pause: 1.0}    # start: A at 4 m
  - {x: 2.5, y: 1.6, yaw: 3.1416, pause: 1.0}    # A at 2.5 m
  - {x: 1.6, y: 3.0}
  - {x: 1.6, y: 17.5, yaw: 1.5708, pause: 1.0}   # C at 2.5 m
  - {x: 3.5, y: 18.4}
  - {x: 15.0, y: 17.2, yaw: 1.5708, pause: 1.0}  # E at 2.8 m
  - {x: 16.5, y: 18.4}
  - {x: 28.4, y: 17.5, yaw: 1.5708, pause: 1.0}  # D at 2.5 m
  - {x: 28.4, y: 12.0}
  - {x: 24.0, y: 12.0, yaw: 1.5708, pause: 1.0}  # in room F through its door: F at 3 m
  - {x: 24.0, y: 12.0, yaw: 3.1416, pause: 1.0}  # F's room marker at 3.5 m
  - {x: 28.4, y: 12.0}
  - {x: 28.4, y: 3.0}
  - {x: 27.0, y: 1.6, yaw: 0.0, pause: 1.0}      # B at 3 m
