# Suite: targets entering late through entrances. Only target 1 is in the room at the start;
# targets 2, 3 and 4 appear on three doors at t = 3, 8 and 12 s (`trajectory.enter_time`) and
# walk in. Before they enter they are absent (no track, no evaluation). A good team keeps the
# spare cameras released but watching (pan sweeping at the released frame rate), finds each
# newcomer soon after its `target_entered` event (`target_found` from images), and brings a
# camera to it, while target 1 stays watched.
# The targets carry tags on all four faces, so a sweeping camera can find a newcomer from any
# side; robots 2 and 3 start looking toward the left and the top door. Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The room is 14 m x 10 m, x in [-7, 7], y in [-5, 5]; doors at x = -7 (y in [-1, 1]),
# y = 5 (x in [2, 4]) and x = 7 (y in [-3, -1]). The newcomers start on their door.

region:
  boundary: [[-7, -5], [7, -5], [7, 5], [-7, 5]]
  wall_height: 2.5
  entrances:
    - [[-7.0, -1.0], [-7.0, 1.0]]  # left door
    - [[2.0, 5.0], [4.0, 5.0]]     # top door
    - [[7.0, -3.0], [7.0, -1.0]]   # right door

camera: {width: 640, height: 480, fx: 600.0, fy: 600.0, frame_rate: 30.0}

parameters:
  d_opt: 2.0
  sigma: 0.4
  threshold: 0.5
  period: 0.5
  rate: 30.0
  duration: 22.0
  seed: 20

targets:
  # 1: in the room from the start, walking slowly along the bottom.
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0, left: 1, back: 2, right: 3}
    trajectory:
      type: waypoints
      start: [-3.0, -3.5]
      points: [[2.0, -3.0], [3.0, -1.0]]
      speed: 0.3
  # 2: enters by the left door at t = 3 s.
  - id: 2
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 4, left: 5, back: 6, right: 7}
    trajectory:
      type: waypoints
      enter_time: 3.0
      start: [-7.0, 0.0]
      points: [[-3.5, 0.5], [-2.0, 3.0]]
      speed: 0.5
  # 3: enters by the top door at t = 8 s.
  - id: 3
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 8, left: 9, back: 10, right: 11}
    trajectory:
      type: waypoints
      enter_time: 8.0
      start: [3.0, 5.0]
      points: [[3.0, 2.0], [0.5, 1.0]]
      speed: 0.5
  # 4: enters by the right door at t = 12 s, at constant velocity.
  - id: 4
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 12, left: 13, back: 14, right: 15}
    trajectory:
      type: constant_velocity
      enter_time: 12.0
      start: [7.0, -2.0]
      velocity: [-0.45, 0.1]

robots:
  - {id: 1, start: [-1.0, -1.0, -2.25], max_speed: 0.6, mount_height: 0.5}
  - {id: 2, start: [-5.0, 3.5, -2.0], max_speed: 0.6, mount_height: 0.5}
  - {id: 3, start: [5.0, 1.0, 2.03], max_speed: 0.6, mount_height: 0.5}
