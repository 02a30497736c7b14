# Suite: image degradations, noise and blur. Strong Gaussian noise (8 grey levels), a defocus
# blur of 1.2 px and an exposure of 20 ms (motion blur, rendered over the exposure) on every
# image; three targets walk at different distances from the robots. Detection gets flaky with
# distance, so tracks drop out and come back (`target_lost` / `target_found`). A good team keeps
# its cameras close to d_opt (where the tags are large enough), rides out short detection gaps on
# its predictions without re-scheduling at every miss, and its facing error stays small. With
# --oracle the run is the same as without degradations.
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
  seed: 48

degradations:
  noise_sigma: 8.0        # grey levels (0-255)
  defocus_sigma_px: 1.2   # px
  exposure_time: 0.02     # s (at most 1 / frame_rate)
  gain: 1.0

targets:
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0, back: 1}
    trajectory:
      type: waypoints
      start: [-5.0, -2.0]
      points: [[0.0, -2.0], [2.0, 2.0]]
      speed: 0.45
  - id: 2
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 2, back: 3}
    trajectory: {type: constant_velocity, start: [5.0, 3.0], velocity: [-0.3, -0.15]}
  - id: 3
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 4, back: 5}
    trajectory: {type: random, start: [3.0, -3.0], speed: 0.3, heading: 2.0, manoeuvre_index: 0.5}

robots:
  - {id: 1, start: [-2.0, 0.5, -2.45], max_speed: 0.6, mount_height: 0.5}
  - {id: 2, start: [1.0, 1.5, 0.36], max_speed: 0.6, mount_height: 0.5}
  - {id: 3, start: [2.0, -0.5, -1.19], max_speed: 0.6, mount_height: 0.5}
