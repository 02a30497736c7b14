# Suite: stop-and-go. Target 1 walks +x in bursts with pauses of 2 s, 1 s and 3 s between them
# (each pause is a 0.05 m leg at a very slow speed, so it keeps its facing); target 2 walks back
# and forth along a line, turning round (its facing flips by pi) every 4 to 6 s. A tracker that
# assumes constant velocity over- and under-shoots at every stop and start. A good team keeps
# each view frontal through the stops without the cameras overshooting, and swings round (or
# hands over) when target 2 turns, with no handoff ping-pong.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The room is 12 m x 8 m, x in [-6, 6], y in [-4, 4], no obstacles.

region:
  boundary: [[-6, -4], [6, -4], [6, 4], [-6, 4]]
  wall_height: 2.5

camera: {width: 640, height: 480, fx: 600.0, fy: 600.0, frame_rate: 30.0}

parameters:
  d_opt: 2.0
  sigma: 0.4
  threshold: 0.5
  period: 0.5
  rate: 30.0
  duration: 22.0
  seed: 21

targets:
  # 1: go 4 s, pause 2 s, go 3.9 s, pause 1 s, go 3.25 s, pause 3 s, go 3.9 s (21 s in all).
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0}
    trajectory:
      type: waypoints
      start: [-5.0, -1.5]
      points: [[-3.0, -1.5], [-2.95, -1.5], [-1.0, -1.5], [-0.95, -1.5],
               [1.0, -1.5], [1.05, -1.5], [3.0, -1.5]]
      speeds: [0.5, 0.025, 0.5, 0.05, 0.6, 0.016667, 0.5]  # m/s; 0.05 m legs are the pauses
  # 2: back and forth along y = 2: 3 m -x, 2.5 m +x, 3 m -x, 2 m +x at 0.5 m/s.
  - id: 2
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 1}
    trajectory:
      type: waypoints
      start: [2.0, 2.0]
      points: [[-1.0, 2.0], [1.5, 2.0], [-1.5, 2.0], [0.5, 2.0]]
      speed: 0.5

robots:
  - {id: 1, start: [-1.5, -3.5, 2.62], max_speed: 0.6, mount_height: 0.5}
  - {id: 2, start: [-3.0, 3.0, 0.0], max_speed: 0.6, mount_height: 0.5}
