# Suite: seeded random walkers, sparse. Two targets wander at random (manoeuvring index 0.3 and
# 0.6 rad/s^0.5) in a small 8 m x 6 m room with two robots; they turn back at the walls. The room
# is small for d_opt = 2 m, so the frontal view point is often against or beyond a wall. A good
# team keeps one camera per target (or one for both when they come together), follows each turn
# without lagging far behind, and does not trade targets back and forth.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The room is x in [-4, 4], y in [-3, 3], no obstacles. The walks are reproducible from seed.

region:
  boundary: [[-4, -3], [4, -3], [4, 3], [-4, 3]]
  wall_height: 2.5

camera: {width: 640, height: 480, fx: 600.0, fy: 600.0, frame_rate: 30.0}

parameters:
  d_opt: 2.0
  sigma: 0.4
  threshold: 0.5
  period: 0.5
  rate: 30.0
  duration: 20.0
  seed: 31

targets:
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0, back: 1}
    trajectory: {type: random, start: [-2.0, -1.0], speed: 0.35, heading: 0.3, manoeuvre_index: 0.3}
  - id: 2
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 2, back: 3}
    trajectory: {type: random, start: [2.0, 1.0], speed: 0.3, heading: 3.5, manoeuvre_index: 0.6}

robots:
  - {id: 1, start: [0.0, -2.5, 2.5], max_speed: 0.6, mount_height: 0.5}
  - {id: 2, start: [0.0, 2.5, -0.64], max_speed: 0.6, mount_height: 0.5}
