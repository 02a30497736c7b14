# Suite: five targets for three robots. Two targets walk side by side (a pair one camera can hold),
# one walks alone across the room, one wanders at random and one stands still facing the middle.
# There are fewer cameras than targets, so a good team groups them: one camera on the pair, and
# the other two each on a group of targets that are close and face about the same way, re-grouping
# as they drift apart; nobody should be left unobserved for long.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The room is 16 m x 12 m, x in [-8, 8], y in [-6, 6], no obstacles.

region:
  boundary: [[-8, -6], [8, -6], [8, 6], [-8, 6]]
  wall_height: 2.5

camera: {width: 640, height: 480, fx: 600.0, fy: 600.0, frame_rate: 30.0}

parameters:
  d_opt: 2.0
  sigma: 0.4
  threshold: 0.5
  period: 0.5
  rate: 30.0
  duration: 20.0
  seed: 14

targets:
  # 1, 2: a pair walking +x side by side, 0.8 m apart, at 0.3 m/s.
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0}
    trajectory: {type: constant_velocity, start: [-6.0, -3.0], velocity: [0.3, 0.0]}
  - id: 2
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 1}
    trajectory: {type: constant_velocity, start: [-6.0, -3.8], velocity: [0.3, 0.0]}
  # 3: alone, diagonally down from the upper left, with a turn.
  - id: 3
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 2}
    trajectory:
      type: waypoints
      start: [-5.0, 4.0]
      points: [[0.0, 1.0], [3.0, 4.0]]
      speed: 0.4
  # 4: a random walker in the right half, starting toward the middle.
  - id: 4
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 3}
    trajectory:
      type: random
      start: [5.0, -0.5]
      speed: 0.35
      heading: 2.6
      manoeuvre_index: 0.5
  # 5: standing still near the right wall, facing the middle (-x).
  - id: 5
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 4}
    trajectory: {type: constant_velocity, start: [6.5, 2.0], velocity: [0.0, 0.0]}
    facing: 3.141592653589793

robots:
  - {id: 1, start: [-2.0, -5.0, 2.68], max_speed: 0.6, mount_height: 0.5}
  - {id: 2, start: [0.0, 5.0, -2.94], max_speed: 0.6, mount_height: 0.5}
  - {id: 3, start: [3.0, 0.0, 0.14], max_speed: 0.6, mount_height: 0.5}
