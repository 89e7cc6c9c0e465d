name: broun_hall_west_wing_3f
triggers:
  trigger: {width: 0.3, height: 0.6, image: ../broun_hall/images/trigger.png}
objects:
  fiducial_1: {width: 0.3, height: 0.3, image: ../broun_hall/images/fiducial_1.png}
  poster_3: {width: 0.6, height: 0.85}
  bench: {width: 1.5, height: 0.5}
  recycling_bin: {width: 0.5, height: 0.9}
  water_fountain: {width: 0.5, height: 1.0}
  clock: {width: 0.3, height: 0.3}
  timetable: {width: 0.6, height: 0.8}
  door: {width: 0.9, height: 2.0, image: ../broun_hall/images/door.png}
  whiteboard: {width: 0.9, height: 0.6}
  first_aid_kit: {width: 0.4, height: 0.3}
  map_board: {width: 0.5, height: 0.6}
  notice_board: {width: 0.9, height: 0.6}
  fire_extinguisher: {width: 0.35, height: 0.7, image: ../broun_hall/images/fire_extinguisher.png}
  calendar: {width: 0.5, height: 0.6}
  wet_floor_sign: {width: 0.3, height: 0.6}
  painting: {width: 0.6, height: 0.5}
  poster_2: {width: 0.6, height: 0.85, image: ../broun_hall/images/poster_2.png}
  desk: {width: 1.2, height: 0.75}
  bookshelf: {width: 0.9, height: 1.8}
  poster_1: {width: 0.6, height: 0.85, image: ../broun_hall/images/poster_1.png}
  road_block: {width: 0.6, height: 0.8, image: ../broun_hall/images/road_block.png}
  chair_2: {width: 0.5, height: 0.9, image: ../broun_hall/images/chair_2.png}
  turtlebot: {width: 0.4, height: 0.45, image: ../broun_hall/images/turtlebot.png}
places:
  A:
    trigger: trigger
    kind: hallway
    marker: {x: 0.0, y: 1.5, yaw: 0.0, z: 0.8}
    objects: [fiducial_1, poster_3]
  L2:
    trigger: trigger
    kind: hallway
    marker: {x: 3.17, y: 3.0, yaw: -1.57079633, z: 0.8}
    objects: [bench, recycling_bin]
  L1:
    trigger: trigger
    kind: hallway
    marker: {x: 3.0, y: 3.17, yaw: 3.14159265, z: 0.8}
    objects: [water_fountain, clock]
  G:
    trigger: trigger
    kind: hallway
    marker: {x: 1.5, y: 0.0, yaw: 1.57079633, z: 0.8}
    objects: [poster_3, timetable]
  C:
    trigger: trigger
    kind: hallway
    marker: {x: 1.5, y: 20.0, yaw: -1.57079633, z: 0.8}
    objects: [door, whiteboard]
  M1:
    trigger: trigger
    kind: hallway
    marker: {x: 13.33, y: 3.0, yaw: -1.57079633, z: 0.8}
    objects: [first_aid_kit, map_board]
  K:
    trigger: trigger
    kind: hallway
    marker: {x: 15.0, y: 0.0, yaw: 1.57079633, z: 0.8}
    objects: [notice_board, fire_extinguisher]
  M2:
    trigger: trigger
    kind: hallway
    marker: {x: 16.68, y: 3.0, yaw: -1.57079633, z: 0.8}
    objects: [calendar, wet_floor_sign]
  B:
    trigger: trigger
    kind: hallway
    marker: {x: 30.0, y: 1.5, yaw: 3.14159265, z: 0.8}
    objects: [poster_3, fire_extinguisher, door]
  L5:
    trigger: trigger
    kind: hallway
    marker: {x: 3.0, y: 16.83, yaw: 3.14159265, z: 0.8}
    objects: [bench, painting]
  I:
    trigger: trigger
    kind: hallway
    marker: {x: 0.0, y: 18.5, yaw: 0.0, z: 0.8}
    objects: [calendar, notice_board]
  E:
    trigger: trigger
    kind: hallway
    marker: {x: 15.0, y: 20.0, yaw: -1.57079633, z: 0.8}
    objects: [poster_3, poster_2]
  L6:
    trigger: trigger
    kind: hallway
    marker: {x: 3.17, y: 17.0, yaw: 1.57079633, z: 0.8}
    objects: [first_aid_kit, wet_floor_sign]
  L4:
    trigger: trigger
    kind: hallway
    marker: {x: 26.83, y: 3.0, yaw: -1.57079633, z: 0.8}
    objects: [water_fountain, painting]
  L3:
    trigger: trigger
    kind: hallway
    marker: {x: 27.0, y: 3.17, yaw: 0.0, z: 0.8}
    objects: [clock, first_aid_kit]
  H:
    trigger: trigger
    kind: hallway
    marker: {x: 28.5, y: 0.0, yaw: 1.57079633, z: 0.8}
    objects: [painting, notice_board]
  M3:
    trigger: trigger
    kind: hallway
    marker: {x: 13.33, y: 17.0, yaw: 1.57079633, z: 0.8}
    objects: [clock, painting]
  M4:
    trigger: trigger
    kind: hallway
    marker: {x: 16.68, y: 17.0, yaw: 1.57079633, z: 0.8}
    objects: [calendar, map_board]
  J:
    trigger: trigger
    kind: hallway
    marker: {x: 30.0, y: 18.5, yaw: 3.14159265, z: 0.8}
    objects: [poster_3, calendar]
  F2:
    trigger: trigger
    kind: room
    marker: {x: 24.0, y: 9.0, yaw: 1.57079633, z: 0.8}
    objects: [desk, bookshelf]
    second_marker: {x: 20.5, y: 12.0, yaw: 0.0, z: 0.8}
  D:
    trigger: trigger
    kind: hallway
    marker: {x: 28.5, y: 20.0, yaw: -1.57079633, z: 0.8}
    objects: [poster_1, water_fountain]
  F:
    trigger: trigger
    kind: room
    marker: {x: 24.0, y: 15.0, yaw: -1.57079633, z: 0.8}
    objects: [door, road_block, chair_2, turtlebot]
    second_marker: {x: 20.5, y: 12.0, yaw: 0.0, z: 0.8}
  L7:
    trigger: trigger
    kind: hallway
    marker: {x: 27.0, y: 16.83, yaw: 0.0, z: 0.8}
    objects: [recycling_bin, wet_floor_sign]
  L8:
    trigger: trigger
    kind: hallway
    marker: {x: 26.83, y: 17.0, yaw: 1.57079633, z: 0.8}
    objects: [map_board, clock]
room_marker: {width: 0.3, height: 0.3, image: ../broun_hall/images/room_marker.png}
marking:
  fov: [1.8, 14.0]
  angle_deg: 50.0
  threshold: 0.6
  start: [2.2, 1.5]
  places:
  - id: A
    kind: hallway
    objects: [fiducial_1, poster_3]
    fiducials_added: []
    at: [2.225, 1.525]
    min_distance: null
    total_distance: 0.0
    covers: 13744
  - id: L2
    kind: hallway
    objects: [bench, recycling_bin]
    fiducials_added: []
    at: [1.775, 1.525]
    min_distance: 1.0
    total_distance: 1.0
    covers: 2580
  - id: L1
    kind: hallway
    objects: [water_fountain, clock]
    fiducials_added: []
    at: [1.525, 1.625]
    min_distance: 1.0
    total_distance: 2.0
    covers: 2632
  - id: G
    kind: hallway
    objects: [poster_3, timetable]
    fiducials_added: []
    at: [1.725, 1.925]
    min_distance: 0.6667
    total_distance: 2.6667
    covers: 13744
  - id: C
    kind: hallway
    objects: [door, whiteboard]
    fiducials_added: []
    at: [-0.025, 9.775]
    min_distance: 1.0
    total_distance: 4.0
    covers: 13744
  - id: M1
    kind: hallway
    objects: [first_aid_kit, map_board]
    fiducials_added: []
    at: [11.775, 0.025]
    min_distance: 1.0
    total_distance: 5.0
    covers: 2655
  - id: K
    kind: hallway
    objects: [notice_board, fire_extinguisher]
    fiducials_added: []
    at: [14.025, 1.525]
    min_distance: 1.0
    total_distance: 6.0
    covers: 14426
  - id: M2
    kind: hallway
    objects: [calendar, wet_floor_sign]
    fiducials_added: []
    at: [15.125, 1.525]
    min_distance: 1.0
    total_distance: 7.0
    covers: 2655
  - id: B
    kind: hallway
    objects: [poster_3, fire_extinguisher, door]
    fiducials_added: []
    at: [16.025, 1.475]
    min_distance: 0.75
    total_distance: 7.0
    covers: 13744
  - id: L5
    kind: hallway
    objects: [bench, painting]
    fiducials_added: []
    at: [-0.025, 14.175]
    min_distance: 0.6667
    total_distance: 8.6667
    covers: 2632
  - id: I
    kind: hallway
    objects: [calendar, notice_board]
    fiducials_added: []
    at: [2.225, 18.375]
    min_distance: 0.6667
    total_distance: 9.3333
    covers: 13744
  - id: E
    kind: hallway
    objects: [poster_3, poster_2]
    fiducials_added: []
    at: [13.475, 6.775]
    min_distance: 0.6667
    total_distance: 10.0833
    covers: 14426
  - id: L6
    kind: hallway
    objects: [first_aid_kit, wet_floor_sign]
    fiducials_added: []
    at: [1.775, 18.325]
    min_distance: 0.6667
    total_distance: 11.3333
    covers: 2580
  - id: L4
    kind: hallway
    objects: [water_fountain, painting]
    fiducials_added: []
    at: [28.225, 1.525]
    min_distance: 0.6667
    total_distance: 12.3333
    covers: 2580
  - id: L3
    kind: hallway
    objects: [clock, first_aid_kit]
    fiducials_added: []
    at: [28.475, 1.625]
    min_distance: 0.6667
    total_distance: 13.0
    covers: 2632
  - id: H
    kind: hallway
    objects: [painting, notice_board]
    fiducials_added: []
    at: [28.275, 1.925]
    min_distance: 0.6667
    total_distance: 13.6667
    covers: 13744
  - id: M3
    kind: hallway
    objects: [clock, painting]
    fiducials_added: []
    at: [11.775, 19.975]
    min_distance: 0.6667
    total_distance: 14.3333
    covers: 2655
  - id: M4
    kind: hallway
    objects: [calendar, map_board]
    fiducials_added: []
    at: [15.225, 18.225]
    min_distance: 0.6667
    total_distance: 16.0
    covers: 2655
  - id: J
    kind: hallway
    objects: [poster_3, calendar]
    fiducials_added: []
    at: [16.025, 18.525]
    min_distance: 0.6667
    total_distance: 15.75
    covers: 13744
  - id: F2
    kind: room
    objects: [desk, bookshelf]
    fiducials_added: []
    at: [27.025, 11.775]
    min_distance: 1.0
    total_distance: 19.0
    covers: 9410
  - id: D
    kind: hallway
    objects: [poster_1, water_fountain]
    fiducials_added: []
    at: [30.025, 9.775]
    min_distance: 0.6667
    total_distance: 19.3333
    covers: 13782
  - id: F
    kind: room
    objects: [door, road_block, chair_2, turtlebot]
    fiducials_added: []
    at: [26.775, 11.325]
    min_distance: 0.8
    total_distance: 20.6333
    covers: 9410
  - id: L7
    kind: hallway
    objects: [recycling_bin, wet_floor_sign]
    fiducials_added: []
    at: [30.025, 14.175]
    min_distance: 0.6667
    total_distance: 21.0
    covers: 2632
  - id: L8
    kind: hallway
    objects: [map_board, clock]
    fiducials_added: []
    at: [28.225, 18.325]
    min_distance: 0.6667
    total_distance: 21.3333
    covers: 2580
  fiducials_used: [fiducial_1]
  free_cells: 121760
  covered_cells: 118953
  coverage: 0.9769
  min_distance: 0.6667
  mean_distance: 0.9437
  uncovered: {no candidate visible: 2807}
  uncovered_examples:
    no candidate visible:
    - [6.775, 3.025]
    - [6.825, 3.025]
    - [6.875, 3.025]
    - [3.025, 7.775]
    - [3.025, 7.825]
  failed_candidates: []
  unseen_candidates: []
  rooms:
    '368': [F2, F]
  not_floor: {closer than the robot's radius to a wall or an unmapped region: 14132}
  unfit_candidates: {}
