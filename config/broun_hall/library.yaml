# Broun Hall, 3rd floor west wing and room 368: the thesis's final library (Table 10).
# Units: metres, radians, map frame (REP 103). Object order is the voting order.
# marker: the trigger's centre on its wall; yaw: the direction the marker faces; z: height of
# its centre above the floor. layout: where each object hangs (its centre on its wall, z its height,
# yaw the direction it faces), as the marker; optional. Any pose may carry `sigma: {x, y, yaw, z}`,
# its standard deviations from `kidnap_recovery survey` (docs/survey.md). Images are relative to
# this file (made by tools/make_library_images.py).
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
    layout:
      fiducial_1: {x: 0.0, y: 0.7, z: 1.2, yaw: 0.0}
      fire_alarm: {x: 0.0, y: 2.3, z: 1.45, yaw: 0.0}
  B:
    trigger: trigger
    kind: hallway
    marker: {x: 30.0, y: 1.5, z: 1.2, yaw: 3.14159265}
    objects: [fire_alarm, fire_extinguisher, door]
    layout:
      fire_alarm: {x: 30.0, y: 2.65, z: 1.45, yaw: 3.14159265}
      fire_extinguisher: {x: 30.0, y: 2.2, z: 0.6, yaw: 3.14159265}
      door: {x: 30.0, y: 0.6, z: 1.0, yaw: 3.14159265}
  C:
    trigger: trigger
    kind: hallway
    marker: {x: 1.5, y: 20.0, z: 1.2, yaw: -1.57079633}
    objects: [fiducial_1, door]
    layout:
      fiducial_1: {x: 0.7, y: 20.0, z: 1.2, yaw: -1.57079633}
      door: {x: 2.4, y: 20.0, z: 1.0, yaw: -1.57079633}
  D:
    trigger: trigger
    kind: hallway
    marker: {x: 28.5, y: 20.0, z: 1.2, yaw: -1.57079633}
    objects: [door, poster_1]
    layout:
      door: {x: 27.6, y: 20.0, z: 1.0, yaw: -1.57079633}
      poster_1: {x: 29.35, y: 20.0, z: 1.35, yaw: -1.57079633}
  E:
    trigger: trigger
    kind: hallway
    marker: {x: 15.0, y: 20.0, z: 1.2, yaw: -1.57079633}
    objects: [fire_alarm, poster_2]
    layout:
      fire_alarm: {x: 14.2, y: 20.0, z: 1.45, yaw: -1.57079633}
      poster_2: {x: 15.85, y: 20.0, z: 1.35, yaw: -1.57079633}
  F:
    trigger: trigger
    kind: room
    marker: {x: 24.0, y: 15.0, z: 1.2, yaw: -1.57079633}
    second_marker: {x: 20.5, y: 12.0, z: 1.2, yaw: 0.0}
    objects: [door, road_block, chair_2, turtlebot]
    layout:
      door: {x: 22.3, y: 15.0, z: 1.0, yaw: -1.57079633}
      road_block: {x: 25.0, y: 15.0, z: 0.4, yaw: -1.57079633}
      chair_2: {x: 25.9, y: 15.0, z: 0.45, yaw: -1.57079633}
      turtlebot: {x: 23.2, y: 15.0, z: 0.225, yaw: -1.57079633}
