# Suite: a robot with a small battery runs flat during the run. Robot 1 starts closest to both
# targets but holds only 60 J (capacity 1500 J), at 20 J per metre driven plus 1.2 W for idling
# and the camera: about 2.5 m of driving. The targets walk away from it, so it empties after a
# few seconds (a `depleted` event) and then cannot move, pan or observe. A good team notices the
# empty robot (or its low charge beforehand) and hands its targets to robots 2 and 3 without a
# long gap, and does not keep assigning the dead robot.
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
  seed: 16

targets:
  # 1: walks from the middle toward the right wall.
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0}
    trajectory:
      type: waypoints
      start: [-1.0, 0.0]
      points: [[4.0, 1.5], [4.5, 3.5]]
      speed: 0.4
  # 2: walks from the middle toward the lower left.
  - id: 2
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 1}
    trajectory:
      type: waypoints
      start: [0.0, -1.0]
      points: [[-4.0, -3.0], [-5.0, -1.0]]
      speed: 0.35

robots:
  # 1: near both targets, a nearly empty battery.
  - id: 1
    start: [0.5, 2.0, -1.5707963267948966]
    kinematics: holonomic
    max_speed: 0.6
    mount_height: 0.5
    battery: {capacity: 1500, charge: 60, per_metre: 20}  # J, J/m
  # 2, 3: full batteries, farther away.
  - {id: 2, start: [5.5, -3.5, 2.5], max_speed: 0.6, mount_height: 0.5}
  - {id: 3, start: [-5.5, -4.0, 0.5], max_speed: 0.6, mount_height: 0.5}
