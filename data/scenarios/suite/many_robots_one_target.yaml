# Suite: many robots and one target. Eight robots stand round a 12 m x 12 m room and one target
# walks a winding path through the middle. One camera is enough almost all of the time. A good
# team uses one camera (camera_count 1), releases the other seven, hands the target over only
# when another robot is clearly better placed (a handful of handoffs, no ping-pong) and keeps
# the total distance driven low.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The room is x in [-6, 6], y in [-6, 6], no obstacles.

region:
  boundary: [[-6, -6], [6, -6], [6, 6], [-6, 6]]
  wall_height: 2.5

camera: {width: 640, height: 480, fx: 600.0, fy: 600.0, frame_rate: 30.0}

parameters:
  d_opt: 2.0
  sigma: 0.4
  threshold: 0.5
  period: 0.5
  rate: 30.0
  duration: 22.0
  seed: 44

targets:
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0, left: 1, right: 2}
    trajectory:
      type: waypoints
      start: [-4.0, -3.0]
      points: [[0.0, -3.5], [3.0, 0.0], [0.0, 3.0], [-3.0, 0.5], [-1.0, -1.5]]
      speed: 0.5

# Eight robots on a ring of radius ~5 m, facing the middle; robot 7 looks at the target's start.
# Robot 6 stands 1.2 m behind that start, out of the target's way: on the ring it would stand
# 0.1 m from contact on the target's first leg, which no robot can dodge at 1 m/s^2.
robots:
  - {id: 1, start: [5.0, 0.0, 3.141592653589793], max_speed: 0.6, mount_height: 0.5}
  - {id: 2, start: [3.5, 3.5, -2.356194490192345], max_speed: 0.6, mount_height: 0.5}
  - {id: 3, start: [0.0, 5.0, -1.5707963267948966], max_speed: 0.6, mount_height: 0.5}
  - {id: 4, start: [-3.5, 3.5, -0.7853981633974483], max_speed: 0.6, mount_height: 0.5}
  - {id: 5, start: [-5.0, 0.0, 0.0], max_speed: 0.6, mount_height: 0.5}
  - {id: 6, start: [-4.2, -4.2, 0.7853981633974483], max_speed: 0.6, mount_height: 0.5}
  - {id: 7, start: [0.0, -5.0, 2.68], max_speed: 0.6, mount_height: 0.5}
  - {id: 8, start: [3.5, -3.5, 2.356194490192345], max_speed: 0.6, mount_height: 0.5}
