# Broun Hall's library (config/broun_hall) with place A's marker moved 0.3 m and turned 5 degrees:
# the survey rostest (test/rostest/survey.test) surveys it back.
name: broun_hall_west_wing_3f
triggers:
  trigger: {width: 0.3, height: 0.6, image: ../../config/broun_hall/images/trigger.png}
objects:
  fiducial_1: {width: 0.3, height: 0.3, image: ../../config/broun_hall/images/fiducial_1.png}
  fire_alarm: {width: 0.2, height: 0.3, image: ../../config/broun_hall/images/fire_alarm.png}
  fire_extinguisher: {width: 0.35, height: 0.7, image: ../../config/broun_hall/images/fire_extinguisher.png}
  door: {width: 0.9, height: 2.0, image: ../../config/broun_hall/images/door.png}
  poster_1: {width: 0.6, height: 0.85, image: ../../config/broun_hall/images/poster_1.png}
  poster_2: {width: 0.6, height: 0.85, image: ../../config/broun_hall/images/poster_2.png}
  road_block: {width: 0.6, height: 0.8, image: ../../config/broun_hall/images/road_block.png}
  chair_2: {width: 0.5, height: 0.9, image: ../../config/broun_hall/images/chair_2.png}
  turtlebot: {width: 0.4, height: 0.45, image: ../../config/broun_hall/images/turtlebot.png}
places:
  A:
    trigger: trigger
    kind: hallway
    marker: {x: -0.2, y: 1.72, yaw: 0.08726646259971647, z: 1.2}
    objects: [fiducial_1, fire_alarm]
    layout:
      fiducial_1: {x: 0.0, y: 0.7, yaw: 0.0, z: 1.2}
      fire_alarm: {x: 0.0, y: 2.3, yaw: 0.0, z: 1.45}
  B:
    trigger: trigger
    kind: hallway
    marker: {x: 30.0, y: 1.5, yaw: 3.14159265, z: 1.2}
    objects: [fire_alarm, fire_extinguisher, door]
    layout:
      fire_alarm: {x: 30.0, y: 2.65, yaw: 3.14159265, z: 1.45}
      fire_extinguisher: {x: 30.0, y: 2.2, yaw: 3.14159265, z: 0.6}
      door: {x: 30.0, y: 0.6, yaw: 3.14159265, z: 1.0}
  C:
    trigger: trigger
    kind: hallway
    marker: {x: 1.5, y: 20.0, yaw: -1.57079633, z: 1.2}
    objects: [fiducial_1, door]
    layout:
      fiducial_1: {x: 0.7, y: 20.0, yaw: -1.57079633, z: 1.2}
      door: {x: 2.4, y: 20.0, yaw: -1.57079633, z: 1.0}
  D:
    trigger: trigger
    kind: hallway
    marker: {x: 28.5, y: 20.0, yaw: -1.57079633, z: 1.2}
    objects: [door, poster_1]
    layout:
      door: {x: 27.6, y: 20.0, yaw: -1.57079633, z: 1.0}
      poster_1: {x: 29.35, y: 20.0, yaw: -1.57079633, z: 1.35}
  E:
    trigger: trigger
    kind: hallway
    marker: {x: 15.0, y: 20.0, yaw: -1.57079633, z: 1.2}
    objects: [fire_alarm, poster_2]
    layout:
      fire_alarm: {x: 14.2, y: 20.0, yaw: -1.57079633, z: 1.45}
      poster_2: {x: 15.85, y: 20.0, yaw: -1.57079633, z: 1.35}
  F:
    trigger: trigger
    kind: room
    marker: {x: 24.0, y: 15.0, yaw: -1.57079633, z: 1.2}
    objects: [door, road_block, chair_2, turtlebot]
    second_marker: {x: 20.5, y: 12.0, yaw: 0.0, z: 1.2}
    layout:
      door: {x: 22.3, y: 15.0, yaw: -1.57079633, z: 1.0}
      road_block: {x: 25.0, y: 15.0, yaw: -1.57079633, z: 0.4}
      chair_2: {x: 25.9, y: 15.0, yaw: -1.57079633, z: 0.45}
      turtlebot: {x: 23.2, y: 15.0, yaw: -1.57079633, z: 0.225}
room_marker: {width: 0.3, height: 0.3, image: ../../config/broun_hall/images/room_marker.png}
