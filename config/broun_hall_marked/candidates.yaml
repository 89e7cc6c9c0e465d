# Broun Hall marked by the planner (issue 16): the candidates `kidnap_recovery mark` chooses
# from, for config/broun_hall_marked/ (made by tools/make_broun_hall_marked.sh; docs/marking.md
# "A building the planner marked"). Metres, radians, map frame (REP 103); yaw is the direction
# the marker faces. The map is config/broun_hall's.
#
# The sites are config/broun_hall/candidates.yaml's (two at every corner, the cross hallway's
# ends, the office blocks' walls, two in room 368); what differs, and why:
#   - the markers hang at z 0.8 m, not 1.2: the camera (0.45 m up, pitch 0, 40.4 deg vertical
#     field of view) has a 1.2 m trigger's top edge (1.5 m) in the picture only from 2.85 m
#     away, a 0.8 m one's (1.1 m) from 1.77 m; so the near limit is 1.8 m and the corners'
#     own markers are read from most of the corner;
#   - M1-M3 carry objects that fit beside a trigger on the office blocks' 2.1 m walls;
#   - no object narrower than 0.3 m: the fire alarm (0.2 m), exit sign (0.2 m high), light
#     switch and thermostat are 14-20 px across at 10 m, too few for SIFT, and a place told
#     from another only by such an object ties with it in the vote -- posters, a calendar, a
#     painting and a map board instead; K carries objects (a bare place is told by none);
#   - H and D carry objects of their own: with B's and C's they needed two fiducials, which
#     `world` hangs on the side with more wall, round the corner out of their hallway's sight,
#     and from there H looked like B in the vote;
#   - the L and M markers hang 0.2 m from the office blocks' corners (the trigger's half width
#     and the wall's end margin), not 1.5 m: planned within the trigger detector's 50 deg
#     (`mark`'s default angle), only from there do they see into the corners and the
#     T-junctions, where the corners' own markers are nearer than 1.8 m;
#   - C and G carry an object of their own (whiteboard, timetable): C's door alone was B's and
#     F's too, so with B's other objects out of view the vote could name neither; G needed a
#     second fiducial, whose generated picture shares fiducial_1's caption, and G was taken for A.
#   - N1 and N2 in the south hallway's middle: B's objects hang north of its marker, round the
#     east block's corner from there, and the planner counts a place only where every object of
#     it is in view (docs/marking.md); with the trigger alone in view the vote named nothing.
#     A third on N1's wall 3 m west of it (N3) was published for N1 (3 of 200 kidnaps): N1's
#     trigger was detected, N3's objects beside it won the vote, and the pose from N1's trigger
#     taken for N3's hung N3's pictures on their wall, 3 m along it, where no check can tell.
name: broun_hall_west_wing_3f
triggers:
  trigger: {image: ../broun_hall/images/trigger.png, width: 0.30, height: 0.60}
room_marker: {image: ../broun_hall/images/room_marker.png, width: 0.30, height: 0.30}
fiducials:  # new ones are taken in this order
  fiducial_1: {image: ../broun_hall/images/fiducial_1.png, width: 0.30, height: 0.30}
  fiducial_2: {width: 0.30, height: 0.30}
  fiducial_3: {width: 0.30, height: 0.30}
  fiducial_4: {width: 0.30, height: 0.30}
  fiducial_5: {width: 0.30, height: 0.30}
  fiducial_6: {width: 0.30, height: 0.30}
objects:
  poster_3: {width: 0.60, height: 0.85}
  fire_extinguisher: {image: ../broun_hall/images/fire_extinguisher.png, width: 0.35, height: 0.70}
  door: {image: ../broun_hall/images/door.png, width: 0.90, height: 2.00}
  poster_1: {image: ../broun_hall/images/poster_1.png, width: 0.60, height: 0.85}
  poster_2: {image: ../broun_hall/images/poster_2.png, width: 0.60, height: 0.85}
  road_block: {image: ../broun_hall/images/road_block.png, width: 0.60, height: 0.80}
  chair_2: {image: ../broun_hall/images/chair_2.png, width: 0.50, height: 0.90}
  turtlebot: {image: ../broun_hall/images/turtlebot.png, width: 0.40, height: 0.45}
  calendar: {width: 0.50, height: 0.60}
  notice_board: {width: 0.90, height: 0.60}
  water_fountain: {width: 0.50, height: 1.00}
  recycling_bin: {width: 0.50, height: 0.90}
  bench: {width: 1.50, height: 0.50}
  clock: {width: 0.30, height: 0.30}
  first_aid_kit: {width: 0.40, height: 0.30}
  map_board: {width: 0.50, height: 0.60}
  wet_floor_sign: {width: 0.30, height: 0.60}
  painting: {width: 0.60, height: 0.50}
  bookshelf: {width: 0.90, height: 1.80}
  desk: {width: 1.20, height: 0.75}
  whiteboard: {width: 0.90, height: 0.60}
  timetable: {width: 0.60, height: 0.80}
candidates:
  # the corners: south-west (the flood starts here, §4.1), south-east, north-west, north-east
  A: {kind: hallway, marker: {x: 0.0, y: 1.5, z: 0.8, yaw: 0.0}, objects: [fiducial_1, poster_3]}
  G: {kind: hallway, marker: {x: 1.5, y: 0.0, z: 0.8, yaw: 1.57079633}, objects: [poster_3, timetable]}
  B: {kind: hallway, marker: {x: 30.0, y: 1.5, z: 0.8, yaw: 3.14159265},
      objects: [poster_3, fire_extinguisher, door]}
  H: {kind: hallway, marker: {x: 28.5, y: 0.0, z: 0.8, yaw: 1.57079633}, objects: [painting, notice_board]}
  C: {kind: hallway, marker: {x: 1.5, y: 20.0, z: 0.8, yaw: -1.57079633}, objects: [door, whiteboard]}
  I: {kind: hallway, marker: {x: 0.0, y: 18.5, z: 0.8, yaw: 0.0}, objects: [calendar, notice_board]}
  D: {kind: hallway, marker: {x: 28.5, y: 20.0, z: 0.8, yaw: -1.57079633}, objects: [poster_1, water_fountain]}
  J: {kind: hallway, marker: {x: 30.0, y: 18.5, z: 0.8, yaw: 3.14159265}, objects: [poster_3, calendar]}
  # the cross hallway's ends
  E: {kind: hallway, marker: {x: 15.0, y: 20.0, z: 0.8, yaw: -1.57079633}, objects: [poster_3, poster_2]}
  K: {kind: hallway, marker: {x: 15.0, y: 0.0, z: 0.8, yaw: 1.57079633}, objects: [notice_board, fire_extinguisher]}
  # the office blocks' walls by the corners, looking across the hallway
  L1: {kind: hallway, marker: {x: 3.0, y: 3.17, z: 0.8, yaw: 3.14159265}, objects: [water_fountain, clock]}
  L2: {kind: hallway, marker: {x: 3.17, y: 3.0, z: 0.8, yaw: -1.57079633}, objects: [bench, recycling_bin]}
  L3: {kind: hallway, marker: {x: 27.0, y: 3.17, z: 0.8, yaw: 0.0}, objects: [clock, first_aid_kit]}
  L4: {kind: hallway, marker: {x: 26.83, y: 3.0, z: 0.8, yaw: -1.57079633}, objects: [water_fountain, painting]}
  L5: {kind: hallway, marker: {x: 3.0, y: 16.83, z: 0.8, yaw: 3.14159265}, objects: [bench, painting]}
  L6: {kind: hallway, marker: {x: 3.17, y: 17.0, z: 0.8, yaw: 1.57079633}, objects: [first_aid_kit, wet_floor_sign]}
  L7: {kind: hallway, marker: {x: 27.0, y: 16.83, z: 0.8, yaw: 0.0}, objects: [recycling_bin, wet_floor_sign]}
  L8: {kind: hallway, marker: {x: 26.83, y: 17.0, z: 0.8, yaw: 1.57079633}, objects: [map_board, clock]}
  # ... and by the T-junctions
  M1: {kind: hallway, marker: {x: 13.33, y: 3.0, z: 0.8, yaw: -1.57079633}, objects: [first_aid_kit, map_board]}
  M2: {kind: hallway, marker: {x: 16.68, y: 3.0, z: 0.8, yaw: -1.57079633}, objects: [calendar, wet_floor_sign]}
  M3: {kind: hallway, marker: {x: 13.33, y: 17.0, z: 0.8, yaw: 1.57079633}, objects: [clock, painting]}
  M4: {kind: hallway, marker: {x: 16.68, y: 17.0, z: 0.8, yaw: 1.57079633}, objects: [calendar, map_board]}
  # the south hallway's middle, where B's objects are out of sight and no corner place in view
  N1: {kind: hallway, marker: {x: 21.75, y: 0.0, z: 0.8, yaw: 1.57079633}, objects: [timetable, whiteboard]}
  N2: {kind: hallway, marker: {x: 21.75, y: 3.0, z: 0.8, yaw: -1.57079633}, objects: [desk, road_block]}
  # room 368: its objects are low, so the camera reads them from 1 m (§4.1)
  F: {kind: room, room: 368, fov: [1.0, 14.0], marker: {x: 24.0, y: 15.0, z: 0.8, yaw: -1.57079633},
      second_marker: {x: 20.5, y: 12.0, z: 0.8, yaw: 0.0},
      objects: [door, road_block, chair_2, turtlebot]}
  F2: {kind: room, room: 368, fov: [1.0, 14.0], marker: {x: 24.0, y: 9.0, z: 0.8, yaw: 1.57079633},
       second_marker: {x: 20.5, y: 12.0, z: 0.8, yaw: 0.0}, objects: [desk, bookshelf]}
