# Suite: seeded random walkers, dense. Seven targets wander at random (manoeuvring index 0.3 to
# 1.0 rad/s^0.5, 0.25 to 0.5 m/s) in a 16 m x 12 m room with five robots. Targets keep meeting,
# passing and occluding one another's tags. A good team uses its five cameras on groups that
# change as the crowd moves, tolerates short occlusions without handoff storms, and does not let
# the robots collide in the crowd.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The room is x in [-8, 8], y in [-6, 6], no obstacles.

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
  seed: 33

targets:
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0}
    trajectory: {type: random, start: [-5.0, -3.0], speed: 0.4, heading: 0.5, manoeuvre_index: 0.3}
  - id: 2
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 1}
    trajectory: {type: random, start: [-1.0, -4.0], speed: 0.3, heading: 1.2, manoeuvre_index: 0.5}
  - id: 3
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 2}
    trajectory: {type: random, start: [3.0, -3.0], speed: 0.5, heading: 2.2, manoeuvre_index: 0.7}
  - id: 4
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 3}
    trajectory: {type: random, start: [5.0, 2.0], speed: 0.35, heading: 3.3, manoeuvre_index: 1.0}
  - id: 5
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 4}
    trajectory: {type: random, start: [1.0, 3.5], speed: 0.25, heading: -1.6, manoeuvre_index: 0.4}
  - id: 6
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 5}
    trajectory: {type: random, start: [-3.0, 2.0], speed: 0.45, heading: -0.2, manoeuvre_index: 0.8}
  - id: 7
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 6}
    trajectory: {type: random, start: [-6.0, 4.0], speed: 0.3, heading: -0.9, manoeuvre_index: 0.6}

robots:
  - {id: 1, start: [-7.0, 0.0, 0.0], max_speed: 0.6, mount_height: 0.5}
  - {id: 2, start: [7.0, 0.0, 3.141592653589793], max_speed: 0.6, mount_height: 0.5}
  - {id: 3, start: [0.0, -5.3, 1.5707963267948966], max_speed: 0.6, mount_height: 0.5}
  - {id: 4, start: [0.0, 5.3, -1.5707963267948966], max_speed: 0.6, mount_height: 0.5}
  - {id: 5, start: [4.0, -5.0, 2.0], max_speed: 0.6, mount_height: 0.5}
