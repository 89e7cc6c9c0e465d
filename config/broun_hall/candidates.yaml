# Broun Hall, 3rd floor west wing: where a trigger marker could go (thesis §4.1, Figure 18),
# for `kidnap_recovery mark` (format: docs/marking.md). Metres, radians, map frame (REP 103);
# yaw is the direction the marker faces (away from its wall). Map: map.yaml (world.yaml).
#
#   kidnap_recovery mark --map config/broun_hall/map.yaml \
#       --candidates config/broun_hall/candidates.yaml --fov 2,14 --angle 60 --threshold 0.6 \
#       --start 2.2,1.5 -o marked.yaml --plot marking.png
#
# From --start 2.2,1.5 (§4.1's position 1, by the south-west corner) A is the first place.
# A-F stand where the simulated world has them, with the objects it puts around them
# (library.yaml, Table 10); A carries fiducial 1 from the start, as in Table 7. Like Figure 18,
# every corner has two candidates, one looking along each hallway (A/G, B/H, C/I, D/J), and the
# cross hallway's ends have one each (E, and K: E's bare twin on the south wall). The camera
# loses objects nearer than 2 m, so a corner's own markers cannot be read from the corner; the
# L and M candidates on the office blocks' walls look across the hallway into the corners, the
# T-junctions and the door recesses. Objects other than Table 10's are the planner's proposals
# (no pictures yet); put them, and the markers chosen, into world.yaml to simulate the result.
name: broun_hall_west_wing_3f
triggers:
  trigger: {image: images/trigger.png, width: 0.30, height: 0.60}
room_marker: {image: images/room_marker.png, width: 0.30, height: 0.30}
fiducials:  # new ones are taken in this order
  fiducial_1: {image: images/fiducial_1.png, width: 0.30, height: 0.30}
  fiducial_2: {width: 0.30, height: 0.30}
  fiducial_3: {width: 0.30, height: 0.30}
  fiducial_4: {width: 0.30, height: 0.30}
  fiducial_5: {width: 0.30, height: 0.30}
  fiducial_6: {width: 0.30, height: 0.30}
objects:
  fire_alarm: {image: images/fire_alarm.png, width: 0.20, height: 0.30}
  fire_extinguisher: {image: images/fire_extinguisher.png, width: 0.35, height: 0.70}
  door: {image: images/door.png, width: 0.90, height: 2.00}
  poster_1: {image: images/poster_1.png, width: 0.60, height: 0.85}
  poster_2: {image: images/poster_2.png, width: 0.60, height: 0.85}
  road_block: {image: images/road_block.png, width: 0.60, height: 0.80}
  chair_2: {image: images/chair_2.png, width: 0.50, height: 0.90}
  turtlebot: {image: images/turtlebot.png, width: 0.40, height: 0.45}
  exit_sign: {width: 0.40, height: 0.20}
  notice_board: {width: 0.90, height: 0.60}
  water_fountain: {width: 0.50, height: 1.00}
  recycling_bin: {width: 0.50, height: 0.90}
  bench: {width: 1.50, height: 0.50}
  clock: {width: 0.30, height: 0.30}
  first_aid_kit: {width: 0.40, height: 0.30}
  thermostat: {width: 0.10, height: 0.15}
  wet_floor_sign: {width: 0.30, height: 0.60}
  light_switch: {width: 0.08, height: 0.12}
  bookshelf: {width: 0.90, height: 1.80}
  desk: {width: 1.20, height: 0.75}
candidates:
  # the corners: south-west (the flood starts here, §4.1), south-east, north-west, north-east
  A: {kind: hallway, marker: {x: 0.0, y: 1.5, z: 1.2, yaw: 0.0}, objects: [fiducial_1, fire_alarm],
      layout: {fiducial_1: {x: 0.0, y: 0.7, z: 1.2, yaw: 0.0},     # optional: where they hang
               fire_alarm: {x: 0.0, y: 2.3, z: 1.45, yaw: 0.0}}}  # (library.yaml's format)
  G: {kind: hallway, marker: {x: 1.5, y: 0.0, z: 1.2, yaw: 1.57079633}, objects: [fire_alarm]}
  B: {kind: hallway, marker: {x: 30.0, y: 1.5, z: 1.2, yaw: 3.14159265},
      objects: [fire_alarm, fire_extinguisher, door]}
  H: {kind: hallway, marker: {x: 28.5, y: 0.0, z: 1.2, yaw: 1.57079633}, objects: [door, fire_alarm]}
  C: {kind: hallway, marker: {x: 1.5, y: 20.0, z: 1.2, yaw: -1.57079633}, objects: [door]}
  I: {kind: hallway, marker: {x: 0.0, y: 18.5, z: 1.2, yaw: 0.0}, objects: [exit_sign, notice_board]}
  D: {kind: hallway, marker: {x: 28.5, y: 20.0, z: 1.2, yaw: -1.57079633}, objects: [door, poster_1]}
  J: {kind: hallway, marker: {x: 30.0, y: 18.5, z: 1.2, yaw: 3.14159265}, objects: [fire_alarm, exit_sign]}
  # the cross hallway's ends
  E: {kind: hallway, marker: {x: 15.0, y: 20.0, z: 1.2, yaw: -1.57079633}, objects: [fire_alarm, poster_2]}
  K: {kind: hallway, marker: {x: 15.0, y: 0.0, z: 1.2, yaw: 1.57079633}, objects: []}
  # the office blocks' walls by the corners, looking across the hallway
  L1: {kind: hallway, marker: {x: 3.0, y: 4.5, z: 1.2, yaw: 3.14159265}, objects: [water_fountain, clock]}
  L2: {kind: hallway, marker: {x: 4.5, y: 3.0, z: 1.2, yaw: -1.57079633}, objects: [bench, recycling_bin]}
  L3: {kind: hallway, marker: {x: 27.0, y: 4.5, z: 1.2, yaw: 0.0}, objects: [clock, first_aid_kit]}
  L4: {kind: hallway, marker: {x: 25.5, y: 3.0, z: 1.2, yaw: -1.57079633}, objects: [water_fountain, thermostat]}
  L5: {kind: hallway, marker: {x: 3.0, y: 15.5, z: 1.2, yaw: 3.14159265}, objects: [bench, thermostat]}
  L6: {kind: hallway, marker: {x: 4.5, y: 17.0, z: 1.2, yaw: 1.57079633}, objects: [first_aid_kit, wet_floor_sign]}
  L7: {kind: hallway, marker: {x: 27.0, y: 15.5, z: 1.2, yaw: 0.0}, objects: [recycling_bin, wet_floor_sign]}
  L8: {kind: hallway, marker: {x: 25.5, y: 17.0, z: 1.2, yaw: 1.57079633}, objects: [light_switch, clock]}
  # ... and by the T-junctions
  M1: {kind: hallway, marker: {x: 12.5, y: 3.0, z: 1.2, yaw: -1.57079633}, objects: [notice_board, light_switch]}
  M2: {kind: hallway, marker: {x: 17.5, y: 3.0, z: 1.2, yaw: -1.57079633}, objects: [exit_sign, bench]}
  M3: {kind: hallway, marker: {x: 12.5, y: 17.0, z: 1.2, yaw: 1.57079633}, objects: [notice_board, water_fountain]}
  M4: {kind: hallway, marker: {x: 17.5, y: 17.0, z: 1.2, yaw: 1.57079633}, objects: [exit_sign, thermostat]}
  # room 368: its objects are low, so the camera reads them from 1 m (§4.1)
  F: {kind: room, room: 368, fov: [1.0, 14.0], marker: {x: 24.0, y: 15.0, z: 1.2, yaw: -1.57079633},
      second_marker: {x: 20.5, y: 12.0, z: 1.2, yaw: 0.0},
      objects: [door, road_block, chair_2, turtlebot]}
  F2: {kind: room, room: 368, fov: [1.0, 14.0], marker: {x: 24.0, y: 9.0, z: 1.2, yaw: 1.57079633},
       second_marker: {x: 20.5, y: 12.0, z: 1.2, yaw: 0.0}, objects: [desk, bookshelf]}
