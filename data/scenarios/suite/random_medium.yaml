# Suite: seeded random walkers, medium density. Four targets wander at random (manoeuvring index
# 0.4 to 0.8 rad/s^0.5) in a 12 m x 10 m room with two pillars and three robots. There are more
# targets than cameras, and the groups that one camera can hold form and break up at random. A
# good team regroups as targets meet and part, keeps every target in some camera's view most of
# the time, and walks round the pillars rather than losing views behind them.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The room is x in [-6, 6], y in [-5, 5]; pillars (0.8 m square) at (-2, 1.5) and (2.5, -1.5).

region:
  boundary: [[-6, -5], [6, -5], [6, 5], [-6, 5]]
  wall_height: 2.5
  obstacles:
    - polygon: [[-2.4, 1.1], [-1.6, 1.1], [-1.6, 1.9], [-2.4, 1.9]]
      height: 2.5
    - polygon: [[2.1, -1.9], [2.9, -1.9], [2.9, -1.1], [2.1, -1.1]]
      height: 2.5

camera: {width: 640, height: 480, fx: 600.0, fy: 600.0, frame_rate: 30.0}

parameters:
  d_opt: 2.0
  sigma: 0.4
  threshold: 0.5
  period: 0.5
  rate: 30.0
  duration: 20.0
  seed: 32

targets:
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0}
    trajectory: {type: random, start: [-4.0, -3.0], speed: 0.4, heading: 0.0, manoeuvre_index: 0.4}
  - id: 2
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 1}
    trajectory: {type: random, start: [4.0, 3.0], speed: 0.35, heading: 3.0, manoeuvre_index: 0.6}
  - id: 3
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 2}
    trajectory: {type: random, start: [-3.5, 1.0], speed: 0.3, heading: -1.0, manoeuvre_index: 0.8}
  - id: 4
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 3}
    trajectory: {type: random, start: [3.5, -3.5], speed: 0.45, heading: 1.2, manoeuvre_index: 0.5}

robots:
  - {id: 1, start: [0.0, -4.3, 2.48], max_speed: 0.6, mount_height: 0.5}
  - {id: 2, start: [0.0, 4.3, -0.31], max_speed: 0.6, mount_height: 0.5}
  - {id: 3, start: [5.3, 0.0, -2.05], max_speed: 0.6, mount_height: 0.5}
