# Suite: targets passing through the room, door to door. The room is empty at first. Target 1
# enters by the left door at t = 2 s and leaves by the right door (its waypoints' last point lies
# outside, beyond the door) at t ~ 17.7 s; target 2 enters by the bottom door at t = 6 s and
# leaves by the left door at constant velocity at t ~ 20 s; target 3 enters by the right door at
# t = 10 s and stays. Each has a `target_entered` event and 1 and 2 a `target_left` one. A good
# team wakes released cameras for the newcomers, follows each across, lets it go at its door,
# and has no camera chasing a target that has left.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The room is 12 m x 8 m, x in [-6, 6], y in [-4, 4]; doors at x = -6 (y in [-1, 1]),
# x = 6 (y in [0, 2]) and y = -4 (x in [-1, 1]).

region:
  boundary: [[-6, -4], [6, -4], [6, 4], [-6, 4]]
  wall_height: 2.5
  entrances:
    - [[-6.0, -1.0], [-6.0, 1.0]]  # left door
    - [[6.0, 0.0], [6.0, 2.0]]     # right door
    - [[-1.0, -4.0], [1.0, -4.0]]  # bottom door

camera: {width: 640, height: 480, fx: 600.0, fy: 600.0, frame_rate: 30.0}

parameters:
  d_opt: 2.0
  sigma: 0.4
  threshold: 0.5
  period: 0.5
  rate: 30.0
  duration: 22.0
  seed: 53

targets:
  # 1: in at the left door at t = 2 s, across the upper half, out at the right door to (7, 1).
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0, back: 1}
    trajectory:
      type: waypoints
      enter_time: 2.0
      start: [-6.0, 0.0]
      points: [[-2.0, 2.0], [3.0, 2.0], [7.0, 1.0]]
      speed: 0.8
  # 2: in at the bottom door at t = 6 s, at constant velocity up and to the left, out at the left
  #    door (x = -6 at t ~ 20 s).
  - id: 2
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 2, back: 3}
    trajectory:
      type: constant_velocity
      enter_time: 6.0
      start: [0.0, -4.0]
      velocity: [-0.43, 0.28]
  # 3: in at the right door at t = 10 s, walks in and stops.
  - id: 3
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 4, back: 5}
    trajectory:
      type: waypoints
      enter_time: 10.0
      start: [6.0, 1.0]
      points: [[2.0, -1.5]]
      speed: 0.4

robots:
  - {id: 1, start: [-3.0, -2.5, 1.5707963267948966], max_speed: 0.6, mount_height: 0.5}
  - {id: 2, start: [3.0, -2.5, 1.5707963267948966], max_speed: 0.6, mount_height: 0.5}
