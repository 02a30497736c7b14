# Suite: robots starting bunched in a corner. Four robots stand 0.8 m apart (their 0.3 m discs
# just clear of each other) in the lower left corner; three targets walk 6 to 8 m away, facing
# about toward the corner (so the cameras can find them). Every robot's shortest path leaves the corner the same way. A good team sends out only
# as many robots as it needs, fans them out without `contact` events or jams at the corner, and
# reaches the first frontal views quickly.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The room is 14 m x 10 m, x in [-7, 7], y in [-5, 5], no obstacles; the corner is (-7, -5).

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
  seed: 43

targets:
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0}
    trajectory: {type: constant_velocity, start: [-1.0, 2.0], velocity: [-0.2, -0.1]}
  - id: 2
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 1}
    trajectory:
      type: waypoints
      start: [2.0, -3.0]
      points: [[-1.0, -3.0], [0.0, 2.5]]
      speed: 0.4
  - id: 3
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 2}
    trajectory:
      type: random
      start: [0.0, -1.0]
      speed: 0.3
      heading: 3.141592653589793
      manoeuvre_index: 0.4

# A 2 x 2 block in the corner, facing into the room (45 degrees; robot 4 toward target 2).
robots:
  - {id: 1, start: [-6.4, -4.4, 0.7853981633974483], max_speed: 0.6, mount_height: 0.5}
  - {id: 2, start: [-5.6, -4.4, 0.7853981633974483], max_speed: 0.6, mount_height: 0.5}
  - {id: 3, start: [-6.4, -3.6, 0.7853981633974483], max_speed: 0.6, mount_height: 0.5}
  - {id: 4, start: [-5.6, -3.6, 0.08], max_speed: 0.6, mount_height: 0.5}
