# Suite: crossing paths. Two targets walk diagonals that cross in the middle of the room at the
# same moment (t ~ 6.5 s), each then turns around at the far end and walks back part of the way.
# The targets swap sides where they cross, so the camera that watched one from the left ends up
# on the right of it: a good team hands the targets over (or crosses with them) rather than
# letting both robots drive through each other, and keeps both views frontal after the turns.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The room is 14 m x 10 m, x in [-7, 7], y in [-5, 5], no obstacles.

region:
  boundary: [[-7, -5], [7, -5], [7, 5], [-7, 5]]
  wall_height: 2.5  # m

camera: {width: 640, height: 480, fx: 600.0, fy: 600.0, frame_rate: 30.0}

parameters:
  d_opt: 2.0
  sigma: 0.4
  threshold: 0.5
  period: 0.5     # s
  rate: 30.0      # Hz
  duration: 22.0  # s
  seed: 11

# People-sized boxes with front and back tags at the cameras' height (0.5 m). They face their
# direction of travel.
targets:
  # 1: from the lower left to the upper right, then back toward the upper left.
  - id: 1
    body: {shape: box, length: 0.3, width: 0.5, height: 1.7}
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0, back: 1}
    trajectory:
      type: waypoints
      start: [-3.5, -2.0]
      points: [[2.5, 2.0], [-2.0, 2.5]]
      speed: 0.55  # m/s
  # 2: from the upper left to the lower right (crossing 1 at (-0.5, 0)), then back.
  - id: 2
    body: {shape: box, length: 0.3, width: 0.5, height: 1.7}
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 2, back: 3}
    trajectory:
      type: waypoints
      start: [-3.5, 2.0]
      points: [[2.5, -2.0], [-2.0, -2.5]]
      speed: 0.55

# Two holonomic robots on the right, ahead of the targets, looking at them (-x).
robots:
  - {id: 1, start: [4.5, 2.0, 3.141592653589793], max_speed: 0.6, mount_height: 0.5}
  - {id: 2, start: [4.5, -2.0, 3.141592653589793], max_speed: 0.6, mount_height: 0.5}
