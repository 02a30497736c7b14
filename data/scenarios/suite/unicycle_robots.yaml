# Suite: unicycle robots. Three robots that drive only along their heading and turn at most
# 1.0 to 1.5 rad/s (one with a pan head limited to +-1 rad) watch two targets that turn
# corners. A holonomic plan (slide sideways to the new view point) is not possible: the base
# must turn, drive, and turn again. A good team picks robots whose heading fits the move, keeps
# the pan on the target while the base turns, and does not spin in place.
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
  seed: 42

targets:
  # 1: a square-ish path with right-angle turns.
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0}
    trajectory:
      type: waypoints
      start: [-4.0, -2.0]
      points: [[1.0, -2.0], [1.0, 2.0], [-3.0, 2.0]]
      speed: 0.5
  # 2: diagonal, then sharply back.
  - id: 2
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 1}
    trajectory:
      type: waypoints
      start: [5.0, 3.5]
      points: [[3.0, -1.0], [5.5, -3.5]]
      speed: 0.4

robots:
  - id: 1
    start: [0.0, -4.0, 2.68]
    kinematics: unicycle
    max_speed: 0.6
    max_turn_rate: 1.5
    mount_height: 0.5
  - id: 2
    start: [-5.5, 3.5, 0.0]
    kinematics: unicycle
    max_speed: 0.6
    max_turn_rate: 1.0
    mount_height: 0.5
    pan: {start: 0.0, min: -1.0, max: 1.0, max_rate: 1.0}  # a narrow, slow pan head
  - id: 3
    start: [5.5, 0.5, 1.74]
    kinematics: unicycle
    max_speed: 0.5
    max_turn_rate: 1.2
    mount_height: 0.5
