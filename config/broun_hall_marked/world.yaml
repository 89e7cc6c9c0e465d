# made by `kidnap_recovery world --map map.yaml --library library.yaml`
name: world
walls:
- points:
  - [16.4625, 2.9375]
  - [18.5875, 2.9375]
  - [18.6125, 3.1375]
  - [18.7125, 3.1875]
  - [19.2875, 3.1875]
  - [19.3875, 3.1375]
  - [19.4125, 2.9375]
  - [22.5875, 2.9375]
  - [22.6125, 3.1375]
  - [22.7125, 3.1875]
  - [23.2875, 3.1875]
  - [23.3875, 3.1375]
  - [23.4125, 2.9375]
  - [27.0625, 2.9625]
  - [27.0625, 7.5875]
  - [26.8125, 7.6625]
  - [26.8125, 8.3375]
  - [27.0625, 8.4125]
  - [27.0375, 11.6125]
  - [26.9375, 11.5875]
  - [26.9375, 9.1125]
  - [26.8375, 9.0625]
  - [20.5625, 9.1125]
  - [20.5625, 14.8875]
  - [26.8375, 14.9375]
  - [26.9375, 14.8875]
  - [26.9375, 12.4125]
  - [27.0375, 12.3875]
  - [27.0375, 17.0625]
  - [23.4125, 17.0625]
  - [23.3875, 16.8625]
  - [23.2875, 16.8125]
  - [22.7125, 16.8125]
  - [22.6125, 16.8625]
  - [22.5875, 17.0625]
  - [19.4125, 17.0625]
  - [19.3875, 16.8625]
  - [19.2875, 16.8125]
  - [18.7125, 16.8125]
  - [18.6125, 16.8625]
  - [18.5875, 17.0625]
  - [16.4375, 17.0375]
  - [16.4375, 13.4125]
  - [16.6875, 13.3375]
  - [16.6875, 12.6625]
  - [16.4375, 12.5875]
  - [16.4375, 7.4125]
  - [16.6875, 7.3375]
  - [16.6875, 6.6625]
  - [16.4375, 6.5875]
  - [16.4625, 2.9375]
- points:
  - [2.9625, 2.9375]
  - [6.5875, 2.9375]
  - [6.6125, 3.1375]
  - [6.7125, 3.1875]
  - [7.2875, 3.1875]
  - [7.3875, 3.1375]
  - [7.4125, 2.9375]
  - [10.5875, 2.9375]
  - [10.6125, 3.1375]
  - [10.7125, 3.1875]
  - [11.2875, 3.1875]
  - [11.3875, 3.1375]
  - [11.4125, 2.9375]
  - [13.5625, 2.9625]
  - [13.5625, 6.5875]
  - [13.3125, 6.6625]
  - [13.3125, 7.3375]
  - [13.5625, 7.4125]
  - [13.5625, 12.5875]
  - [13.3125, 12.6625]
  - [13.3125, 13.3375]
  - [13.5625, 13.4125]
  - [13.5375, 17.0625]
  - [11.4125, 17.0625]
  - [11.3875, 16.8625]
  - [11.2875, 16.8125]
  - [10.7125, 16.8125]
  - [10.6125, 16.8625]
  - [10.5875, 17.0625]
  - [7.4125, 17.0625]
  - [7.3875, 16.8625]
  - [7.2875, 16.8125]
  - [6.7125, 16.8125]
  - [6.6125, 16.8625]
  - [6.5875, 17.0625]
  - [2.9375, 17.0375]
  - [2.9375, 12.4125]
  - [3.1875, 12.3375]
  - [3.1875, 11.6625]
  - [2.9375, 11.5875]
  - [2.9375, 8.4125]
  - [3.1875, 8.3375]
  - [3.1875, 7.6625]
  - [2.9375, 7.5875]
  - [2.9625, 2.9375]
- points:
  - [0.0625, 0.1125]
  - [0.0625, 5.5875]
  - [-0.1875, 5.6625]
  - [-0.1875, 6.3375]
  - [0.0625, 6.4125]
  - [0.0625, 9.5875]
  - [-0.1875, 9.6625]
  - [-0.1875, 10.3375]
  - [0.0625, 10.4125]
  - [0.0625, 13.5875]
  - [-0.1875, 13.6625]
  - [-0.1875, 14.3375]
  - [0.0625, 14.4125]
  - [0.0625, 19.8875]
  - [8.5875, 19.9375]
  - [8.6125, 20.1375]
  - [8.7125, 20.1875]
  - [9.2875, 20.1875]
  - [9.3875, 20.1375]
  - [9.4125, 19.9375]
  - [11.5875, 19.9375]
  - [11.6125, 20.1375]
  - [11.7125, 20.1875]
  - [12.2875, 20.1875]
  - [12.3875, 20.1375]
  - [12.4125, 19.9375]
  - [17.5875, 19.9375]
  - [17.6125, 20.1375]
  - [17.7125, 20.1875]
  - [18.2875, 20.1875]
  - [18.3875, 20.1375]
  - [18.4125, 19.9375]
  - [20.5875, 19.9375]
  - [20.6125, 20.1375]
  - [20.7125, 20.1875]
  - [21.2875, 20.1875]
  - [21.3875, 20.1375]
  - [21.4125, 19.9375]
  - [29.9375, 19.8875]
  - [29.9375, 14.4125]
  - [30.1875, 14.3375]
  - [30.1875, 13.6625]
  - [29.9375, 13.5875]
  - [29.9375, 10.4125]
  - [30.1875, 10.3375]
  - [30.1875, 9.6625]
  - [29.9375, 9.5875]
  - [29.9375, 6.4125]
  - [30.1875, 6.3375]
  - [30.1875, 5.6625]
  - [29.9375, 5.5875]
  - [29.9375, 0.1125]
  - [21.4125, 0.0625]
  - [21.3875, -0.1375]
  - [21.2875, -0.1875]
  - [20.7125, -0.1875]
  - [20.6125, -0.1375]
  - [20.5875, 0.0625]
  - [18.4125, 0.0625]
  - [18.3875, -0.1375]
  - [18.2875, -0.1875]
  - [17.7125, -0.1875]
  - [17.6125, -0.1375]
  - [17.5875, 0.0625]
  - [12.4125, 0.0625]
  - [12.3875, -0.1375]
  - [12.2875, -0.1875]
  - [11.7125, -0.1875]
  - [11.6125, -0.1375]
  - [11.5875, 0.0625]
  - [9.4125, 0.0625]
  - [9.3875, -0.1375]
  - [9.2875, -0.1875]
  - [8.7125, -0.1875]
  - [8.6125, -0.1375]
  - [8.5875, 0.0625]
  - [0.0625, 0.1125]
rooms:
  area_1:
    seed: [23.475, 11.975]
objects:
- {id: A_trigger, label: trigger, place: A, texture: ../broun_hall/textures/trigger.png,
  x: 0.0625, y: 1.5, z: 0.8, yaw: -0.0, width: 0.3, height: 0.6}
- {id: A_fiducial_1, label: fiducial_1, place: A, texture: ../broun_hall/textures/fiducial_1.png,
  x: 0.0625, y: 1.9, z: 0.8, yaw: -0.0, width: 0.3, height: 0.3}
- {id: A_poster_3, label: poster_3, place: A, texture: textures/poster_3.png, x: 0.0625,
  y: 2.45, z: 0.8, yaw: -0.0, width: 0.6, height: 0.85, generated: true}
- {id: G_trigger, label: trigger, place: G, texture: ../broun_hall/textures/trigger.png,
  x: 1.5006, y: 0.1041, z: 0.8, yaw: 1.5649, width: 0.3, height: 0.6}
- {id: G_poster_3, label: poster_3, place: G, texture: textures/poster_3.png, x: 2.0506,
  y: 0.1008, z: 0.8, yaw: 1.5649, width: 0.6, height: 0.85, generated: true}
- {id: G_timetable, label: timetable, place: G, texture: textures/timetable.png, x: 2.7506,
  y: 0.0967, z: 0.8, yaw: 1.5649, width: 0.6, height: 0.8, generated: true}
- {id: L1_trigger, label: trigger, place: L1, texture: ../broun_hall/textures/trigger.png,
  x: 2.9613, y: 3.1698, z: 0.8, yaw: -3.1362, width: 0.3, height: 0.6}
- {id: L1_water_fountain, label: water_fountain, place: L1, texture: textures/water_fountain.png,
  x: 2.9586, y: 3.6698, z: 0.8, yaw: -3.1362, width: 0.5, height: 1.0, generated: true}
- {id: L1_clock, label: clock, place: L1, texture: textures/clock.png, x: 2.9559,
  y: 4.1698, z: 0.8, yaw: -3.1362, width: 0.3, height: 0.3, generated: true}
- {id: M1_trigger, label: trigger, place: M1, texture: ../broun_hall/textures/trigger.png,
  x: 13.3305, y: 2.9598, z: 0.8, yaw: -1.5592, width: 0.3, height: 0.6}
- {id: M1_first_aid_kit, label: first_aid_kit, place: M1, texture: textures/first_aid_kit.png,
  x: 12.8805, y: 2.9546, z: 0.8, yaw: -1.5592, width: 0.4, height: 0.3, generated: true}
- {id: M1_map_board, label: map_board, place: M1, texture: textures/map_board.png,
  x: 12.3305, y: 2.9482, z: 0.8, yaw: -1.5592, width: 0.5, height: 0.6, generated: true}
- {id: C_trigger, label: trigger, place: C, texture: ../broun_hall/textures/trigger.png,
  x: 1.5006, y: 19.8959, z: 0.8, yaw: -1.5649, width: 0.3, height: 0.6}
- {id: C_door, label: door, place: C, texture: ../broun_hall/textures/door.png, x: 2.2006,
  y: 19.9, z: 1.0, yaw: -1.5649, width: 0.9, height: 2.0}
- {id: C_whiteboard, label: whiteboard, place: C, texture: textures/whiteboard.png,
  x: 3.2006, y: 19.9059, z: 0.8, yaw: -1.5649, width: 0.9, height: 0.6, generated: true}
- {id: K_trigger, label: trigger, place: K, texture: ../broun_hall/textures/trigger.png,
  x: 15.0, y: 0.0625, z: 0.8, yaw: 1.5708, width: 0.3, height: 0.6}
- {id: K_notice_board, label: notice_board, place: K, texture: textures/notice_board.png,
  x: 15.7, y: 0.0625, z: 0.8, yaw: 1.5708, width: 0.9, height: 0.6, generated: true}
- {id: K_fire_extinguisher, label: fire_extinguisher, place: K, texture: ../broun_hall/textures/fire_extinguisher.png,
  x: 14.575, y: 0.0625, z: 0.8, yaw: 1.5708, width: 0.35, height: 0.7}
- {id: M2_trigger, label: trigger, place: M2, texture: ../broun_hall/textures/trigger.png,
  x: 16.68, y: 2.9375, z: 0.8, yaw: -1.5708, width: 0.3, height: 0.6}
- {id: M2_calendar, label: calendar, place: M2, texture: textures/calendar.png, x: 17.18,
  y: 2.9375, z: 0.8, yaw: -1.5708, width: 0.5, height: 0.6, generated: true}
- {id: M2_wet_floor_sign, label: wet_floor_sign, place: M2, texture: textures/wet_floor_sign.png,
  x: 17.68, y: 2.9375, z: 0.8, yaw: -1.5708, width: 0.3, height: 0.6, generated: true}
- {id: I_trigger, label: trigger, place: I, texture: ../broun_hall/textures/trigger.png,
  x: 0.0625, y: 18.5, z: 0.8, yaw: -0.0, width: 0.3, height: 0.6}
- {id: I_calendar, label: calendar, place: I, texture: textures/calendar.png, x: 0.0625,
  y: 18.0, z: 0.8, yaw: -0.0, width: 0.5, height: 0.6, generated: true}
- {id: I_notice_board, label: notice_board, place: I, texture: textures/notice_board.png,
  x: 0.0625, y: 17.2, z: 0.8, yaw: -0.0, width: 0.9, height: 0.6, generated: true}
- {id: L5_trigger, label: trigger, place: L5, texture: ../broun_hall/textures/trigger.png,
  x: 2.9375, y: 16.83, z: 0.8, yaw: -3.1416, width: 0.3, height: 0.6}
- {id: L5_bench, label: bench, place: L5, texture: textures/bench.png, x: 2.9375,
  y: 15.83, z: 0.8, yaw: -3.1416, width: 1.5, height: 0.5, generated: true}
- {id: L5_painting, label: painting, place: L5, texture: textures/painting.png, x: 2.9375,
  y: 14.68, z: 0.8, yaw: -3.1416, width: 0.6, height: 0.5, generated: true}
- {id: N2_trigger, label: trigger, place: N2, texture: ../broun_hall/textures/trigger.png,
  x: 21.75, y: 2.9375, z: 0.8, yaw: -1.5708, width: 0.3, height: 0.6}
- {id: N2_desk, label: desk, place: N2, texture: textures/desk.png, x: 20.9, y: 2.9375,
  z: 0.8, yaw: -1.5708, width: 1.2, height: 0.75, generated: true}
- {id: N2_road_block, label: road_block, place: N2, texture: ../broun_hall/textures/road_block.png,
  x: 19.9, y: 2.9375, z: 0.8, yaw: -1.5708, width: 0.6, height: 0.8}
- {id: L6_trigger, label: trigger, place: L6, texture: ../broun_hall/textures/trigger.png,
  x: 3.1697, y: 17.0391, z: 0.8, yaw: 1.5776, width: 0.3, height: 0.6}
- {id: L6_first_aid_kit, label: first_aid_kit, place: L6, texture: textures/first_aid_kit.png,
  x: 3.6197, y: 17.0422, z: 0.8, yaw: 1.5776, width: 0.4, height: 0.3, generated: true}
- {id: L6_wet_floor_sign, label: wet_floor_sign, place: L6, texture: textures/wet_floor_sign.png,
  x: 4.0697, y: 17.0453, z: 0.8, yaw: 1.5776, width: 0.3, height: 0.6, generated: true}
- {id: B_trigger, label: trigger, place: B, texture: ../broun_hall/textures/trigger.png,
  x: 29.9375, y: 1.5, z: 0.8, yaw: -3.1416, width: 0.3, height: 0.6}
- {id: B_poster_3, label: poster_3, place: B, texture: textures/poster_3.png, x: 29.9375,
  y: 2.05, z: 0.8, yaw: -3.1416, width: 0.6, height: 0.85, generated: true}
- {id: B_fire_extinguisher, label: fire_extinguisher, place: B, texture: ../broun_hall/textures/fire_extinguisher.png,
  x: 29.9375, y: 2.625, z: 0.8, yaw: -3.1416, width: 0.35, height: 0.7}
- {id: B_door, label: door, place: B, texture: ../broun_hall/textures/door.png, x: 29.9375,
  y: 3.35, z: 1.0, yaw: -3.1416, width: 0.9, height: 2.0}
- {id: N1_trigger, label: trigger, place: N1, texture: ../broun_hall/textures/trigger.png,
  x: 21.7496, y: 0.0645, z: 0.8, yaw: 1.5767, width: 0.3, height: 0.6}
- {id: N1_timetable, label: timetable, place: N1, texture: textures/timetable.png,
  x: 22.2996, y: 0.0677, z: 0.8, yaw: 1.5767, width: 0.6, height: 0.8, generated: true}
- {id: N1_whiteboard, label: whiteboard, place: N1, texture: textures/whiteboard.png,
  x: 23.1496, y: 0.0727, z: 0.8, yaw: 1.5767, width: 0.9, height: 0.6, generated: true}
- {id: E_trigger, label: trigger, place: E, texture: ../broun_hall/textures/trigger.png,
  x: 15.0, y: 19.9375, z: 0.8, yaw: -1.5708, width: 0.3, height: 0.6}
- {id: E_poster_3, label: poster_3, place: E, texture: textures/poster_3.png, x: 15.55,
  y: 19.9375, z: 0.8, yaw: -1.5708, width: 0.6, height: 0.85, generated: true}
- {id: E_poster_2, label: poster_2, place: E, texture: ../broun_hall/textures/poster_2.png,
  x: 14.45, y: 19.9375, z: 0.8, yaw: -1.5708, width: 0.6, height: 0.85}
- {id: H_trigger, label: trigger, place: H, texture: ../broun_hall/textures/trigger.png,
  x: 28.4994, y: 0.1041, z: 0.8, yaw: 1.5767, width: 0.3, height: 0.6}
- {id: H_painting, label: painting, place: H, texture: textures/painting.png, x: 27.9494,
  y: 0.1008, z: 0.8, yaw: 1.5767, width: 0.6, height: 0.5, generated: true}
- {id: H_notice_board, label: notice_board, place: H, texture: textures/notice_board.png,
  x: 27.0994, y: 0.0959, z: 0.8, yaw: 1.5767, width: 0.9, height: 0.6, generated: true}
- {id: L4_trigger, label: trigger, place: L4, texture: ../broun_hall/textures/trigger.png,
  x: 26.8303, y: 2.9609, z: 0.8, yaw: -1.5639, width: 0.3, height: 0.6}
- {id: L4_water_fountain, label: water_fountain, place: L4, texture: textures/water_fountain.png,
  x: 26.3303, y: 2.9575, z: 0.8, yaw: -1.5639, width: 0.5, height: 1.0, generated: true}
- {id: L4_painting, label: painting, place: L4, texture: textures/painting.png, x: 25.6803,
  y: 2.953, z: 0.8, yaw: -1.5639, width: 0.6, height: 0.5, generated: true}
- {id: L3_trigger, label: trigger, place: L3, texture: ../broun_hall/textures/trigger.png,
  x: 27.0625, y: 3.17, z: 0.8, yaw: -0.0, width: 0.3, height: 0.6}
- {id: L3_clock, label: clock, place: L3, texture: textures/clock.png, x: 27.0625,
  y: 3.57, z: 0.8, yaw: -0.0, width: 0.3, height: 0.3, generated: true}
- {id: L3_first_aid_kit, label: first_aid_kit, place: L3, texture: textures/first_aid_kit.png,
  x: 27.0625, y: 4.02, z: 0.8, yaw: -0.0, width: 0.4, height: 0.3, generated: true}
- {id: M3_trigger, label: trigger, place: M3, texture: ../broun_hall/textures/trigger.png,
  x: 13.33, y: 17.0625, z: 0.8, yaw: 1.5708, width: 0.3, height: 0.6}
- {id: M3_clock, label: clock, place: M3, texture: textures/clock.png, x: 12.93, y: 17.0625,
  z: 0.8, yaw: 1.5708, width: 0.3, height: 0.3, generated: true}
- {id: M3_painting, label: painting, place: M3, texture: textures/painting.png, x: 12.38,
  y: 17.0625, z: 0.8, yaw: 1.5708, width: 0.6, height: 0.5, generated: true}
- {id: D_trigger, label: trigger, place: D, texture: ../broun_hall/textures/trigger.png,
  x: 28.4994, y: 19.8959, z: 0.8, yaw: -1.5767, width: 0.3, height: 0.6}
- {id: D_poster_1, label: poster_1, place: D, texture: ../broun_hall/textures/poster_1.png,
  x: 27.9494, y: 19.8992, z: 0.8, yaw: -1.5767, width: 0.6, height: 0.85}
- {id: D_water_fountain, label: water_fountain, place: D, texture: textures/water_fountain.png,
  x: 27.2994, y: 19.903, z: 0.8, yaw: -1.5767, width: 0.5, height: 1.0, generated: true}
- {id: M4_trigger, label: trigger, place: M4, texture: ../broun_hall/textures/trigger.png,
  x: 16.6795, y: 17.0403, z: 0.8, yaw: 1.5824, width: 0.3, height: 0.6}
- {id: M4_calendar, label: calendar, place: M4, texture: textures/calendar.png, x: 17.1795,
  y: 17.0461, z: 0.8, yaw: 1.5824, width: 0.5, height: 0.6, generated: true}
- {id: M4_map_board, label: map_board, place: M4, texture: textures/map_board.png,
  x: 17.7795, y: 17.0531, z: 0.8, yaw: 1.5824, width: 0.5, height: 0.6, generated: true}
- {id: J_trigger, label: trigger, place: J, texture: ../broun_hall/textures/trigger.png,
  x: 29.9375, y: 18.5, z: 0.8, yaw: -3.1416, width: 0.3, height: 0.6}
- {id: J_poster_3, label: poster_3, place: J, texture: textures/poster_3.png, x: 29.9375,
  y: 17.95, z: 0.8, yaw: -3.1416, width: 0.6, height: 0.85, generated: true}
- {id: J_calendar, label: calendar, place: J, texture: textures/calendar.png, x: 29.9375,
  y: 17.3, z: 0.8, yaw: -3.1416, width: 0.5, height: 0.6, generated: true}
- {id: F_trigger, label: trigger, place: F, texture: ../broun_hall/textures/trigger.png,
  x: 24.0007, y: 14.9149, z: 0.8, yaw: -1.5628, width: 0.3, height: 0.6}
- {id: F_room_marker, label: room_marker, place: F, texture: ../broun_hall/textures/room_marker.png,
  x: 20.5625, y: 12.0, z: 0.8, yaw: -0.0, width: 0.3, height: 0.3}
- {id: F_door, label: door, place: F, texture: ../broun_hall/textures/door.png, x: 23.3007,
  y: 14.9093, z: 1.0, yaw: -1.5628, width: 0.9, height: 2.0}
- {id: F_road_block, label: road_block, place: F, texture: ../broun_hall/textures/road_block.png,
  x: 24.5507, y: 14.9193, z: 0.8, yaw: -1.5628, width: 0.6, height: 0.8}
- {id: F_chair_2, label: chair_2, place: F, texture: ../broun_hall/textures/chair_2.png,
  x: 22.5007, y: 14.9029, z: 0.8, yaw: -1.5628, width: 0.5, height: 0.9}
- {id: F_turtlebot, label: turtlebot, place: F, texture: ../broun_hall/textures/turtlebot.png,
  x: 25.1506, y: 14.9241, z: 0.8, yaw: -1.5628, width: 0.4, height: 0.45}
- {id: F2_trigger, label: trigger, place: F2, texture: ../broun_hall/textures/trigger.png,
  x: 24.0007, y: 9.0851, z: 0.8, yaw: 1.5628, width: 0.3, height: 0.6}
- {id: F2_room_marker, label: room_marker, place: F2, texture: ../broun_hall/textures/room_marker.png,
  x: 20.5625, y: 12.0, z: 0.8, yaw: -0.0, width: 0.3, height: 0.3}
- {id: F2_desk, label: desk, place: F2, texture: textures/desk.png, x: 23.1507, y: 9.0919,
  z: 0.8, yaw: 1.5628, width: 1.2, height: 0.75, generated: true}
- {id: F2_bookshelf, label: bookshelf, place: F2, texture: textures/bookshelf.png,
  x: 24.7007, y: 9.0795, z: 0.9, yaw: 1.5628, width: 0.9, height: 1.8, generated: true}
- {id: L7_trigger, label: trigger, place: L7, texture: ../broun_hall/textures/trigger.png,
  x: 27.0375, y: 16.83, z: 0.8, yaw: -0.0, width: 0.3, height: 0.6}
- {id: L7_recycling_bin, label: recycling_bin, place: L7, texture: textures/recycling_bin.png,
  x: 27.0375, y: 16.33, z: 0.8, yaw: -0.0, width: 0.5, height: 0.9, generated: true}
- {id: L7_wet_floor_sign, label: wet_floor_sign, place: L7, texture: textures/wet_floor_sign.png,
  x: 27.0375, y: 15.83, z: 0.8, yaw: -0.0, width: 0.3, height: 0.6, generated: true}
- {id: L8_trigger, label: trigger, place: L8, texture: ../broun_hall/textures/trigger.png,
  x: 26.83, y: 17.0625, z: 0.8, yaw: 1.5708, width: 0.3, height: 0.6}
- {id: L8_map_board, label: map_board, place: L8, texture: textures/map_board.png,
  x: 26.33, y: 17.0625, z: 0.8, yaw: 1.5708, width: 0.5, height: 0.6, generated: true}
- {id: L8_clock, label: clock, place: L8, texture: textures/clock.png, x: 25.83, y: 17.0625,
  z: 0.8, yaw: 1.5708, width: 0.3, height: 0.3, generated: true}
robot:
  start: {x: 23.475, y: 11.975, yaw: 0.0}
