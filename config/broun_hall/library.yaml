# Broun Hall, 3rd floor west wing and room 368: the thesis's final library (Table 10).
# Units: metres, radians, map frame (REP 103). Object order is the voting order.
# marker: the trigger's centre on its wall; yaw: the direction the marker faces; z: height of
# its centre above the floor. Images are relative to this file (made by tools/make_library_images.py).
name: broun_hall_west_wing_3f
triggers:
  trigger: {image: images/trigger.png, width: 0.30, height: 0.60}
room_marker: {image: images/room_marker.png, width: 0.30, height: 0.30}
objects:
  fiducial_1: {image: images/fiducial_1.png, width: 0.30, height: 0.30}
  fire_alarm: {image: images/fire_alarm.png, width: 0.20, height: 0.30}
  fire_extinguisher: {image: images/fire_extinguisher.png, width: 0.35, height: 0.70}
  door: {image: images/door.png, width: 0.90, height: 2.00}
  poster_1: {image: images/poster_1.png, width: 0.60, height: 0.85}
  poster_2: {image: images/poster_2.png, width: 0.60, height: 0.85}
  road_block: {image: images/road_block.png, width: 0.60, height: 0.80}
  chair_2: {image: images/chair_2.png, width: 0.50, height: 0.90}
  turtlebot: {image: images/turtlebot.png, width: 0.40, height: 0.45}
places:
  A:
    trigger: trigger
    kind: hallway
    marker: {x: 0.0, y: 1.5, z: 1.2, yaw: 0.0}
    objects: [fiducial_1, fire_alarm]
  B:
    trigger: trigger
    kind: hallway
    marker: {x: 30.0, y: 1.5, z: 1.2, yaw: 3.14159265}
    objects: [fire_alarm, fire_extinguisher, door]
  C:
    trigger: trigger
    kind: hallway
    marker: {x: 1.5, y: 20.0, z: 1.2, yaw: -1.57079633}
    objects: [fiducial_1, door]
  D:
    trigger: trigger
    kind: hallway
    marker: {x: 28.5, y: 20.0, z: 1.2, yaw: -1.57079633}
    objects: [door, poster_1]
  E:
    trigger: trigger
    kind: hallway
    marker: {x: 15.0, y: 20.0, z: 1.2, yaw: -1.57079633}
    objects: [fire_alarm, poster_2]
  F:
    trigger: trigger
    kind: room
    marker: {x: 24.0, y: 15.0, z: 1.2, yaw: -1.57079633}
    second_marker: {x: 20.5, y: 12.0, z: 1.2, yaw: 0.0}
    objects: [door, road_block, chair_2, turtlebot]
