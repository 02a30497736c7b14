# Suite: a target walks to a wall and stops facing it. Target 1 walks up the room, turns, and
# stops 0.5 m from the upper wall (y = 4) at t ~ 13.5 s; its facing is fixed at +y (toward that
# wall) for the whole run, so on its first leg it walks half sideways. Once it stands at the wall
# its frontal view point, d_opt = 2 m in front of it, lies outside the room: no camera can reach
# the optimum. A good team keeps the camera at the best reachable oblique view (close to the wall,
# off to the side, tag still in view) rather than pushing into the wall or giving the target up;
# target 2 walks across the lower half so the second robot stays busy.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The room is 12 m x 8 m, x in [-6, 6], y in [-4, 4]; the wall it faces is y = 4.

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
  duration: 20.0
  seed: 12

targets:
  # 1: diagonal, then straight up to (1, 3.5), 0.5 m short of the wall, where it stops. Front tag
  # only, so once it is at the wall only oblique views of that tag exist.
  - id: 1
    body: {shape: box, length: 0.3, width: 0.5, height: 1.7}
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0}
    trajectory:
      type: waypoints
      start: [-2.0, -2.0]
      points: [[1.0, 1.0], [1.0, 3.5]]
      speed: 0.5
    facing: 1.5707963267948966  # rad, +y: toward the wall, always
  # 2: walks -x across the lower half, facing its direction of travel.
  - id: 2
    body: {shape: box, length: 0.3, width: 0.5, height: 1.7}
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 1}
    trajectory: {type: constant_velocity, start: [3.0, -2.5], velocity: [-0.35, 0.0]}

robots:
  - {id: 1, start: [-1.0, 2.0, -1.5707963267948966], max_speed: 0.6, mount_height: 0.5}
  - {id: 2, start: [-3.0, -0.5, -0.32], max_speed: 0.6, mount_height: 0.5}
