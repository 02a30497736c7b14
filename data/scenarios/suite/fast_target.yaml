# Suite: a target faster than the robots. Target 1 runs a lap of the hall at 0.95 m/s and target
# 2 crosses it at 0.9 m/s; every robot is limited to 0.6 m/s, so no single robot can stay at the
# frontal view point of a runner. A good team relays: robots spread along the path take the
# target over as it comes their way (handoffs ahead of it) instead of one robot chasing and
# falling behind.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The hall is 20 m x 12 m, x in [-10, 10], y in [-6, 6], no obstacles.

region:
  boundary: [[-10, -6], [10, -6], [10, 6], [-10, 6]]
  wall_height: 3.0

camera: {width: 640, height: 480, fx: 600.0, fy: 600.0, frame_rate: 30.0}

parameters:
  d_opt: 2.0
  sigma: 0.4
  threshold: 0.5
  period: 0.25
  rate: 30.0
  duration: 20.0
  seed: 15

targets:
  # 1: a rectangular lap, counter-clockwise, at 0.95 m/s (it covers 19 m of the 31.5 m lap).
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0, back: 1}
    trajectory:
      type: waypoints
      start: [-6.0, -3.0]
      points: [[6.0, -3.0], [6.0, 1.0], [-6.0, 1.0], [-6.0, -2.5]]
      speed: 0.95
  # 2: straight across the hall diagonally, at 0.9 m/s.
  - id: 2
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 2, back: 3}
    trajectory: {type: constant_velocity, start: [-8.0, 4.5], velocity: [0.85, -0.3]}

# Four robots, 0.6 m/s, two along each long wall; robots 1 and 3 look at the targets' starts.
robots:
  - {id: 1, start: [-4.0, -5.0, 2.36], max_speed: 0.6, mount_height: 0.5}
  - {id: 2, start: [4.0, -5.0, 1.5707963267948966], max_speed: 0.6, mount_height: 0.5}
  - {id: 3, start: [-4.0, 5.0, -3.02], max_speed: 0.6, mount_height: 0.5}
  - {id: 4, start: [4.0, 5.0, -1.5707963267948966], max_speed: 0.6, mount_height: 0.5}
