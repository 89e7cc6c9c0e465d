# Atrium Hall: an open atrium with four pillars, four corridors and room 201 (world.yaml).
# Units: metres, radians, map frame (REP 103). Object order is the voting order.
# marker: the trigger's centre on its wall; yaw: the direction the marker faces; z: height of
# its centre above the floor. layout: where each object hangs (its centre on its wall, z its height,
# yaw the direction it faces), as the marker (from world.yaml; test_layout.py checks they agree).
# The objects are prints of photographs from scikit-image's sample
# images; images/ are photos of those prints (made by tools/make_atrium_hall.py), not the prints.
# Places share objects, as the thesis's do: a place is told by its SET of objects. moon and
# retina have little texture (about 100 SIFT keypoints in their photos); each place is told
# apart by well-textured photos alone, chosen by the library quality report
# (docs/world_format.md, "Atrium Hall"), and listed in the voting order it proposes.
name: atrium_hall
triggers:
  trigger: {image: images/trigger.png, width: 0.30, height: 0.60}
room_marker: {image: images/room_marker.png, width: 0.30, height: 0.30}
objects:
  chelsea: {image: images/chelsea.jpg, width: 0.75, height: 0.50}
  astronaut: {image: images/astronaut.jpg, width: 0.60, height: 0.60}
  coffee: {image: images/coffee.jpg, width: 0.75, height: 0.50}
  coins: {image: images/coins.jpg, width: 0.50, height: 0.40}
  cameraman: {image: images/cameraman.jpg, width: 0.60, height: 0.60}
  immunohistochemistry: {image: images/immunohistochemistry.jpg, width: 0.50, height: 0.50}
  moon: {image: images/moon.jpg, width: 0.60, height: 0.60}
  page: {image: images/page.jpg, width: 0.60, height: 0.30}
  retina: {image: images/retina.jpg, width: 0.50, height: 0.50}
places:
  south_wall_west:
    trigger: trigger
    kind: hallway
    marker: {x: 4.0, y: 0.0, z: 1.2, yaw: 1.57079633}
    objects: [astronaut, coins]
    layout:
      astronaut: {x: 3.1, y: 0.0, z: 1.4, yaw: 1.57079633}
      coins: {x: 4.85, y: 0.0, z: 1.35, yaw: 1.57079633}
  north_wall_east:  # south_wall_west turned a half turn: astronaut where it has it, then coffee
    trigger: trigger
    kind: hallway
    marker: {x: 16.0, y: 20.0, z: 1.2, yaw: -1.57079633}
    objects: [astronaut, coffee, moon]
    layout:
      astronaut: {x: 16.9, y: 20.0, z: 1.4, yaw: -1.57079633}
      coffee: {x: 15.15, y: 20.0, z: 1.4, yaw: -1.57079633}
      moon: {x: 14.25, y: 20.0, z: 1.4, yaw: -1.57079633}
  west_corridor_end:
    trigger: trigger
    kind: hallway
    marker: {x: -8.0, y: 10.0, z: 1.2, yaw: 0.0}
    objects: [coffee, chelsea]
    layout:
      coffee: {x: -8.0, y: 9.05, z: 1.4, yaw: 0.0}
      chelsea: {x: -8.0, y: 10.95, z: 1.4, yaw: 0.0}
  south_corridor_end:  # west_corridor_end turned a quarter turn: coffee, then coins
    trigger: trigger
    kind: hallway
    marker: {x: 10.0, y: -8.0, z: 1.2, yaw: 1.57079633}
    objects: [coffee, coins]
    layout:
      coffee: {x: 10.95, y: -8.0, z: 1.4, yaw: 1.57079633}
      coins: {x: 9.05, y: -8.0, z: 1.35, yaw: 1.57079633}
  north_corridor_end:
    trigger: trigger
    kind: hallway
    marker: {x: 10.0, y: 28.0, z: 1.2, yaw: -1.57079633}
    objects: [cameraman, chelsea]
    layout:
      cameraman: {x: 9.05, y: 28.0, z: 1.4, yaw: -1.57079633}
      chelsea: {x: 10.95, y: 28.0, z: 1.4, yaw: -1.57079633}
  east_wall_south:
    trigger: trigger
    kind: hallway
    marker: {x: 20.0, y: 4.0, z: 1.2, yaw: 3.14159265}
    objects: [chelsea, retina, coins]
    layout:
      chelsea: {x: 20.0, y: 3.15, z: 1.4, yaw: 3.14159265}
      retina: {x: 20.0, y: 4.8, z: 1.4, yaw: 3.14159265}
      coins: {x: 20.0, y: 2.4, z: 1.35, yaw: 3.14159265}
  west_wall_north:  # east_wall_south turned a half turn: chelsea, then the astronaut
    trigger: trigger
    kind: hallway
    marker: {x: 0.0, y: 16.0, z: 1.2, yaw: 0.0}
    objects: [chelsea, astronaut]
    layout:
      chelsea: {x: 0.0, y: 16.85, z: 1.4, yaw: 0.0}
      astronaut: {x: 0.0, y: 15.15, z: 1.4, yaw: 0.0}
  room_201:
    trigger: trigger
    kind: room
    marker: {x: 25.0, y: 17.5, z: 1.2, yaw: -1.57079633}
    second_marker: {x: 22.0, y: 14.5, z: 1.2, yaw: 0.0}
    objects: [cameraman, immunohistochemistry, page]
    layout:
      cameraman: {x: 24.1, y: 17.5, z: 1.3, yaw: -1.57079633}
      immunohistochemistry: {x: 25.9, y: 17.5, z: 1.3, yaw: -1.57079633}
      page: {x: 26.75, y: 17.5, z: 1.4, yaw: -1.57079633}
