# Simulated Broun Hall, 3rd floor west wing, and room 368 (thesis §4.1, Figures 15 and 18).
# Format: docs/world_format.md. Metres, radians, map frame (REP 103); colours [r, g, b].
#
# A ring of 3 m wide hallways, 30 x 20 m outside, split by a cross hallway at x = 15:
#   south hallway y 0-3, north hallway y 17-20, west x 0-3, east x 27-30, cross x 13.5-16.5.
# Door recesses (0.9 m wide, 0.25 m deep) repeat along the hallways, and the whole floor is the
# same when turned by 180 degrees about (15, 10): the south and north hallways, the west and east
# hallways, the four corners and the two T-junctions look alike to a 5.6 m LIDAR, so LIDAR-only
# global localization is ambiguous on purpose. Only room 368 (its doorway in the east hallway at
# y = 12, x = 27) breaks the symmetry.
# Places A-F: each trigger marker with its Table 10 objects on the same wall (see library.yaml).
name: broun_hall_west_wing_3f
wall_height: 2.7
wall_color: [222, 214, 196]
floor_color: [138, 130, 120]
ceiling_color: [240, 238, 235]
walls:
  # the outer walls, with the offices' door recesses
  - points: [[0, 0], [8.55, 0], [8.55, -0.25], [9.45, -0.25], [9.45, 0], [11.55, 0], [11.55, -0.25], [12.45, -0.25], [12.45, 0], [17.55, 0], [17.55, -0.25], [18.45, -0.25], [18.45, 0], [20.55, 0], [20.55, -0.25], [21.45, -0.25], [21.45, 0], [30, 0], [30, 5.55], [30.25, 5.55], [30.25, 6.45], [30, 6.45], [30, 9.55], [30.25, 9.55], [30.25, 10.45], [30, 10.45], [30, 13.55], [30.25, 13.55], [30.25, 14.45], [30, 14.45], [30, 20], [21.45, 20], [21.45, 20.25], [20.55, 20.25], [20.55, 20], [18.45, 20], [18.45, 20.25], [17.55, 20.25], [17.55, 20], [12.45, 20], [12.45, 20.25], [11.55, 20.25], [11.55, 20], [9.45, 20], [9.45, 20.25], [8.55, 20.25], [8.55, 20], [0, 20], [0, 14.45], [-0.25, 14.45], [-0.25, 13.55], [0, 13.55], [0, 10.45], [-0.25, 10.45], [-0.25, 9.55], [0, 9.55], [0, 6.45], [-0.25, 6.45], [-0.25, 5.55], [0, 5.55], [0, 0]]
  # the office block west of the cross hallway
  - points: [[3, 3], [6.55, 3], [6.55, 3.25], [7.45, 3.25], [7.45, 3], [10.55, 3], [10.55, 3.25], [11.45, 3.25], [11.45, 3], [13.5, 3], [13.5, 6.55], [13.25, 6.55], [13.25, 7.45], [13.5, 7.45], [13.5, 12.55], [13.25, 12.55], [13.25, 13.45], [13.5, 13.45], [13.5, 17], [11.45, 17], [11.45, 16.75], [10.55, 16.75], [10.55, 17], [7.45, 17], [7.45, 16.75], [6.55, 16.75], [6.55, 17], [3, 17], [3, 12.45], [3.25, 12.45], [3.25, 11.55], [3, 11.55], [3, 8.45], [3.25, 8.45], [3.25, 7.55], [3, 7.55], [3, 3]]
  # the office block east of it; the gap at x = 27, y 11.55-12.45 is room 368's doorway
  - points: [[27, 12.45], [27, 17], [23.45, 17], [23.45, 16.75], [22.55, 16.75], [22.55, 17], [19.45, 17], [19.45, 16.75], [18.55, 16.75], [18.55, 17], [16.5, 17], [16.5, 13.45], [16.75, 13.45], [16.75, 12.55], [16.5, 12.55], [16.5, 7.45], [16.75, 7.45], [16.75, 6.55], [16.5, 6.55], [16.5, 3], [18.55, 3], [18.55, 3.25], [19.45, 3.25], [19.45, 3], [22.55, 3], [22.55, 3.25], [23.45, 3.25], [23.45, 3], [27, 3], [27, 7.55], [26.75, 7.55], [26.75, 8.45], [27, 8.45], [27, 11.55]]
  # room 368 (its east wall is the block's east face)
  - points: [[27, 9], [20.5, 9], [20.5, 15], [27, 15]]
    color: [206, 214, 224]
# room 368's door, open (the evaluation's realistic profile maps it closed: docs/evaluation.md)
doors:
  - {id: door_368, points: [[27, 11.55], [27, 12.45]], closed: false}
rooms:
  hallway: {name: west wing hallway, seed: [1.5, 10.0]}
  "368": {name: room 368, seed: [23.5, 12.0]}
objects:
  # A: south-west corner, west wall; seen looking west along the south hallway
  - {id: A_trigger, label: trigger, place: A, texture: textures/trigger.png, x: 0.0, y: 1.5, z: 1.2, yaw: 0.0, width: 0.3, height: 0.6}
  - {id: A_fiducial_1, label: fiducial_1, place: A, texture: textures/fiducial_1.png, x: 0.0, y: 0.7, z: 1.2, yaw: 0.0, width: 0.3, height: 0.3}
  - {id: A_fire_alarm, label: fire_alarm, place: A, texture: textures/fire_alarm.png, x: 0.0, y: 2.3, z: 1.45, yaw: 0.0, width: 0.2, height: 0.3}
  # B: south-east corner, east wall; seen looking east along the south hallway
  - {id: B_trigger, label: trigger, place: B, texture: textures/trigger.png, x: 30.0, y: 1.5, z: 1.2, yaw: 3.14159265, width: 0.3, height: 0.6}
  - {id: B_door, label: door, place: B, texture: textures/door.png, x: 30.0, y: 0.6, z: 1.0, yaw: 3.14159265, width: 0.9, height: 2.0}
  - {id: B_fire_extinguisher, label: fire_extinguisher, place: B, texture: textures/fire_extinguisher.png, x: 30.0, y: 2.2, z: 0.6, yaw: 3.14159265, width: 0.35, height: 0.7}
  - {id: B_fire_alarm, label: fire_alarm, place: B, texture: textures/fire_alarm.png, x: 30.0, y: 2.65, z: 1.45, yaw: 3.14159265, width: 0.2, height: 0.3}
  # C: north-west corner, north wall; seen looking north along the west hallway
  - {id: C_trigger, label: trigger, place: C, texture: textures/trigger.png, x: 1.5, y: 20.0, z: 1.2, yaw: -1.57079633, width: 0.3, height: 0.6}
  - {id: C_fiducial_1, label: fiducial_1, place: C, texture: textures/fiducial_1.png, x: 0.7, y: 20.0, z: 1.2, yaw: -1.57079633, width: 0.3, height: 0.3}
  - {id: C_door, label: door, place: C, texture: textures/door.png, x: 2.4, y: 20.0, z: 1.0, yaw: -1.57079633, width: 0.9, height: 2.0}
  # D: north-east corner, north wall; seen looking north along the east hallway
  - {id: D_trigger, label: trigger, place: D, texture: textures/trigger.png, x: 28.5, y: 20.0, z: 1.2, yaw: -1.57079633, width: 0.3, height: 0.6}
  - {id: D_door, label: door, place: D, texture: textures/door.png, x: 27.6, y: 20.0, z: 1.0, yaw: -1.57079633, width: 0.9, height: 2.0}
  - {id: D_poster_1, label: poster_1, place: D, texture: textures/poster_1.png, x: 29.35, y: 20.0, z: 1.35, yaw: -1.57079633, width: 0.6, height: 0.85}
  # E: north wall where the cross hallway meets the north hallway; seen looking north
  # along the cross hallway (its twin across the ring, the south wall at x = 15, is bare)
  - {id: E_trigger, label: trigger, place: E, texture: textures/trigger.png, x: 15.0, y: 20.0, z: 1.2, yaw: -1.57079633, width: 0.3, height: 0.6}
  - {id: E_fire_alarm, label: fire_alarm, place: E, texture: textures/fire_alarm.png, x: 14.2, y: 20.0, z: 1.45, yaw: -1.57079633, width: 0.2, height: 0.3}
  - {id: E_poster_2, label: poster_2, place: E, texture: textures/poster_2.png, x: 15.85, y: 20.0, z: 1.35, yaw: -1.57079633, width: 0.6, height: 0.85}
  # F: room 368; the trigger on its north wall, the second (room) marker on its west wall
  - {id: F_trigger, label: trigger, place: F, texture: textures/trigger.png, x: 24.0, y: 15.0, z: 1.2, yaw: -1.57079633, width: 0.3, height: 0.6}
  - {id: F_door, label: door, place: F, texture: textures/door.png, x: 22.3, y: 15.0, z: 1.0, yaw: -1.57079633, width: 0.9, height: 2.0}
  - {id: F_turtlebot, label: turtlebot, place: F, texture: textures/turtlebot.png, x: 23.2, y: 15.0, z: 0.225, yaw: -1.57079633, width: 0.4, height: 0.45}
  - {id: F_road_block, label: road_block, place: F, texture: textures/road_block.png, x: 25.0, y: 15.0, z: 0.4, yaw: -1.57079633, width: 0.6, height: 0.8}
  - {id: F_chair_2, label: chair_2, place: F, texture: textures/chair_2.png, x: 25.9, y: 15.0, z: 0.45, yaw: -1.57079633, width: 0.5, height: 0.9}
  - {id: F_room_marker, label: room_marker, place: F, texture: textures/room_marker.png, x: 20.5, y: 12.0, z: 1.2, yaw: 0.0, width: 0.3, height: 0.3}
  # the offices' doors in the recesses: plain panels, not library objects
  - {id: hall_door_1, color: [150, 108, 68], x: 9, y: -0.25, z: 1.0, yaw: 1.5707963, width: 0.86, height: 2.0}
  - {id: hall_door_2, color: [128, 92, 60], x: 9, y: 20.25, z: 1.0, yaw: -1.5707963, width: 0.86, height: 2.0}
  - {id: hall_door_3, color: [160, 120, 80], x: 12, y: -0.25, z: 1.0, yaw: 1.5707963, width: 0.86, height: 2.0}
  - {id: hall_door_4, color: [150, 108, 68], x: 12, y: 20.25, z: 1.0, yaw: -1.5707963, width: 0.86, height: 2.0}
  - {id: hall_door_5, color: [128, 92, 60], x: 18, y: -0.25, z: 1.0, yaw: 1.5707963, width: 0.86, height: 2.0}
  - {id: hall_door_6, color: [160, 120, 80], x: 18, y: 20.25, z: 1.0, yaw: -1.5707963, width: 0.86, height: 2.0}
  - {id: hall_door_7, color: [150, 108, 68], x: 21, y: -0.25, z: 1.0, yaw: 1.5707963, width: 0.86, height: 2.0}
  - {id: hall_door_8, color: [128, 92, 60], x: 21, y: 20.25, z: 1.0, yaw: -1.5707963, width: 0.86, height: 2.0}
  - {id: hall_door_9, color: [160, 120, 80], x: -0.25, y: 6, z: 1.0, yaw: 0, width: 0.86, height: 2.0}
  - {id: hall_door_10, color: [150, 108, 68], x: 30.25, y: 6, z: 1.0, yaw: 3.1415927, width: 0.86, height: 2.0}
  - {id: hall_door_11, color: [128, 92, 60], x: -0.25, y: 10, z: 1.0, yaw: 0, width: 0.86, height: 2.0}
  - {id: hall_door_12, color: [160, 120, 80], x: 30.25, y: 10, z: 1.0, yaw: 3.1415927, width: 0.86, height: 2.0}
  - {id: hall_door_13, color: [150, 108, 68], x: -0.25, y: 14, z: 1.0, yaw: 0, width: 0.86, height: 2.0}
  - {id: hall_door_14, color: [128, 92, 60], x: 30.25, y: 14, z: 1.0, yaw: 3.1415927, width: 0.86, height: 2.0}
  - {id: hall_door_15, color: [160, 120, 80], x: 7, y: 3.25, z: 1.0, yaw: -1.5707963, width: 0.86, height: 2.0}
  - {id: hall_door_16, color: [150, 108, 68], x: 7, y: 16.75, z: 1.0, yaw: 1.5707963, width: 0.86, height: 2.0}
  - {id: hall_door_17, color: [128, 92, 60], x: 11, y: 3.25, z: 1.0, yaw: -1.5707963, width: 0.86, height: 2.0}
  - {id: hall_door_18, color: [160, 120, 80], x: 11, y: 16.75, z: 1.0, yaw: 1.5707963, width: 0.86, height: 2.0}
  - {id: hall_door_19, color: [150, 108, 68], x: 19, y: 3.25, z: 1.0, yaw: -1.5707963, width: 0.86, height: 2.0}
  - {id: hall_door_20, color: [128, 92, 60], x: 19, y: 16.75, z: 1.0, yaw: 1.5707963, width: 0.86, height: 2.0}
  - {id: hall_door_21, color: [160, 120, 80], x: 23, y: 3.25, z: 1.0, yaw: -1.5707963, width: 0.86, height: 2.0}
  - {id: hall_door_22, color: [150, 108, 68], x: 23, y: 16.75, z: 1.0, yaw: 1.5707963, width: 0.86, height: 2.0}
  - {id: hall_door_23, color: [128, 92, 60], x: 3.25, y: 8, z: 1.0, yaw: 3.1415927, width: 0.86, height: 2.0}
  - {id: hall_door_24, color: [160, 120, 80], x: 3.25, y: 12, z: 1.0, yaw: 3.1415927, width: 0.86, height: 2.0}
  - {id: hall_door_25, color: [150, 108, 68], x: 26.75, y: 8, z: 1.0, yaw: 0, width: 0.86, height: 2.0}
  - {id: hall_door_26, color: [128, 92, 60], x: 13.25, y: 7, z: 1.0, yaw: 0, width: 0.86, height: 2.0}
  - {id: hall_door_27, color: [160, 120, 80], x: 16.75, y: 7, z: 1.0, yaw: 3.1415927, width: 0.86, height: 2.0}
  - {id: hall_door_28, color: [150, 108, 68], x: 13.25, y: 13, z: 1.0, yaw: 0, width: 0.86, height: 2.0}
  - {id: hall_door_29, color: [128, 92, 60], x: 16.75, y: 13, z: 1.0, yaw: 3.1415927, width: 0.86, height: 2.0}
robot:
  start: {x: 6.5, y: 1.5, yaw: 3.14159265}   # south hallway, facing place A 6.5 m away
  # the scripted demo's kidnaps (demo:=true): it turns until it sees place D; then the scan
  # there looks like where it was, so the camera has to notice
  kidnaps:
    - {label: "kidnapped to the east hallway, facing the wall", x: 28.5, y: 14.5, yaw: 0.0}
    - {label: "kidnapped to the cross hallway, facing place E", x: 15.0, y: 12.0, yaw: 1.57079633}
  max_v: 0.7          # m/s, TurtleBot 2 (Kobuki)
  max_w: 3.14159265   # rad/s
  odometry: {trans_per_trans: 4.0e-4, trans_per_rot: 1.0e-4, rot_per_rot: 4.0e-4,
             rot_per_trans: 1.0e-4, trans_scale: 1.01, rot_scale: 0.995}
camera:               # Logitech C920 (thesis §2.4.2)
  width: 1280
  height: 720
  focal_mm: 3.67
  sensor_mm: [4.80, 3.60]
  rate: 10            # frames per second the simulator publishes
  mount: {x: 0.10, y: 0.0, z: 0.45, yaw: 0.0, pitch: 0.0}   # on the TurtleBot's top plate
  effects: {exposure_sigma: 0.12, exposure_tau: 4.0, blur_sigma: 0.7, exposure_time: 0.02,
            vignetting: 0.25, noise_sigma: 2.5, jpeg_quality: 0}
laser:                # Hokuyo URG-04LX, front 180 degrees (thesis §2.4.1)
  angle_min: -1.57079633
  angle_max: 1.57079633
  angle_increment: 0.00613592315   # 2 pi / 1024
  range_min: 0.02
  range_max: 5.6
  noise_sigma: 0.01
  rate: 10
  x: 0.0
  y: 0.0
  z: 0.30
  yaw: 0.0
