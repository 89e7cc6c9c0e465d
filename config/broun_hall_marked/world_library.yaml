name: broun_hall_west_wing_3f
triggers:
  trigger: {width: 0.3, height: 0.6, image: ../broun_hall/images/trigger.png}
objects:
  fiducial_1: {width: 0.3, height: 0.3, image: ../broun_hall/images/fiducial_1.png}
  poster_3: {width: 0.6, height: 0.85, image: images/poster_3.png}
  timetable: {width: 0.6, height: 0.8, image: images/timetable.png}
  water_fountain: {width: 0.5, height: 1.0, image: images/water_fountain.png}
  clock: {width: 0.3, height: 0.3, image: images/clock.png}
  first_aid_kit: {width: 0.4, height: 0.3, image: images/first_aid_kit.png}
  map_board: {width: 0.5, height: 0.6, image: images/map_board.png}
  door: {width: 0.9, height: 2.0, image: ../broun_hall/images/door.png}
  whiteboard: {width: 0.9, height: 0.6, image: images/whiteboard.png}
  notice_board: {width: 0.9, height: 0.6, image: images/notice_board.png}
  fire_extinguisher: {width: 0.35, height: 0.7, image: ../broun_hall/images/fire_extinguisher.png}
  calendar: {width: 0.5, height: 0.6, image: images/calendar.png}
  wet_floor_sign: {width: 0.3, height: 0.6, image: images/wet_floor_sign.png}
  bench: {width: 1.5, height: 0.5, image: images/bench.png}
  painting: {width: 0.6, height: 0.5, image: images/painting.png}
  desk: {width: 1.2, height: 0.75, image: images/desk.png}
  road_block: {width: 0.6, height: 0.8, image: ../broun_hall/images/road_block.png}
  poster_2: {width: 0.6, height: 0.85, image: ../broun_hall/images/poster_2.png}
  poster_1: {width: 0.6, height: 0.85, image: ../broun_hall/images/poster_1.png}
  chair_2: {width: 0.5, height: 0.9, image: ../broun_hall/images/chair_2.png}
  turtlebot: {width: 0.4, height: 0.45, image: ../broun_hall/images/turtlebot.png}
  bookshelf: {width: 0.9, height: 1.8, image: images/bookshelf.png}
  recycling_bin: {width: 0.5, height: 0.9, image: images/recycling_bin.png}
places:
  A:
    trigger: trigger
    kind: hallway
    marker: {x: 0.0625, y: 1.5, yaw: -0.0, z: 0.8}
    objects: [fiducial_1, poster_3]
    layout:
      fiducial_1: {x: 0.0625, y: 1.9, yaw: -0.0, z: 0.8}
      poster_3: {x: 0.0625, y: 2.45, yaw: -0.0, z: 0.8}
  G:
    trigger: trigger
    kind: hallway
    marker: {x: 1.5006, y: 0.1041, yaw: 1.564931, z: 0.8}
    objects: [poster_3, timetable]
    layout:
      poster_3: {x: 2.0506, y: 0.1008, yaw: 1.564931, z: 0.8}
      timetable: {x: 2.7506, y: 0.0967, yaw: 1.564931, z: 0.8}
  L1:
    trigger: trigger
    kind: hallway
    marker: {x: 2.9613, y: 3.1698, yaw: -3.136216, z: 0.8}
    objects: [water_fountain, clock]
    layout:
      water_fountain: {x: 2.9586, y: 3.6698, yaw: -3.136216, z: 0.8}
      clock: {x: 2.9559, y: 4.1698, yaw: -3.136216, z: 0.8}
  M1:
    trigger: trigger
    kind: hallway
    marker: {x: 13.3305, y: 2.9598, yaw: -1.559169, z: 0.8}
    objects: [first_aid_kit, map_board]
    layout:
      first_aid_kit: {x: 12.8805, y: 2.9546, yaw: -1.559169, z: 0.8}
      map_board: {x: 12.3305, y: 2.9482, yaw: -1.559169, z: 0.8}
  C:
    trigger: trigger
    kind: hallway
    marker: {x: 1.5006, y: 19.8959, yaw: -1.564931, z: 0.8}
    objects: [door, whiteboard]
    layout:
      door: {x: 2.2006, y: 19.9, yaw: -1.564931, z: 1.0}
      whiteboard: {x: 3.2006, y: 19.9059, yaw: -1.564931, z: 0.8}
  K:
    trigger: trigger
    kind: hallway
    marker: {x: 15.0, y: 0.0625, yaw: 1.570796, z: 0.8}
    objects: [notice_board, fire_extinguisher]
    layout:
      notice_board: {x: 15.7, y: 0.0625, yaw: 1.570796, z: 0.8}
      fire_extinguisher: {x: 14.575, y: 0.0625, yaw: 1.570796, z: 0.8}
  M2:
    trigger: trigger
    kind: hallway
    marker: {x: 16.68, y: 2.9375, yaw: -1.570796, z: 0.8}
    objects: [calendar, wet_floor_sign]
    layout:
      calendar: {x: 17.18, y: 2.9375, yaw: -1.570796, z: 0.8}
      wet_floor_sign: {x: 17.68, y: 2.9375, yaw: -1.570796, z: 0.8}
  I:
    trigger: trigger
    kind: hallway
    marker: {x: 0.0625, y: 18.5, yaw: -0.0, z: 0.8}
    objects: [calendar, notice_board]
    layout:
      calendar: {x: 0.0625, y: 18.0, yaw: -0.0, z: 0.8}
      notice_board: {x: 0.0625, y: 17.2, yaw: -0.0, z: 0.8}
  L5:
    trigger: trigger
    kind: hallway
    marker: {x: 2.9375, y: 16.83, yaw: -3.141593, z: 0.8}
    objects: [bench, painting]
    layout:
      bench: {x: 2.9375, y: 15.83, yaw: -3.141593, z: 0.8}
      painting: {x: 2.9375, y: 14.68, yaw: -3.141593, z: 0.8}
  N2:
    trigger: trigger
    kind: hallway
    marker: {x: 21.75, y: 2.9375, yaw: -1.570796, z: 0.8}
    objects: [desk, road_block]
    layout:
      desk: {x: 20.9, y: 2.9375, yaw: -1.570796, z: 0.8}
      road_block: {x: 19.9, y: 2.9375, yaw: -1.570796, z: 0.8}
  L6:
    trigger: trigger
    kind: hallway
    marker: {x: 3.1697, y: 17.0391, yaw: 1.577646, z: 0.8}
    objects: [first_aid_kit, wet_floor_sign]
    layout:
      first_aid_kit: {x: 3.6197, y: 17.0422, yaw: 1.577646, z: 0.8}
      wet_floor_sign: {x: 4.0697, y: 17.0453, yaw: 1.577646, z: 0.8}
  B:
    trigger: trigger
    kind: hallway
    marker: {x: 29.9375, y: 1.5, yaw: -3.141593, z: 0.8}
    objects: [poster_3, fire_extinguisher, door]
    layout:
      poster_3: {x: 29.9375, y: 2.05, yaw: -3.141593, z: 0.8}
      fire_extinguisher: {x: 29.9375, y: 2.625, yaw: -3.141593, z: 0.8}
      door: {x: 29.9375, y: 3.35, yaw: -3.141593, z: 1.0}
  N1:
    trigger: trigger
    kind: hallway
    marker: {x: 21.7496, y: 0.0645, yaw: 1.576661, z: 0.8}
    objects: [timetable, whiteboard]
    layout:
      timetable: {x: 22.2996, y: 0.0677, yaw: 1.576661, z: 0.8}
      whiteboard: {x: 23.1496, y: 0.0727, yaw: 1.576661, z: 0.8}
  E:
    trigger: trigger
    kind: hallway
    marker: {x: 15.0, y: 19.9375, yaw: -1.570796, z: 0.8}
    objects: [poster_3, poster_2]
    layout:
      poster_3: {x: 15.55, y: 19.9375, yaw: -1.570796, z: 0.8}
      poster_2: {x: 14.45, y: 19.9375, yaw: -1.570796, z: 0.8}
  H:
    trigger: trigger
    kind: hallway
    marker: {x: 28.4994, y: 0.1041, yaw: 1.576661, z: 0.8}
    objects: [painting, notice_board]
    layout:
      painting: {x: 27.9494, y: 0.1008, yaw: 1.576661, z: 0.8}
      notice_board: {x: 27.0994, y: 0.0959, yaw: 1.576661, z: 0.8}
  L4:
    trigger: trigger
    kind: hallway
    marker: {x: 26.8303, y: 2.9609, yaw: -1.563947, z: 0.8}
    objects: [water_fountain, painting]
    layout:
      water_fountain: {x: 26.3303, y: 2.9575, yaw: -1.563947, z: 0.8}
      painting: {x: 25.6803, y: 2.953, yaw: -1.563947, z: 0.8}
  L3:
    trigger: trigger
    kind: hallway
    marker: {x: 27.0625, y: 3.17, yaw: -0.0, z: 0.8}
    objects: [clock, first_aid_kit]
    layout:
      clock: {x: 27.0625, y: 3.57, yaw: -0.0, z: 0.8}
      first_aid_kit: {x: 27.0625, y: 4.02, yaw: -0.0, z: 0.8}
  M3:
    trigger: trigger
    kind: hallway
    marker: {x: 13.33, y: 17.0625, yaw: 1.570796, z: 0.8}
    objects: [clock, painting]
    layout:
      clock: {x: 12.93, y: 17.0625, yaw: 1.570796, z: 0.8}
      painting: {x: 12.38, y: 17.0625, yaw: 1.570796, z: 0.8}
  D:
    trigger: trigger
    kind: hallway
    marker: {x: 28.4994, y: 19.8959, yaw: -1.576661, z: 0.8}
    objects: [poster_1, water_fountain]
    layout:
      poster_1: {x: 27.9494, y: 19.8992, yaw: -1.576661, z: 0.8}
      water_fountain: {x: 27.2994, y: 19.903, yaw: -1.576661, z: 0.8}
  M4:
    trigger: trigger
    kind: hallway
    marker: {x: 16.6795, y: 17.0403, yaw: 1.582424, z: 0.8}
    objects: [calendar, map_board]
    layout:
      calendar: {x: 17.1795, y: 17.0461, yaw: 1.582424, z: 0.8}
      map_board: {x: 17.7795, y: 17.0531, yaw: 1.582424, z: 0.8}
  J:
    trigger: trigger
    kind: hallway
    marker: {x: 29.9375, y: 18.5, yaw: -3.141593, z: 0.8}
    objects: [poster_3, calendar]
    layout:
      poster_3: {x: 29.9375, y: 17.95, yaw: -3.141593, z: 0.8}
      calendar: {x: 29.9375, y: 17.3, yaw: -3.141593, z: 0.8}
  F:
    trigger: trigger
    kind: room
    marker: {x: 24.0007, y: 14.9149, yaw: -1.562828, z: 0.8}
    objects: [door, road_block, chair_2, turtlebot]
    second_marker: {x: 20.5625, y: 12.0, yaw: -0.0, z: 0.8}
    layout:
      door: {x: 23.3007, y: 14.9093, yaw: -1.562828, z: 1.0}
      road_block: {x: 24.5507, y: 14.9193, yaw: -1.562828, z: 0.8}
      chair_2: {x: 22.5007, y: 14.9029, yaw: -1.562828, z: 0.8}
      turtlebot: {x: 25.1506, y: 14.9241, yaw: -1.562828, z: 0.8}
  F2:
    trigger: trigger
    kind: room
    marker: {x: 24.0007, y: 9.0851, yaw: 1.562828, z: 0.8}
    objects: [desk, bookshelf]
    second_marker: {x: 20.5625, y: 12.0, yaw: -0.0, z: 0.8}
    layout:
      desk: {x: 23.1507, y: 9.0919, yaw: 1.562828, z: 0.8}
      bookshelf: {x: 24.7007, y: 9.0795, yaw: 1.562828, z: 0.9}
  L7:
    trigger: trigger
    kind: hallway
    marker: {x: 27.0375, y: 16.83, yaw: -0.0, z: 0.8}
    objects: [recycling_bin, wet_floor_sign]
    layout:
      recycling_bin: {x: 27.0375, y: 16.33, yaw: -0.0, z: 0.8}
      wet_floor_sign: {x: 27.0375, y: 15.83, yaw: -0.0, z: 0.8}
  L8:
    trigger: trigger
    kind: hallway
    marker: {x: 26.83, y: 17.0625, yaw: 1.570796, z: 0.8}
    objects: [map_board, clock]
    layout:
      map_board: {x: 26.33, y: 17.0625, yaw: 1.570796, z: 0.8}
      clock: {x: 25.83, y: 17.0625, yaw: 1.570796, z: 0.8}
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
