# Suite: image degradations, low light. A gain of 0.35 (dark, under-exposed images: the tags'
# contrast falls to about a third) with noise of 4 grey levels and a slight defocus; two targets
# and two robots. The tags are found only near d_opt and head-on. A good team keeps its cameras
# close and frontal (where detection still works), recovers lost tracks quickly, and does not
# hand targets back and forth on noisy estimates.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The room is 12 m x 8 m, x in [-6, 6], y in [-4, 4], no obstacles.

region:
  boundary: [[-6, -4], [6, -4], [6, 4], [-6, 4]]
  wall_height: 2.5

camera: {width: 640, height: 480, fx: 600.0, fy: 600.0, frame_rate: 30.0}

parameters:
  d_opt: 2.0
  sigma: 0.4
  threshold: 0.5
  period: 0.5
  rate: 30.0
  duration: 20.0
  seed: 49

degradations:
  noise_sigma: 4.0
  defocus_sigma_px: 0.7
  exposure_time: 0.0
  gain: 0.35

targets:
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0}
    trajectory:
      type: waypoints
      start: [-4.0, 1.5]
      points: [[1.0, 1.5], [3.0, -1.0]]
      speed: 0.4
  - id: 2
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 1}
    trajectory:
      type: random
      start: [2.0, -2.0]
      speed: 0.3
      heading: 3.141592653589793
      manoeuvre_index: 0.4

robots:
  - {id: 1, start: [-1.0, 3.0, -1.0], max_speed: 0.6, mount_height: 0.5}
  - {id: 2, start: [-1.0, -3.0, 2.16], max_speed: 0.6, mount_height: 0.5}
