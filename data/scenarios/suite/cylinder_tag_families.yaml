# Suite: cylinder bodies and other tag families. Five people-sized cylinders (0.5 m across), each
# with four tags all round in its own AprilTag family: tag25h9, tag16h5, tagStandard41h12,
# tagCircle21h7 and tag36h11 (one detector per family; ids 0 to 3 in each family, so the same id
# means different targets in different families). tagCircle49h12, tagStandard52h13 and
# tagCustom48h12 are left out: the reader accepts them, but vantage simulate's detectors refuse
# their decode tables at max_hamming 2 (exit 2). A cylinder's tags stand tangent to it,
# so side and back views still give a pose. A good team's estimates are as good as with tag36h11
# boxes (no confusion between families, no false detections from the small tag16h5 codes), and
# it uses the side tags to keep tracks while the fronts turn away.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The room is 14 m x 10 m, x in [-7, 7], y in [-5, 5], no obstacles.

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
  seed: 50

# Tag sizes are the width at the black border; the printed tags (0.25 to 0.36 m) fit the
# 0.5 m faces.
targets:
  - id: 1
    body: {shape: cylinder, width: 0.5, height: 1.7}
    tags: {family: tag25h9, size: 0.2, height: 0.5, front: 0, left: 1, back: 2, right: 3}
    trajectory:
      type: waypoints
      start: [-5.0, -3.0]
      points: [[-1.0, -3.0], [-1.0, 0.0]]
      speed: 0.4
  - id: 2
    body: {shape: cylinder, width: 0.5, height: 1.7}
    tags: {family: tag16h5, size: 0.2, height: 0.5, front: 0, left: 1, back: 2, right: 3}
    trajectory: {type: random, start: [3.0, -2.5], speed: 0.3, heading: 2.5, manoeuvre_index: 0.5}
  - id: 3
    body: {shape: cylinder, width: 0.5, height: 1.7}
    tags: {family: tagStandard41h12, size: 0.2, height: 0.5, front: 0, left: 1, back: 2, right: 3}
    trajectory: {type: constant_velocity, start: [5.0, 3.5], velocity: [-0.3, -0.05]}
  - id: 4
    body: {shape: cylinder, width: 0.5, height: 1.7}
    tags: {family: tagCircle21h7, size: 0.2, height: 0.5, front: 0, left: 1, back: 2, right: 3}
    trajectory:
      type: waypoints
      start: [-5.0, 3.0]
      points: [[-2.0, 1.5], [-4.0, 0.5]]
      speed: 0.3
    facing: 0.0  # walks sideways and back while facing +x
  - id: 5
    body: {shape: cylinder, width: 0.5, height: 1.7}
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0, left: 1, back: 2, right: 3}
    trajectory: {type: constant_velocity, start: [1.0, 2.0], velocity: [0.0, 0.0]}
    facing: -1.5707963267948966  # standing, facing -y

robots:
  - {id: 1, start: [-3.0, -0.5, -2.25], max_speed: 0.6, mount_height: 0.5}
  - {id: 2, start: [5.5, -4.0, 2.5], max_speed: 0.6, mount_height: 0.5}
  - {id: 3, start: [1.0, -0.5, 0.79], max_speed: 0.6, mount_height: 0.5}
  - {id: 4, start: [-5.5, 0.0, 1.41], max_speed: 0.6, mount_height: 0.5}
