# Atrium Hall: where a trigger marker could go, for `kidnap_recovery mark` (format:
# docs/marking.md). Metres, radians, map frame (REP 103); yaw is the direction the marker faces.
# Map: map.yaml (world.yaml).
#
#   kidnap_recovery mark --map config/atrium_hall/map.yaml \
#       --candidates config/atrium_hall/candidates.yaml --fov 2,10 --angle 60 --threshold 0.6 \
#       --start 4,6 -o marked.yaml --plot marking.png
#
# The library's eight places stand where the simulated world has them, with the objects it hangs
# around them; the others are bare walls the planner may choose: the east corridor's end, the
# atrium's sides the places leave bare (the places' mirror images), the pillars' faces (a 0.8 m
# face holds the trigger alone) and room 201's south-east corner. Objects without a picture are
# the planner's proposals.
name: atrium_hall
triggers:
  trigger: {image: images/trigger.png, width: 0.3, height: 0.6}
room_marker: {image: images/room_marker.png, width: 0.3, height: 0.3}
fiducials:
  fiducial_1: {width: 0.3, height: 0.3}
  fiducial_2: {width: 0.3, height: 0.3}
  fiducial_3: {width: 0.3, height: 0.3}
  fiducial_4: {width: 0.3, height: 0.3}
objects:
  astronaut: {image: images/astronaut.jpg, width: 0.6, height: 0.6}
  coffee: {image: images/coffee.jpg, width: 0.75, height: 0.5}
  chelsea: {image: images/chelsea.jpg, width: 0.75, height: 0.5}
  coins: {image: images/coins.jpg, width: 0.5, height: 0.4}
  cameraman: {image: images/cameraman.jpg, width: 0.6, height: 0.6}
  immunohistochemistry: {image: images/immunohistochemistry.jpg, width: 0.5, height: 0.5}
  page: {image: images/page.jpg, width: 0.6, height: 0.3}
  moon: {image: images/moon.jpg, width: 0.6, height: 0.6}
  retina: {image: images/retina.jpg, width: 0.5, height: 0.5}
  exit_sign: {width: 0.4, height: 0.2}
  notice_board: {width: 0.9, height: 0.6}
  bench: {width: 1.5, height: 0.5}
  plant: {width: 0.6, height: 1.2}
candidates:
  south_wall_west: {kind: hallway, marker: {x: 4.0, y: 0.0, z: 1.2, yaw: 1.57079633}, objects: [astronaut, coins]}
  north_wall_east: {kind: hallway, marker: {x: 16.0, y: 20.0, z: 1.2, yaw: -1.57079633}, objects: [astronaut, coffee, moon]}
  west_corridor_end: {kind: hallway, marker: {x: -8.0, y: 10.0, z: 1.2, yaw: 0.0}, objects: [coffee, chelsea]}
  south_corridor_end: {kind: hallway, marker: {x: 10.0, y: -8.0, z: 1.2, yaw: 1.57079633}, objects: [coffee, coins]}
  north_corridor_end: {kind: hallway, marker: {x: 10.0, y: 28.0, z: 1.2, yaw: -1.57079633}, objects: [cameraman, chelsea]}
  east_wall_south: {kind: hallway, marker: {x: 20.0, y: 4.0, z: 1.2, yaw: 3.14159265}, objects: [chelsea, retina, coins]}
  west_wall_north: {kind: hallway, marker: {x: 0.0, y: 16.0, z: 1.2, yaw: 0.0}, objects: [chelsea, astronaut]}
  room_201: {kind: room, room: '201', fov: [1.0, 10.0], marker: {x: 25.0, y: 17.5, z: 1.2, yaw: -1.57079633}, second_marker: {x: 22.0, y: 14.5, z: 1.2, yaw: 0.0}, objects: [cameraman, immunohistochemistry, page]}
  east_corridor_end: {kind: hallway, marker: {x: 28.0, y: 10.0, z: 1.2, yaw: 3.14159265}, objects: []}
  south_wall_east: {kind: hallway, marker: {x: 16.0, y: 0.0, z: 1.2, yaw: 1.57079633}, objects: [exit_sign]}
  north_wall_west: {kind: hallway, marker: {x: 4.0, y: 20.0, z: 1.2, yaw: -1.57079633}, objects: [bench]}
  east_wall_north: {kind: hallway, marker: {x: 20.0, y: 16.0, z: 1.2, yaw: 3.14159265}, objects: [plant]}
  west_wall_south: {kind: hallway, marker: {x: 0.0, y: 4.0, z: 1.2, yaw: 0.0}, objects: [notice_board]}
  pillar_sw_west: {kind: hallway, marker: {x: 5.6, y: 6.0, z: 1.2, yaw: 3.14159265}, objects: []}
  pillar_ne_east: {kind: hallway, marker: {x: 14.4, y: 14.0, z: 1.2, yaw: 0.0}, objects: []}
  room_201_east: {kind: room, room: '201', fov: [1.0, 10.0], marker: {x: 28.0, y: 14.5, z: 1.2, yaw: 3.14159265}, second_marker: {x: 22.0, y: 14.5, z: 1.2, yaw: 0.0}, objects: [plant]}
