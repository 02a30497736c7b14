# Suite: clusters that split and merge. Four targets walk +x as one tight group, split into an
# upper and a lower pair that walk 5 m apart, and merge into one group again near the right,
# all at 0.55 m/s (split from t ~ 2.7 s, apart from ~ 9.7 s to ~ 13.3 s, together again from
# ~ 20.3 s). A good team watches the group with as few cameras as hold it well (one, or two if
# the group is too wide for one field of view), calls in a second camera as the pairs split,
# and releases it again once they have merged, without oscillating.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The room is 16 m x 10 m, x in [-8, 8], y in [-5, 5], no obstacles. The pairs' centre lines
# run y = 0 -> +-2.4 -> 0; the targets are 0.6 m apart across them.

region:
  boundary: [[-8, -5], [8, -5], [8, 5], [-8, 5]]
  wall_height: 2.5

camera: {width: 640, height: 480, fx: 600.0, fy: 600.0, frame_rate: 30.0}

parameters:
  d_opt: 2.0
  sigma: 0.4
  threshold: 0.5
  period: 0.5
  rate: 30.0
  duration: 24.0
  seed: 18

targets:
  # Upper pair: 1 (inner, y offset +0.3) and 2 (outer, +0.9).
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0}
    trajectory:
      type: waypoints
      start: [-7.0, 0.3]
      points: [[-5.5, 0.3], [-2.5, 2.7], [-0.5, 2.7], [2.5, 0.3], [4.0, 0.3]]
      speed: 0.55
  - id: 2
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 1}
    trajectory:
      type: waypoints
      start: [-7.0, 0.9]
      points: [[-5.5, 0.9], [-2.5, 3.3], [-0.5, 3.3], [2.5, 0.9], [4.0, 0.9]]
      speed: 0.55
  # Lower pair: 3 (inner, -0.3) and 4 (outer, -0.9), the mirror image.
  - id: 3
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 2}
    trajectory:
      type: waypoints
      start: [-7.0, -0.3]
      points: [[-5.5, -0.3], [-2.5, -2.7], [-0.5, -2.7], [2.5, -0.3], [4.0, -0.3]]
      speed: 0.55
  - id: 4
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 3}
    trajectory:
      type: waypoints
      start: [-7.0, -0.9]
      points: [[-5.5, -0.9], [-2.5, -3.3], [-0.5, -3.3], [2.5, -0.9], [4.0, -0.9]]
      speed: 0.55

# Three robots: one ahead of the group, one above and one below its path.
robots:
  - {id: 1, start: [-3.5, 0.0, 3.141592653589793], max_speed: 0.6, mount_height: 0.5}
  - {id: 2, start: [1.0, 4.5, -1.5707963267948966], max_speed: 0.6, mount_height: 0.5}
  - {id: 3, start: [1.0, -4.5, 1.5707963267948966], max_speed: 0.6, mount_height: 0.5}
