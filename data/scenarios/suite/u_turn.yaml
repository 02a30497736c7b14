# Suite: U-turns. Target 1 walks +x and at t = 10 s turns sharply round (a 0.6 m sidestep, then
# back -x on a parallel line): its front, which the camera was watching from ahead, swings to
# the other side within a second. Target 2 makes a gentle U-turn on a ~2 m radius arc (six short
# legs) in the upper half. A good team anticipates (or quickly reacts to) target 1's turn by
# handing it to a robot behind it, or by swinging its camera round the target at a safe
# distance, and follows target 2's arc smoothly on the outside.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The room is 14 m x 10 m, x in [-7, 7], y in [-5, 5], no obstacles.

region:
  boundary: [[-7, -5], [7, -5], [7, 5], [-7, 5]]
  wall_height: 2.5

camera: {width: 640, height: 480, fx: 600.0, fy: 600.0, frame_rate: 30.0}

parameters:
  d_opt: 2.0
  sigma: 0.4
  threshold: 0.5
  period: 0.5
  rate: 30.0
  duration: 22.0
  seed: 51

targets:
  # 1: +x for 5 m (10 s), sidestep 0.6 m down, back -x for 5 m.
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0}
    trajectory:
      type: waypoints
      start: [-4.0, -2.0]
      points: [[1.0, -2.0], [1.0, -2.6], [-4.0, -2.6]]
      speeds: [0.5, 0.4, 0.5]
  # 2: east along y = 3.5, a half circle of radius 1.8 m round (2, 1.7), back west along y = -0.1.
  - id: 2
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 1}
    trajectory:
      type: waypoints
      start: [-2.0, 3.5]
      points: [[2.0, 3.5], [2.9, 3.26], [3.56, 2.6], [3.8, 1.7], [3.56, 0.8], [2.9, 0.14],
               [2.0, -0.1], [-1.5, -0.1]]
      speed: 0.45

robots:
  # 1: ahead of target 1.
  - {id: 1, start: [3.5, -1.5, 3.141592653589793], max_speed: 0.6, mount_height: 0.5}
  # 2: to the right of target 2's arc.
  - {id: 2, start: [5.5, 2.0, 3.141592653589793], max_speed: 0.6, mount_height: 0.5}
  # 3: on the left, behind target 1's start.
  - {id: 3, start: [-6.0, -3.5, 0.0], max_speed: 0.6, mount_height: 0.5}
