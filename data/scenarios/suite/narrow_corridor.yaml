# Suite: a narrow corridor. Two blocks leave a corridor 1.8 m wide and 8 m long between two open
# ends of a hall; target 1 walks through it along its centre line, +x at 0.55 m/s (in it from
# t ~ 3.6 s to ~ 18 s). The frontal view point, 2 m ahead of the target, lies in the corridor,
# so a good camera backs through the corridor ahead of the target (or watches along it from the
# far end) without scraping the walls (`blocked` events) or meeting another robot in it; the
# other robots should stay out of the way.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The hall is 18 m x 8 m, x in [-9, 9], y in [-4, 4]; the corridor is x in [-4, 4],
# y in [-0.9, 0.9], between blocks that reach the hall's walls.

region:
  boundary: [[-9, -4], [9, -4], [9, 4], [-9, 4]]
  wall_height: 2.5
  obstacles:
    - polygon: [[-4.0, 0.9], [4.0, 0.9], [4.0, 4.0], [-4.0, 4.0]]     # upper block
      height: 2.5
    - polygon: [[-4.0, -4.0], [4.0, -4.0], [4.0, -0.9], [-4.0, -0.9]]  # lower block
      height: 2.5

camera: {width: 640, height: 480, fx: 600.0, fy: 600.0, frame_rate: 30.0}

parameters:
  d_opt: 2.0
  sigma: 0.4
  threshold: 0.5
  period: 0.5
  rate: 30.0
  duration: 22.0
  seed: 19

targets:
  # 1: through the corridor from the left end to the right end. Front and back tags.
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0, back: 1}
    trajectory:
      type: waypoints
      start: [-6.0, 0.0]
      points: [[5.5, 0.0], [6.5, 2.0]]
      speeds: [0.55, 0.4]

robots:
  # 1: at the left end, ahead of the target (it must back into the corridor).
  - {id: 1, start: [-5.0, -1.5, 2.2], max_speed: 0.6, mount_height: 0.5}
  # 2, 3: at the right end, one beside the corridor's mouth, one in the far corner.
  - {id: 2, start: [6.0, -1.5, 3.141592653589793], max_speed: 0.6, mount_height: 0.5}
  - {id: 3, start: [8.0, 3.0, 3.141592653589793], max_speed: 0.6, mount_height: 0.5}
