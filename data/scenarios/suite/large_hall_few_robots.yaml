# Suite: a large hall with few robots. Four targets walk in the four quarters of a 30 m x 20 m
# hall, about 10 to 20 m apart; only two robots. No camera can hold two targets that far apart,
# and driving between them at 0.6 m/s takes 20 s or more. A good team commits each robot to a
# target (or to a pair that comes close) instead of shuttling between quarters, so that at least
# two targets are watched well all the time. The robots start near targets 1 and 4; from images,
# targets 2 and 3 are found only when they come into a camera's view.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The hall is x in [-15, 15], y in [-10, 10], with two 2 m square pillars.

region:
  boundary: [[-15, -10], [15, -10], [15, 10], [-15, 10]]
  wall_height: 4.0
  obstacles:
    - polygon: [[-6, -1], [-4, -1], [-4, 1], [-6, 1]]
      height: 4.0
    - polygon: [[4, -1], [6, -1], [6, 1], [4, 1]]
      height: 4.0

camera: {width: 640, height: 480, fx: 600.0, fy: 600.0, frame_rate: 30.0}

parameters:
  d_opt: 2.0
  sigma: 0.4
  threshold: 0.5
  period: 1.0
  rate: 30.0
  duration: 25.0
  seed: 47

targets:
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0}
    trajectory:
      type: waypoints
      start: [-10.0, -6.0]
      points: [[-3.0, -6.0], [-3.0, -3.0], [-9.0, -3.0]]
      speed: 0.5
  - id: 2
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 1}
    trajectory: {type: random, start: [10.0, -6.0], speed: 0.4, heading: 2.0, manoeuvre_index: 0.4}
  - id: 3
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 2}
    trajectory: {type: constant_velocity, start: [-12.0, 7.0], velocity: [0.4, -0.05]}
  - id: 4
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 3}
    trajectory:
      type: waypoints
      start: [9.0, 7.0]
      points: [[3.0, 5.0], [8.0, 3.0]]
      speed: 0.45

robots:
  - {id: 1, start: [-7.0, -4.5, -2.68], max_speed: 0.6, mount_height: 0.5}
  - {id: 2, start: [7.0, 5.5, 0.64], max_speed: 0.6, mount_height: 0.5}
