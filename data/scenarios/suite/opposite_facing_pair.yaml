# Suite: targets side by side facing opposite directions. Targets 1 and 2 walk +x together,
# 0.6 m apart across their path, back to back: 1 always faces +y and 2 always faces -y (fixed
# facings, walking sideways). Target 3 walks alone. One camera can never give both 1 and 2 a
# frontal view; all robots start on the +y side. A good team splits the pair (a camera on each
# side, one robot going round to the -y side) instead of grouping them by distance, and keeps
# target 3 watched. Side tags (on the +x and -x faces while they walk) let the robots find
# target 2 from the +y side, its front never.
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
  duration: 20.0
  seed: 46

targets:
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0, left: 3, right: 4}
    trajectory: {type: constant_velocity, start: [-5.0, 0.3], velocity: [0.3, 0.0]}
    facing: 1.5707963267948966   # +y
  - id: 2
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 1, left: 5, right: 6}
    trajectory: {type: constant_velocity, start: [-5.0, -0.3], velocity: [0.3, 0.0]}
    facing: -1.5707963267948966  # -y
  - id: 3
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 2}
    trajectory:
      type: waypoints
      start: [5.0, -3.0]
      points: [[4.0, 3.5]]
      speed: 0.3

robots:
  - {id: 1, start: [-4.0, 3.0, -1.92], max_speed: 0.6, mount_height: 0.5}
  - {id: 2, start: [-1.0, 4.0, -2.32], max_speed: 0.6, mount_height: 0.5}
  - {id: 3, start: [2.0, 4.0, -1.17], max_speed: 0.6, mount_height: 0.5}
