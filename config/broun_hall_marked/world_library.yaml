name: broun_hall_west_wing_3f
triggers:
  trigger: {width: 0.3, height: 0.6, image: ../broun_hall/images/trigger.png}
objects:
  fiducial_1: {width: 0.3, height: 0.3, image: ../broun_hall/images/fiducial_1.png}
  poster_3: {width: 0.6, height: 0.85, image: images/poster_3.png}
  bench: {width: 1.5, height: 0.5, image: images/bench.png}
  recycling_bin: {width: 0.5, height: 0.9, image: images/recycling_bin.png}
  fiducial_2: {width: 0.3, height: 0.3, image: images/fiducial_2.png}
  water_fountain: {width: 0.5, height: 1.0, image: images/water_fountain.png}
  clock: {width: 0.3, height: 0.3, image: images/clock.png}
  door: {width: 0.9, height: 2.0, image: ../broun_hall/images/door.png}
  notice_board: {width: 0.9, height: 0.6, image: images/notice_board.png}
  fire_extinguisher: {width: 0.35, height: 0.7, image: ../broun_hall/images/fire_extinguisher.png}
  first_aid_kit: {width: 0.4, height: 0.3, image: images/first_aid_kit.png}
  map_board: {width: 0.5, height: 0.6, image: images/map_board.png}
  calendar: {width: 0.5, height: 0.6, image: images/calendar.png}
  wet_floor_sign: {width: 0.3, height: 0.6, image: images/wet_floor_sign.png}
  painting: {width: 0.6, height: 0.5, image: images/painting.png}
  poster_2: {width: 0.6, height: 0.85, image: ../broun_hall/images/poster_2.png}
  poster_1: {width: 0.6, height: 0.85, image: ../broun_hall/images/poster_1.png}
  desk: {width: 1.2, height: 0.75, image: images/desk.png}
  bookshelf: {width: 0.9, height: 1.8, image: images/bookshelf.png}
  road_block: {width: 0.6, height: 0.8, image: ../broun_hall/images/road_block.png}
  chair_2: {width: 0.5, height: 0.9, image: ../broun_hall/images/chair_2.png}
  turtlebot: {width: 0.4, height: 0.45, image: ../broun_hall/images/turtlebot.png}
places:
  A:
    trigger: trigger
    kind: hallway
    marker: {x: 0.0625, y: 1.5, yaw: -0.0, z: 0.8}
    objects: [fiducial_1, poster_3]
  L2:
    trigger: trigger
    kind: hallway
    marker: {x: 4.5, y: 2.9375, yaw: -1.570796, z: 0.8}
    objects: [bench, recycling_bin]
  G:
    trigger: trigger
    kind: hallway
    marker: {x: 1.5006, y: 0.1041, yaw: 1.564931, z: 0.8}
    objects: [poster_3, fiducial_2]
  L1:
    trigger: trigger
    kind: hallway
    marker: {x: 2.9541, y: 4.4998, yaw: -3.136216, z: 0.8}
    objects: [water_fountain, clock]
  C:
    trigger: trigger
    kind: hallway
    marker: {x: 1.5006, y: 19.8959, yaw: -1.564931, z: 0.8}
    objects: [door]
  K:
    trigger: trigger
    kind: hallway
    marker: {x: 15.0, y: 0.0625, yaw: 1.570796, z: 0.8}
    objects: [notice_board, fire_extinguisher]
  M1:
    trigger: trigger
    kind: hallway
    marker: {x: 12.5006, y: 2.9502, yaw: -1.559169, z: 0.8}
    objects: [first_aid_kit, map_board]
  M2:
    trigger: trigger
    kind: hallway
    marker: {x: 17.5, y: 2.9375, yaw: -1.570796, z: 0.8}
    objects: [calendar, wet_floor_sign]
  L5:
    trigger: trigger
    kind: hallway
    marker: {x: 2.9375, y: 15.5, yaw: -3.141593, z: 0.8}
    objects: [bench, painting]
  B:
    trigger: trigger
    kind: hallway
    marker: {x: 29.9375, y: 1.5, yaw: -3.141593, z: 0.8}
    objects: [poster_3, fire_extinguisher, door]
  I:
    trigger: trigger
    kind: hallway
    marker: {x: 0.0625, y: 18.5, yaw: -0.0, z: 0.8}
    objects: [calendar, notice_board]
  L6:
    trigger: trigger
    kind: hallway
    marker: {x: 4.4997, y: 17.0482, yaw: 1.577646, z: 0.8}
    objects: [first_aid_kit, wet_floor_sign]
  E:
    trigger: trigger
    kind: hallway
    marker: {x: 15.0, y: 19.9375, yaw: -1.570796, z: 0.8}
    objects: [poster_3, poster_2]
  L4:
    trigger: trigger
    kind: hallway
    marker: {x: 25.5003, y: 2.9518, yaw: -1.563947, z: 0.8}
    objects: [water_fountain, painting]
  H:
    trigger: trigger
    kind: hallway
    marker: {x: 28.4994, y: 0.1041, yaw: 1.576661, z: 0.8}
    objects: [painting, notice_board]
  L3:
    trigger: trigger
    kind: hallway
    marker: {x: 27.0625, y: 4.5, yaw: -0.0, z: 0.8}
    objects: [clock, first_aid_kit]
  M3:
    trigger: trigger
    kind: hallway
    marker: {x: 12.5, y: 17.0625, yaw: 1.570796, z: 0.8}
    objects: [clock, painting]
  M4:
    trigger: trigger
    kind: hallway
    marker: {x: 17.4994, y: 17.0498, yaw: 1.582424, z: 0.8}
    objects: [calendar, map_board]
  D:
    trigger: trigger
    kind: hallway
    marker: {x: 28.4994, y: 19.8959, yaw: -1.576661, z: 0.8}
    objects: [poster_1, water_fountain]
  J:
    trigger: trigger
    kind: hallway
    marker: {x: 29.9375, y: 18.5, yaw: -3.141593, z: 0.8}
    objects: [poster_3, calendar]
  F2:
    trigger: trigger
    kind: room
    marker: {x: 24.0007, y: 9.0851, yaw: 1.562828, z: 0.8}
    objects: [desk, bookshelf]
    second_marker: {x: 20.5625, y: 12.0, yaw: -0.0, z: 0.8}
  F:
    trigger: trigger
    kind: room
    marker: {x: 24.0007, y: 14.9149, yaw: -1.562828, z: 0.8}
    objects: [door, road_block, chair_2, turtlebot]
    second_marker: {x: 20.5625, y: 12.0, yaw: -0.0, z: 0.8}
  L7:
    trigger: trigger
    kind: hallway
    marker: {x: 27.0375, y: 15.5, yaw: -0.0, z: 0.8}
    objects: [recycling_bin, wet_floor_sign]
  L8:
    trigger: trigger
    kind: hallway
    marker: {x: 25.5, y: 17.0625, yaw: 1.570796, z: 0.8}
    objects: [map_board, clock]
room_marker: {width: 0.3, height: 0.3, image: ../broun_hall/images/room_marker.png}
marking:
  fov: [1.8, 14.0]
  angle_deg: 60.0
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
    covers: 14483
  - id: L2
    kind: hallway
    objects: [bench, recycling_bin]
    fiducials_added: []
    at: [1.775, 1.375]
    min_distance: 1.0
    total_distance: 1.0
    covers: 4087
  - id: G
    kind: hallway
    objects: [poster_3, fiducial_2]
    fiducials_added: [fiducial_2]
    at: [1.725, 1.825]
    min_distance: 0.6667
    total_distance: 1.6667
    covers: 14480
  - id: L1
    kind: hallway
    objects: [water_fountain, clock]
    fiducials_added: []
    at: [1.275, 1.525]
    min_distance: 1.0
    total_distance: 3.0
    covers: 4087
  - id: C
    kind: hallway
    objects: [door]
    fiducials_added: []
    at: [3.025, 7.775]
    min_distance: 1.0
    total_distance: 4.0
    covers: 14475
  - id: K
    kind: hallway
    objects: [notice_board, fire_extinguisher]
    fiducials_added: []
    at: [10.775, 2.975]
    min_distance: 1.0
    total_distance: 5.0
    covers: 15990
  - id: M1
    kind: hallway
    objects: [first_aid_kit, map_board]
    fiducials_added: []
    at: [11.775, -0.025]
    min_distance: 1.0
    total_distance: 6.0
    covers: 4172
  - id: M2
    kind: hallway
    objects: [calendar, wet_floor_sign]
    fiducials_added: []
    at: [15.075, 1.525]
    min_distance: 1.0
    total_distance: 7.0
    covers: 4172
  - id: L5
    kind: hallway
    objects: [bench, painting]
    fiducials_added: []
    at: [-0.025, 14.125]
    min_distance: 0.6667
    total_distance: 7.6667
    covers: 4087
  - id: B
    kind: hallway
    objects: [poster_3, fire_extinguisher, door]
    fiducials_added: []
    at: [17.225, 1.275]
    min_distance: 0.6667
    total_distance: 7.9167
    covers: 14478
  - id: I
    kind: hallway
    objects: [calendar, notice_board]
    fiducials_added: []
    at: [2.225, 18.375]
    min_distance: 0.6667
    total_distance: 9.3333
    covers: 14483
  - id: L6
    kind: hallway
    objects: [first_aid_kit, wet_floor_sign]
    fiducials_added: []
    at: [1.775, 18.575]
    min_distance: 0.6667
    total_distance: 10.3333
    covers: 4096
  - id: E
    kind: hallway
    objects: [poster_3, poster_2]
    fiducials_added: []
    at: [13.525, 12.775]
    min_distance: 0.6667
    total_distance: 11.0833
    covers: 15980
  - id: L4
    kind: hallway
    objects: [water_fountain, painting]
    fiducials_added: []
    at: [28.225, 1.375]
    min_distance: 0.6667
    total_distance: 12.3333
    covers: 4087
  - id: H
    kind: hallway
    objects: [painting, notice_board]
    fiducials_added: []
    at: [28.275, 1.825]
    min_distance: 0.6667
    total_distance: 12.6667
    covers: 14480
  - id: L3
    kind: hallway
    objects: [clock, first_aid_kit]
    fiducials_added: []
    at: [28.725, 1.525]
    min_distance: 0.6667
    total_distance: 14.0
    covers: 4096
  - id: M3
    kind: hallway
    objects: [clock, painting]
    fiducials_added: []
    at: [11.775, 20.025]
    min_distance: 0.6667
    total_distance: 14.3333
    covers: 4182
  - id: M4
    kind: hallway
    objects: [calendar, map_board]
    fiducials_added: []
    at: [15.125, 18.375]
    min_distance: 0.6667
    total_distance: 16.0
    covers: 4182
  - id: D
    kind: hallway
    objects: [poster_1, water_fountain]
    fiducials_added: []
    at: [26.975, 7.775]
    min_distance: 0.6667
    total_distance: 17.3333
    covers: 14527
  - id: J
    kind: hallway
    objects: [poster_3, calendar]
    fiducials_added: []
    at: [17.225, 18.725]
    min_distance: 0.6667
    total_distance: 16.75
    covers: 14478
  - id: F2
    kind: room
    objects: [desk, bookshelf]
    fiducials_added: []
    at: [26.875, 11.775]
    min_distance: 1.0
    total_distance: 20.0
    covers: 10554
  - id: F
    kind: room
    objects: [door, road_block, chair_2, turtlebot]
    fiducials_added: []
    at: [26.775, 10.575]
    min_distance: 0.75
    total_distance: 20.5833
    covers: 10551
  - id: L7
    kind: hallway
    objects: [recycling_bin, wet_floor_sign]
    fiducials_added: []
    at: [30.025, 14.125]
    min_distance: 0.6667
    total_distance: 21.0
    covers: 4096
  - id: L8
    kind: hallway
    objects: [map_board, clock]
    fiducials_added: []
    at: [28.225, 18.575]
    min_distance: 0.6667
    total_distance: 21.3333
    covers: 4096
  fiducials_used: [fiducial_1, fiducial_2]
  free_cells: 121760
  covered_cells: 119360
  coverage: 0.9803
  min_distance: 0.6667
  mean_distance: 0.9432
  uncovered: {no candidate visible: 2400}
  uncovered_examples:
    no candidate visible:
    - [1.775, 1.525]
    - [1.775, 1.475]
    - [1.725, 1.525]
    - [1.775, 1.575]
    - [1.775, 1.425]
  failed_candidates: []
  unseen_candidates: []
  rooms:
    '368': [F2, F]
  not_floor: {closer than the robot's radius to a wall or an unmapped region: 14132}
  unfit_candidates: {}
