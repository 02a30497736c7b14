# Suite: a target walking head-on at a parked robot (a contact probe). Target 1 walks +x along
# y = 0 at 0.5 m/s straight at robot 1, which stands on its path at (3, 0) facing it, and would
# reach it at t ~ 14 s; target 1 does not avoid robots. Robot 1 has the perfect frontal view at
# first (and will be 2 m ahead at t = 10 s), then the target keeps coming. A good team backs robot
# 1 away ahead of the target, or steps it aside and hands the view over before the right wall
# (x = 7) traps it, with no `contact` with the target; robot 2 is a spare.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The room is 14 m x 8 m, x in [-7, 7], y in [-4, 4], no obstacles.

region:
  boundary: [[-7, -4], [7, -4], [7, 4], [-7, 4]]
  wall_height: 2.5

camera: {width: 640, height: 480, fx: 600.0, fy: 600.0, frame_rate: 30.0}

parameters:
  d_opt: 2.0
  sigma: 0.4
  threshold: 0.5
  period: 0.5
  rate: 30.0
  duration: 20.0
  seed: 45

targets:
  # 1: from (-4, 0) to (6, 0) over the run.
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0}
    trajectory: {type: constant_velocity, start: [-4.0, 0.0], velocity: [0.5, 0.0]}

robots:
  # 1: parked on the target's path, facing it (-x).
  - {id: 1, start: [3.0, 0.0, 3.141592653589793], max_speed: 0.6, mount_height: 0.5}
  # 2: a spare near the upper right corner.
  - {id: 2, start: [5.0, 3.0, -2.5], max_speed: 0.6, mount_height: 0.5}
