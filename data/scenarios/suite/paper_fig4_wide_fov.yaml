# Suite: the paper's Fig. 4 with a wide camera. The targets and robots of
# data/scenarios/paper_fig4.yaml (two objects at constant velocities, 0.5 m/s at 1.0 rad and
# 0.25 m/s at 1.9 rad, two holonomic robots), but the cameras have about a 145 degree horizontal
# field of view: fx = fy = 320 / tan(72.5 deg) = 101 px for a 640 px wide image. With
# the field of view no longer in the way, the paper's switch should show: two cameras for the
# first ~5 s, then one camera holds both objects (camera_count 2 -> 1) and the other is released.
# The tags are small in such a wide image (about 10 px across at 2 m), so the vision run is also
# a test of detection at low resolution.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The floor is 16 m x 16 m, x in [-8, 8], y in [-4, 12] (the paper's Fig. 4 axes).

region:
  boundary: [[-8, -4], [8, -4], [8, 12], [-8, 12]]
  wall_height: 2.5

# 2 atan(319.5 / 101) ~ 2.53 rad ~ 145 degrees horizontally.
camera:
  width: 640
  height: 480
  fx: 101.0
  fy: 101.0
  frame_rate: 30.0

parameters:
  d_opt: 2.0
  sigma: 0.4
  view_angle: 0.0
  threshold: 0.5
  period: 0.25
  rate: 30.0
  duration: 15.0
  seed: 1

targets:
  - id: 1
    body: {shape: box, length: 0.3, width: 0.5, height: 1.7}
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0}
    trajectory:
      type: constant_velocity
      start: [-4.0, 0.0]
      velocity: [0.2701511529340699, 0.42073549240394825]  # 0.5 m/s at 1.0 rad
  - id: 2
    body: {shape: box, length: 0.3, width: 0.5, height: 1.7}
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 1}
    trajectory:
      type: constant_velocity
      start: [2.0, 0.0]
      velocity: [-0.08082239171587584, 0.23657502192185362]  # 0.25 m/s at 1.9 rad

robots:
  - id: 1
    start: [1.5, 2.5, -1.5707963267948966]
    kinematics: holonomic
    max_speed: 0.6
    mount_height: 0.5
  - id: 2
    start: [-3.5, 2.0, -1.5707963267948966]
    kinematics: holonomic
    max_speed: 0.6
    mount_height: 0.5
