# Suite: targets leaving through entrances. Target 1 walks at constant velocity out through the
# door in the right wall (leaving at t ~ 11.7 s); target 2 walks waypoints whose last point lies
# outside the room, beyond the door in the bottom wall, and leaves there (t ~ 16 s); target 3
# stays. After each `target_left` event the target is absent. A good team follows a leaving
# target to the door without driving into the wall, then drops it (releases the camera or moves
# it to target 3) instead of chasing a ghost estimate.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The room is 12 m x 8 m, x in [-6, 6], y in [-4, 4]; doors at x = 6, y in [-1, 1] and at
# y = -4, x in [1, 3].

region:
  boundary: [[-6, -4], [6, -4], [6, 4], [-6, 4]]
  wall_height: 2.5
  entrances:
    - [[6.0, -1.0], [6.0, 1.0]]    # right wall
    - [[1.0, -4.0], [3.0, -4.0]]   # bottom wall

camera: {width: 640, height: 480, fx: 600.0, fy: 600.0, frame_rate: 30.0}

parameters:
  d_opt: 2.0
  sigma: 0.4
  threshold: 0.5
  period: 0.5
  rate: 30.0
  duration: 20.0
  seed: 17

targets:
  # 1: +x along y = 0.2 at 0.6 m/s, out through the right door at x = 6 (t = 11.67 s).
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0, back: 1}
    trajectory: {type: constant_velocity, start: [-1.0, 0.2], velocity: [0.6, 0.0]}
  # 2: across the upper half, then down through the bottom door to (2, -5), 1 m outside.
  - id: 2
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 2, back: 3}
    trajectory:
      type: waypoints
      start: [-2.0, 2.5]
      points: [[2.0, 1.5], [2.0, -5.0]]
      speed: 0.6
  # 3: stays in the room, walking slowly to the upper left.
  - id: 3
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 4}
    trajectory:
      type: waypoints
      start: [-2.0, -2.5]
      points: [[-4.5, 2.0]]
      speed: 0.25

robots:
  - {id: 1, start: [3.0, 2.5, 3.141592653589793], max_speed: 0.6, mount_height: 0.5}
  - {id: 2, start: [4.0, -2.5, 2.65], max_speed: 0.6, mount_height: 0.5}
  - {id: 3, start: [-5.0, -0.5, -0.59], max_speed: 0.6, mount_height: 0.5}
