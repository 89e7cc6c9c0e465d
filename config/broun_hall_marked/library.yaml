name: broun_hall_west_wing_3f
triggers:
  trigger: {width: 0.3, height: 0.6, image: ../broun_hall/images/trigger.png}
objects:
  fiducial_1: {width: 0.3, height: 0.3, image: ../broun_hall/images/fiducial_1.png}
  poster_3: {width: 0.6, height: 0.85}
  timetable: {width: 0.6, height: 0.8}
  water_fountain: {width: 0.5, height: 1.0}
  clock: {width: 0.3, height: 0.3}
  first_aid_kit: {width: 0.4, height: 0.3}
  map_board: {width: 0.5, height: 0.6}
  door: {width: 0.9, height: 2.0, image: ../broun_hall/images/door.png}
  whiteboard: {width: 0.9, height: 0.6}
  notice_board: {width: 0.9, height: 0.6}
  fire_extinguisher: {width: 0.35, height: 0.7, image: ../broun_hall/images/fire_extinguisher.png}
  calendar: {width: 0.5, height: 0.6}
  wet_floor_sign: {width: 0.3, height: 0.6}
  bench: {width: 1.5, height: 0.5}
  painting: {width: 0.6, height: 0.5}
  desk: {width: 1.2, height: 0.75}
  road_block: {width: 0.6, height: 0.8, image: ../broun_hall/images/road_block.png}
  poster_2: {width: 0.6, height: 0.85, image: ../broun_hall/images/poster_2.png}
  poster_1: {width: 0.6, height: 0.85, image: ../broun_hall/images/poster_1.png}
  chair_2: {width: 0.5, height: 0.9, image: ../broun_hall/images/chair_2.png}
  turtlebot: {width: 0.4, height: 0.45, image: ../broun_hall/images/turtlebot.png}
  bookshelf: {width: 0.9, height: 1.8}
  recycling_bin: {width: 0.5, height: 0.9}
places:
  A:
    trigger: trigger
    kind: hallway
    marker: {x: 0.0, y: 1.5, yaw: 0.0, z: 0.8}
    objects: [fiducial_1, poster_3]
  G:
    trigger: trigger
    kind: hallway
    marker: {x: 1.5, y: 0.0, yaw: 1.57079633, z: 0.8}
    objects: [poster_3, timetable]
  L1:
    trigger: trigger
    kind: hallway
    marker: {x: 3.0, y: 3.17, yaw: 3.14159265, z: 0.8}
    objects: [water_fountain, clock]
  M1:
    trigger: trigger
    kind: hallway
    marker: {x: 13.33, y: 3.0, yaw: -1.57079633, z: 0.8}
    objects: [first_aid_kit, map_board]
  C:
    trigger: trigger
    kind: hallway
    marker: {x: 1.5, y: 20.0, yaw: -1.57079633, z: 0.8}
    objects: [door, whiteboard]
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
  I:
    trigger: trigger
    kind: hallway
    marker: {x: 0.0, y: 18.5, yaw: 0.0, z: 0.8}
    objects: [calendar, notice_board]
  L5:
    trigger: trigger
    kind: hallway
    marker: {x: 3.0, y: 16.83, yaw: 3.14159265, z: 0.8}
    objects: [bench, painting]
  N2:
    trigger: trigger
    kind: hallway
    marker: {x: 21.75, y: 3.0, yaw: -1.57079633, z: 0.8}
    objects: [desk, road_block]
  L6:
    trigger: trigger
    kind: hallway
    marker: {x: 3.17, y: 17.0, yaw: 1.57079633, z: 0.8}
    objects: [first_aid_kit, wet_floor_sign]
  B:
    trigger: trigger
    kind: hallway
    marker: {x: 30.0, y: 1.5, yaw: 3.14159265, z: 0.8}
    objects: [poster_3, fire_extinguisher, door]
  N1:
    trigger: trigger
    kind: hallway
    marker: {x: 21.75, y: 0.0, yaw: 1.57079633, z: 0.8}
    objects: [timetable, whiteboard]
  E:
    trigger: trigger
    kind: hallway
    marker: {x: 15.0, y: 20.0, yaw: -1.57079633, z: 0.8}
    objects: [poster_3, poster_2]
  H:
    trigger: trigger
    kind: hallway
    marker: {x: 28.5, y: 0.0, yaw: 1.57079633, z: 0.8}
    objects: [painting, notice_board]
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
  M3:
    trigger: trigger
    kind: hallway
    marker: {x: 13.33, y: 17.0, yaw: 1.57079633, z: 0.8}
    objects: [clock, painting]
  D:
    trigger: trigger
    kind: hallway
    marker: {x: 28.5, y: 20.0, yaw: -1.57079633, z: 0.8}
    objects: [poster_1, water_fountain]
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
  F:
    trigger: trigger
    kind: room
    marker: {x: 24.0, y: 15.0, yaw: -1.57079633, z: 0.8}
    objects: [door, road_block, chair_2, turtlebot]
    second_marker: {x: 20.5, y: 12.0, yaw: 0.0, z: 0.8}
  F2:
    trigger: trigger
    kind: room
    marker: {x: 24.0, y: 9.0, yaw: 1.57079633, z: 0.8}
    objects: [desk, bookshelf]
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
  reach: {chair_2: 13.7, door: 13.7, fiducial_1: 12.2, fire_extinguisher: 10.1, poster_1: 14.6,
    poster_2: 14.6, road_block: 14.1, turtlebot: 8.7}
  trigger_reach: {trigger: 13.0}
  places:
  - id: A
    kind: hallway
    objects: [fiducial_1, poster_3]
    fiducials_added: []
    at: [2.225, 1.525]
    total_distance: 0.0
    covers: 11505
    distance_m: [1.8, 12.2]
  - id: G
    kind: hallway
    objects: [poster_3, timetable]
    fiducials_added: []
    at: [1.825, 1.925]
    min_distance: 0.6667
    total_distance: 0.6667
    covers: 11822
    distance_m: [1.8, 13.0]
  - id: L1
    kind: hallway
    objects: [water_fountain, clock]
    fiducials_added: []
    at: [0.625, 1.525]
    min_distance: 1.0
    total_distance: 2.0
    covers: 1786
    distance_m: [1.8, 13.0]
  - id: M1
    kind: hallway
    objects: [first_aid_kit, map_board]
    fiducials_added: []
    at: [12.225, 1.075]
    min_distance: 1.0
    total_distance: 3.0
    covers: 1739
    distance_m: [1.8, 13.0]
  - id: C
    kind: hallway
    objects: [door, whiteboard]
    fiducials_added: []
    at: [-0.025, 9.775]
    min_distance: 1.0
    total_distance: 4.0
    covers: 7526
    distance_m: [1.8, 13.0]
  - id: K
    kind: hallway
    objects: [notice_board, fire_extinguisher]
    fiducials_added: []
    at: [12.925, 2.775]
    min_distance: 1.0
    total_distance: 5.0
    covers: 9070
    distance_m: [1.8, 10.1]
  - id: M2
    kind: hallway
    objects: [calendar, wet_floor_sign]
    fiducials_added: []
    at: [15.025, 0.575]
    min_distance: 1.0
    total_distance: 6.0
    covers: 1756
    distance_m: [1.8, 13.0]
  - id: I
    kind: hallway
    objects: [calendar, notice_board]
    fiducials_added: []
    at: [2.775, 15.225]
    min_distance: 0.6667
    total_distance: 6.3333
    covers: 10502
    distance_m: [1.8, 13.0]
  - id: L5
    kind: hallway
    objects: [bench, painting]
    fiducials_added: []
    at: [-0.025, 14.175]
    min_distance: 1.0
    total_distance: 8.0
    covers: 1224
    distance_m: [1.8, 13.0]
  - id: N2
    kind: hallway
    objects: [desk, road_block]
    fiducials_added: []
    at: [19.225, 0.875]
    min_distance: 1.0
    total_distance: 9.0
    covers: 1328
    distance_m: [1.8, 13.0]
  - id: L6
    kind: hallway
    objects: [first_aid_kit, wet_floor_sign]
    fiducials_added: []
    at: [1.925, 18.975]
    min_distance: 0.6667
    total_distance: 9.3333
    covers: 1793
    distance_m: [1.8, 13.0]
  - id: B
    kind: hallway
    objects: [poster_3, fire_extinguisher, door]
    fiducials_added: []
    at: [21.175, 1.225]
    min_distance: 0.75
    total_distance: 10.0
    covers: 6198
    distance_m: [1.8, 10.1]
  - id: N1
    kind: hallway
    objects: [timetable, whiteboard]
    fiducials_added: []
    at: [20.525, 2.625]
    min_distance: 0.6667
    total_distance: 11.3333
    covers: 1435
    distance_m: [1.8, 13.0]
  - id: E
    kind: hallway
    objects: [poster_3, poster_2]
    fiducials_added: []
    at: [13.725, 10.125]
    min_distance: 0.6667
    total_distance: 12.0833
    covers: 12074
    distance_m: [1.8, 13.0]
  - id: H
    kind: hallway
    objects: [painting, notice_board]
    fiducials_added: []
    at: [25.375, 2.625]
    min_distance: 0.6667
    total_distance: 13.0
    covers: 9675
    distance_m: [1.8, 13.0]
  - id: L4
    kind: hallway
    objects: [water_fountain, painting]
    fiducials_added: []
    at: [27.575, 0.975]
    min_distance: 0.6667
    total_distance: 14.0
    covers: 1581
    distance_m: [1.8, 13.0]
  - id: L3
    kind: hallway
    objects: [clock, first_aid_kit]
    fiducials_added: []
    at: [29.325, 1.525]
    min_distance: 0.6667
    total_distance: 15.0
    covers: 1811
    distance_m: [1.8, 13.0]
  - id: M3
    kind: hallway
    objects: [clock, painting]
    fiducials_added: []
    at: [11.775, 19.975]
    min_distance: 0.6667
    total_distance: 15.3333
    covers: 1703
    distance_m: [1.8, 13.0]
  - id: D
    kind: hallway
    objects: [poster_1, water_fountain]
    fiducials_added: []
    at: [27.225, 7.075]
    min_distance: 0.6667
    total_distance: 17.3333
    covers: 12163
    distance_m: [1.8, 13.0]
  - id: M4
    kind: hallway
    objects: [calendar, map_board]
    fiducials_added: []
    at: [15.025, 19.525]
    min_distance: 0.6667
    total_distance: 18.0
    covers: 1688
    distance_m: [1.8, 13.0]
  - id: J
    kind: hallway
    objects: [poster_3, calendar]
    fiducials_added: []
    at: [17.325, 17.275]
    min_distance: 0.6667
    total_distance: 17.75
    covers: 12200
    distance_m: [1.8, 13.0]
  - id: F
    kind: room
    objects: [door, road_block, chair_2, turtlebot]
    fiducials_added: []
    at: [26.775, 11.125]
    min_distance: 0.8
    total_distance: 20.4333
    covers: 6592
    distance_m: [1.0, 8.7]
  - id: F2
    kind: room
    objects: [desk, bookshelf]
    fiducials_added: []
    at: [26.575, 12.425]
    min_distance: 0.6667
    total_distance: 21.6667
    covers: 7049
    distance_m: [1.0, 13.0]
  - id: L7
    kind: hallway
    objects: [recycling_bin, wet_floor_sign]
    fiducials_added: []
    at: [30.025, 14.175]
    min_distance: 0.6667
    total_distance: 22.3333
    covers: 1781
    distance_m: [1.8, 13.0]
  - id: L8
    kind: hallway
    objects: [map_board, clock]
    fiducials_added: []
    at: [28.175, 19.175]
    min_distance: 0.6667
    total_distance: 22.3333
    covers: 1704
    distance_m: [1.8, 13.0]
  fiducials_used: [fiducial_1]
  free_cells: 121760
  covered_cells: 105552
  coverage: 0.8669
  min_distance: 0.6667
  mean_distance: 0.9464
  uncovered: {no candidate visible: 16208}
  uncovered_examples:
    no candidate visible:
    - [1.825, 1.525]
    - [1.825, 1.475]
    - [1.775, 1.525]
    - [1.825, 1.575]
    - [1.825, 1.425]
  failed_candidates: []
  unseen_candidates: []
  rooms:
    '368': [F, F2]
  not_floor: {closer than the robot's radius to a wall or an unmapped region: 14132}
  unfit_candidates: {}
