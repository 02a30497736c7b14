# Suite: an L-shaped (non-convex) room. The boundary's inner corner at (0, 0) blocks the line of
# sight between the lower arm and the left arm's upper part. Target 1 walks along the lower arm
# from the right and turns the corner up into the left arm; target 2 wanders in the left arm's
# upper part. The robot in the upper arm cannot see round the corner at the start. A good team
# accounts for the walls of the notch (no views through it), brings a camera round the corner
# with target 1 (or hands it over at the corner) and keeps target 2 watched.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The room is the L with corners (-6, -4), (6, -4), (6, 0), (0, 0), (0, 5), (-6, 5): a 12 m x 4 m
# lower arm (y in [-4, 0]) and a 6 m x 9 m left arm (x in [-6, 0]).

region:
  boundary: [[-6, -4], [6, -4], [6, 0], [0, 0], [0, 5], [-6, 5]]
  wall_height: 2.5

camera: {width: 640, height: 480, fx: 600.0, fy: 600.0, frame_rate: 30.0}

parameters:
  d_opt: 2.0
  sigma: 0.4
  threshold: 0.5
  period: 0.5
  rate: 30.0
  duration: 22.0
  seed: 41

targets:
  # 1: -x along the lower arm, round the corner, up the left arm.
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0, back: 1}
    trajectory:
      type: waypoints
      start: [5.0, -2.0]
      points: [[-2.5, -2.0], [-3.0, 3.5]]
      speed: 0.55
  # 2: a random walker in the upper part of the left arm.
  - id: 2
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 2}
    trajectory: {type: random, start: [-3.0, 3.0], speed: 0.3, heading: 0.0, manoeuvre_index: 0.5}

robots:
  # 1: in the lower arm, ahead of target 1.
  - {id: 1, start: [2.0, -3.0, 0.0], max_speed: 0.6, mount_height: 0.5}
  # 2: up in the left arm; it cannot see the lower arm's right part.
  - {id: 2, start: [-1.0, 4.0, -2.68], max_speed: 0.6, mount_height: 0.5}
