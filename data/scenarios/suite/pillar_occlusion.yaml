# Suite: a pillar hides a target from the robot closest to it. Target 1 walks slowly sideways
# (+x, facing +y) below a 1.2 m square pillar; robot 1 starts just above the pillar, the closest
# robot to the target and to its frontal view point (0, 0), which lies inside the pillar. The
# pillar blocks robot 1's line of sight at the start. A good team does not give target 1 to the
# hidden robot on distance alone (or moves it around the pillar quickly): the view is taken by a
# robot with a clear line of sight from the side of the pillar, and the goal is moved off the
# pillar to the nearest free spot.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The room is 12 m x 8 m, x in [-6, 6], y in [-4, 4]; the pillar is x in [-0.6, 0.6],
# y in [-0.9, 0.3].

region:
  boundary: [[-6, -4], [6, -4], [6, 4], [-6, 4]]
  wall_height: 2.5
  obstacles:
    - polygon: [[-0.6, -0.9], [0.6, -0.9], [0.6, 0.3], [-0.6, 0.3]]  # the pillar
      height: 2.5

camera: {width: 640, height: 480, fx: 600.0, fy: 600.0, frame_rate: 30.0}

parameters:
  d_opt: 2.0
  sigma: 0.4
  threshold: 0.5
  period: 0.5
  rate: 30.0
  duration: 20.0
  seed: 13

targets:
  # 1: sideways along y = -2 from x = -1 to x = 1.5, facing the pillar (+y), at 0.15 m/s.
  - id: 1
    body: {shape: box, length: 0.3, width: 0.5, height: 1.7}
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0}
    trajectory:
      type: waypoints
      start: [-1.0, -2.0]
      points: [[1.5, -2.0]]
      speed: 0.15
    facing: 1.5707963267948966  # +y

robots:
  # 1: right behind the pillar, 2.6 m from the target, line of sight blocked.
  - {id: 1, start: [0.0, 1.3, -1.5707963267948966], max_speed: 0.6, mount_height: 0.5}
  # 2 and 3: farther away, with clear views from the sides.
  - {id: 2, start: [-4.5, 1.5, -0.5], max_speed: 0.6, mount_height: 0.5}
  - {id: 3, start: [4.5, 2.5, -2.5], max_speed: 0.6, mount_height: 0.5}
