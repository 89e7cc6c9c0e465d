# Simulated Atrium Hall: an open atrium with four pillars, four corridors and room 201.
# Format: docs/world_format.md. Metres, radians, map frame (REP 103); colours [r, g, b].
#
# A 20 x 20 m atrium (x 0-20, y 0-20) with four 0.8 m square pillars at (6, 6), (14, 6),
# (6, 14) and (14, 14); from its middle the URG-04LX (5.6 m) sees a pillar face or nothing.
# A 3 m wide, 8 m long corridor leaves the middle of each side (west x -8-0, east x 20-28 at
# y 8.5-11.5; south y -8-0, north y 20-28 at x 8.5-11.5). The floor is the same when turned by
# a quarter turn about (10, 10) and mirrored about its axes, so the laser alone cannot tell the
# corridors, the atrium's sides or its corners apart; only room 201 (x 22-28, y 11.5-17.5, its
# doorway in the east corridor's north wall at x = 25) breaks the symmetry.
# Places (library.yaml): a trigger marker with its objects on the same wall. Objects are prints
# of scikit-image's sample photographs (tools/make_atrium_hall.py), shared between places.
name: atrium_hall
wall_height: 3.5
wall_color: [218, 212, 200]
floor_color: [150, 146, 140]
ceiling_color: [244, 244, 240]
walls:
  # the atrium, its corridors and room 201's outer walls
  - points: [[0, 0], [8.5, 0], [8.5, -8], [11.5, -8], [11.5, 0], [20, 0], [20, 8.5], [28, 8.5], [28, 17.5], [22, 17.5], [22, 11.5], [20, 11.5], [20, 20], [11.5, 20], [11.5, 28], [8.5, 28], [8.5, 20], [0, 20], [0, 11.5], [-8, 11.5], [-8, 8.5], [0, 8.5], [0, 0]]
  # room 201's south wall, the east corridor's north wall; the doorway x 24.55-25.45
  - points: [[22, 11.5], [24.55, 11.5]]
    color: [206, 214, 224]
  - points: [[25.45, 11.5], [28, 11.5]]
    color: [206, 214, 224]
  # the pillars
  - points: [[5.6, 5.6], [6.4, 5.6], [6.4, 6.4], [5.6, 6.4], [5.6, 5.6]]
    color: [190, 186, 180]
  - points: [[13.6, 5.6], [14.4, 5.6], [14.4, 6.4], [13.6, 6.4], [13.6, 5.6]]
    color: [190, 186, 180]
  - points: [[5.6, 13.6], [6.4, 13.6], [6.4, 14.4], [5.6, 14.4], [5.6, 13.6]]
    color: [190, 186, 180]
  - points: [[13.6, 13.6], [14.4, 13.6], [14.4, 14.4], [13.6, 14.4], [13.6, 13.6]]
    color: [190, 186, 180]
rooms:
  atrium: {name: atrium and corridors, seed: [10.0, 10.0]}
  "201": {name: room 201, seed: [25.0, 14.5]}
objects:
  # south_wall_west: the atrium's south wall, west of the south corridor
  - {id: SW_trigger, label: trigger, place: south_wall_west, texture: textures/trigger.png, x: 4.0, y: 0.0, z: 1.2, yaw: 1.57079633, width: 0.3, height: 0.6}
  - {id: SW_astronaut, label: astronaut, place: south_wall_west, texture: textures/astronaut.jpg, x: 3.1, y: 0.0, z: 1.4, yaw: 1.57079633, width: 0.6, height: 0.6}
  - {id: SW_coins, label: coins, place: south_wall_west, texture: textures/coins.jpg, x: 4.85, y: 0.0, z: 1.35, yaw: 1.57079633, width: 0.5, height: 0.4}
  # north_wall_east: its half-turn twin on the north wall (the astronaut where it has it)
  - {id: NE_trigger, label: trigger, place: north_wall_east, texture: textures/trigger.png, x: 16.0, y: 20.0, z: 1.2, yaw: -1.57079633, width: 0.3, height: 0.6}
  - {id: NE_astronaut, label: astronaut, place: north_wall_east, texture: textures/astronaut.jpg, x: 16.9, y: 20.0, z: 1.4, yaw: -1.57079633, width: 0.6, height: 0.6}
  - {id: NE_coffee, label: coffee, place: north_wall_east, texture: textures/coffee.jpg, x: 15.15, y: 20.0, z: 1.4, yaw: -1.57079633, width: 0.75, height: 0.5}
  - {id: NE_moon, label: moon, place: north_wall_east, texture: textures/moon.jpg, x: 14.25, y: 20.0, z: 1.4, yaw: -1.57079633, width: 0.6, height: 0.6}
  # west_corridor_end
  - {id: WC_trigger, label: trigger, place: west_corridor_end, texture: textures/trigger.png, x: -8.0, y: 10.0, z: 1.2, yaw: 0.0, width: 0.3, height: 0.6}
  - {id: WC_coffee, label: coffee, place: west_corridor_end, texture: textures/coffee.jpg, x: -8.0, y: 9.05, z: 1.4, yaw: 0.0, width: 0.75, height: 0.5}
  - {id: WC_chelsea, label: chelsea, place: west_corridor_end, texture: textures/chelsea.jpg, x: -8.0, y: 10.95, z: 1.4, yaw: 0.0, width: 0.75, height: 0.5}
  # south_corridor_end: the west corridor's end turned a quarter turn
  - {id: SC_trigger, label: trigger, place: south_corridor_end, texture: textures/trigger.png, x: 10.0, y: -8.0, z: 1.2, yaw: 1.57079633, width: 0.3, height: 0.6}
  - {id: SC_coffee, label: coffee, place: south_corridor_end, texture: textures/coffee.jpg, x: 10.95, y: -8.0, z: 1.4, yaw: 1.57079633, width: 0.75, height: 0.5}
  - {id: SC_coins, label: coins, place: south_corridor_end, texture: textures/coins.jpg, x: 9.05, y: -8.0, z: 1.35, yaw: 1.57079633, width: 0.5, height: 0.4}
  # north_corridor_end (the east corridor's end is bare)
  - {id: NC_trigger, label: trigger, place: north_corridor_end, texture: textures/trigger.png, x: 10.0, y: 28.0, z: 1.2, yaw: -1.57079633, width: 0.3, height: 0.6}
  - {id: NC_cameraman, label: cameraman, place: north_corridor_end, texture: textures/cameraman.jpg, x: 9.05, y: 28.0, z: 1.4, yaw: -1.57079633, width: 0.6, height: 0.6}
  - {id: NC_chelsea, label: chelsea, place: north_corridor_end, texture: textures/chelsea.jpg, x: 10.95, y: 28.0, z: 1.4, yaw: -1.57079633, width: 0.75, height: 0.5}
  # east_wall_south: the atrium's east wall, south of the east corridor
  - {id: EW_trigger, label: trigger, place: east_wall_south, texture: textures/trigger.png, x: 20.0, y: 4.0, z: 1.2, yaw: 3.14159265, width: 0.3, height: 0.6}
  - {id: EW_chelsea, label: chelsea, place: east_wall_south, texture: textures/chelsea.jpg, x: 20.0, y: 3.15, z: 1.4, yaw: 3.14159265, width: 0.75, height: 0.5}
  - {id: EW_retina, label: retina, place: east_wall_south, texture: textures/retina.jpg, x: 20.0, y: 4.8, z: 1.4, yaw: 3.14159265, width: 0.5, height: 0.5}
  - {id: EW_coins, label: coins, place: east_wall_south, texture: textures/coins.jpg, x: 20.0, y: 2.4, z: 1.35, yaw: 3.14159265, width: 0.5, height: 0.4}
  # west_wall_north: its half-turn twin on the west wall
  - {id: WW_trigger, label: trigger, place: west_wall_north, texture: textures/trigger.png, x: 0.0, y: 16.0, z: 1.2, yaw: 0.0, width: 0.3, height: 0.6}
  - {id: WW_chelsea, label: chelsea, place: west_wall_north, texture: textures/chelsea.jpg, x: 0.0, y: 16.85, z: 1.4, yaw: 0.0, width: 0.75, height: 0.5}
  - {id: WW_astronaut, label: astronaut, place: west_wall_north, texture: textures/astronaut.jpg, x: 0.0, y: 15.15, z: 1.4, yaw: 0.0, width: 0.6, height: 0.6}
  # room_201: the trigger on its north wall, the second (room) marker on its west wall
  - {id: R_trigger, label: trigger, place: room_201, texture: textures/trigger.png, x: 25.0, y: 17.5, z: 1.2, yaw: -1.57079633, width: 0.3, height: 0.6}
  - {id: R_cameraman, label: cameraman, place: room_201, texture: textures/cameraman.jpg, x: 24.1, y: 17.5, z: 1.3, yaw: -1.57079633, width: 0.6, height: 0.6}
  - {id: R_immunohistochemistry, label: immunohistochemistry, place: room_201, texture: textures/immunohistochemistry.jpg, x: 25.9, y: 17.5, z: 1.3, yaw: -1.57079633, width: 0.5, height: 0.5}
  - {id: R_page, label: page, place: room_201, texture: textures/page.jpg, x: 26.75, y: 17.5, z: 1.4, yaw: -1.57079633, width: 0.6, height: 0.3}
  - {id: R_room_marker, label: room_marker, place: room_201, texture: textures/room_marker.png, x: 22.0, y: 14.5, z: 1.2, yaw: 0.0, width: 0.3, height: 0.3}
  # doors along the corridors, 4 m in: plain panels, not library objects (room 201's doorway
  # takes the east corridor's north one)
  - {id: door_w_s, color: [150, 108, 68], x: -4, y: 8.5, z: 1.0, yaw: 1.5707963, width: 0.9, height: 2.0}
  - {id: door_w_n, color: [128, 92, 60], x: -4, y: 11.5, z: 1.0, yaw: -1.5707963, width: 0.9, height: 2.0}
  - {id: door_e_s, color: [160, 120, 80], x: 24, y: 8.5, z: 1.0, yaw: 1.5707963, width: 0.9, height: 2.0}
  - {id: door_s_w, color: [150, 108, 68], x: 8.5, y: -4, z: 1.0, yaw: 0.0, width: 0.9, height: 2.0}
  - {id: door_s_e, color: [128, 92, 60], x: 11.5, y: -4, z: 1.0, yaw: 3.1415927, width: 0.9, height: 2.0}
  - {id: door_n_w, color: [160, 120, 80], x: 8.5, y: 24, z: 1.0, yaw: 0.0, width: 0.9, height: 2.0}
  - {id: door_n_e, color: [150, 108, 68], x: 11.5, y: 24, z: 1.0, yaw: 3.1415927, width: 0.9, height: 2.0}
robot:
  start: {x: 4.0, y: 6.0, yaw: -1.57079633}   # in the atrium, facing south_wall_west 6 m away
  max_v: 0.7          # m/s, TurtleBot 2 (Kobuki)
  max_w: 3.14159265   # rad/s
  odometry: {trans_per_trans: 4.0e-4, trans_per_rot: 1.0e-4, rot_per_rot: 4.0e-4,
             rot_per_trans: 1.0e-4, trans_scale: 1.01, rot_scale: 0.995}
camera:               # Logitech C920 (thesis §2.4.2)
  width: 1280
  height: 720
  focal_mm: 3.67
  sensor_mm: [4.80, 3.60]
  rate: 10
  mount: {x: 0.10, y: 0.0, z: 0.45, yaw: 0.0, pitch: 0.0}
  effects: {exposure_sigma: 0.12, exposure_tau: 4.0, blur_sigma: 0.7, exposure_time: 0.02,
            vignetting: 0.25, noise_sigma: 2.5, jpeg_quality: 0}
laser:                # Hokuyo URG-04LX, front 180 degrees (thesis §2.4.1)
  angle_min: -1.57079633
  angle_max: 1.57079633
  angle_increment: 0.00613592315
  range_min: 0.02
  range_max: 5.6
  noise_sigma: 0.01
  rate: 10
  x: 0.0
  y: 0.0
  z: 0.30
  yaw: 0.0
