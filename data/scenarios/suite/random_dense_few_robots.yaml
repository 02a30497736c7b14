# Suite: seeded random walkers, dense, with few robots. Seven targets wander at random
# (manoeuvring index 0.3 to 1.0 rad/s^0.5) in a 10 m x 8 m room watched by only two robots. Most
# targets must share a camera, and some will go unwatched. A good team makes the best groups it
# can (targets close together and facing alike), keeps the two cameras busy rather than
# switching groups every period, and spreads the unwatched time over the targets.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The room is x in [-5, 5], y in [-4, 4], no obstacles.

region:
  boundary: [[-5, -4], [5, -4], [5, 4], [-5, 4]]
  wall_height: 2.5

camera: {width: 640, height: 480, fx: 600.0, fy: 600.0, frame_rate: 30.0}

parameters:
  d_opt: 2.0
  sigma: 0.4
  threshold: 0.5
  period: 0.5
  rate: 30.0
  duration: 20.0
  seed: 34

targets:
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0}
    trajectory: {type: random, start: [-3.5, -2.5], speed: 0.3, heading: 0.7, manoeuvre_index: 0.3}
  - id: 2
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 1}
    trajectory: {type: random, start: [-1.0, -2.5], speed: 0.35, heading: 1.5, manoeuvre_index: 0.5}
  - id: 3
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 2}
    trajectory: {type: random, start: [2.0, -2.5], speed: 0.3, heading: 2.5, manoeuvre_index: 0.7}
  - id: 4
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 3}
    trajectory: {type: random, start: [3.5, 0.5], speed: 0.4, heading: 3.0, manoeuvre_index: 1.0}
  - id: 5
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 4}
    trajectory: {type: random, start: [1.0, 2.5], speed: 0.25, heading: -2.0, manoeuvre_index: 0.4}
  - id: 6
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 5}
    trajectory: {type: random, start: [-2.0, 2.0], speed: 0.3, heading: -0.5, manoeuvre_index: 0.9}
  - id: 7
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 6}
    trajectory: {type: random, start: [-0.5, 0.0], speed: 0.35, heading: 0.0, manoeuvre_index: 0.6}

robots:
  - {id: 1, start: [-4.3, 0.0, 0.0], max_speed: 0.6, mount_height: 0.5}
  - {id: 2, start: [4.3, -3.0, 2.5], max_speed: 0.6, mount_height: 0.5}
