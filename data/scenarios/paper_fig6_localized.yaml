# The paper's hallway (Fig. 6, data/scenarios/paper_fig6_hallway.yaml) with robots that localize
# themselves as the paper's Millibots do (its Appendix A): each drives on its own dead reckoning,
# and every second the team leader fixes each robot's position by eq. (6) from ultrasonic ranges
# to four beacons in the corners and to four of the robots; the heading is corrected by the
# track between fixes, and four AprilTags on the south wall give a robot whose camera sees one
# its whole pose. `vantage simulate` reports the robots' errors and what localizing cost in mean
# evaluation (summary.json's `localization`). Format: docs/scenario.md#localization.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.

# The hallway: 18 m long (x in [-8, 10]) and 6 m wide (y in [-2, 4]).
region:
  boundary: [[-8, -2], [10, -2], [10, 4], [-8, 4]]
  wall_height: 2.5  # m, for rendering

# The robots' cameras: 640 x 480 px, fx = fy = 600 px.
camera:
  width: 640
  height: 480
  fx: 600.0
  fy: 600.0
  frame_rate: 30.0  # Hz

parameters:
  d_opt: 2.0      # m
  sigma: 0.4      # m
  threshold: 0.5
  period: 0.25    # s, the scheduling period dT
  rate: 30.0      # Hz
  duration: 15.0  # s
  seed: 1

# People-sized boxes with 0.2 m tag36h11 tags at the cameras' height (0.5 m) on the front and on
# the left side (which faces the robots' wall while they walk +x); they face their direction of
# travel. A front and a side tag together also remove the single tag's head-on ambiguity.
targets:
  - id: 1
    body: {shape: box, length: 0.3, width: 0.5, height: 1.7}
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0, left: 2}
    trajectory: {type: constant_velocity, start: [-6.0, 0.0], velocity: [0.6, 0.0]}
  - id: 2
    body: {shape: box, length: 0.3, width: 0.5, height: 1.7}
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 1, left: 3}
    trajectory: {type: constant_velocity, start: [-5.5, 0.3], velocity: [0.3, 0.0]}

# Eight holonomic robots every 2 m along y = 3, x = -6, -4, ..., 8, bases facing -y
# (theta = -pi/2) so that with the pan at 0 the cameras look across the hallway.
robots:
  - id: 1
    start: [-6.0, 3.0, -1.5707963267948966]
    kinematics: holonomic
    max_speed: 0.6
    mount_height: 0.5
  - id: 2
    start: [-4.0, 3.0, -1.5707963267948966]
    kinematics: holonomic
    max_speed: 0.6
    mount_height: 0.5
  - id: 3
    start: [-2.0, 3.0, -1.5707963267948966]
    kinematics: holonomic
    max_speed: 0.6
    mount_height: 0.5
  - id: 4
    start: [0.0, 3.0, -1.5707963267948966]
    kinematics: holonomic
    max_speed: 0.6
    mount_height: 0.5
  - id: 5
    start: [2.0, 3.0, -1.5707963267948966]
    kinematics: holonomic
    max_speed: 0.6
    mount_height: 0.5
  - id: 6
    start: [4.0, 3.0, -1.5707963267948966]
    kinematics: holonomic
    max_speed: 0.6
    mount_height: 0.5
  - id: 7
    start: [6.0, 3.0, -1.5707963267948966]
    kinematics: holonomic
    max_speed: 0.6
    mount_height: 0.5
  - id: 8
    start: [8.0, 3.0, -1.5707963267948966]
    kinematics: holonomic
    max_speed: 0.6
    mount_height: 0.5

localization:
  period: 1.0  # s between fixes
  odometry: {translation_sigma: 0.02, heading_sigma_per_metre: 0.01, heading_sigma_per_radian: 0.02}
  ranging: {sigma: 0.02, pings: 3, max_range: 8}
  beacons:
    - {name: south-west, position: [-7.5, -1.5]}
    - {name: north-west, position: [-7.5, 3.5]}
    - {name: south-east, position: [9.5, -1.5]}
    - {name: north-east, position: [9.5, 3.5]}
  beacon_robots: [2, 4, 6, 8]
  heading: track
  wall_tags:  # on the south wall (y = -2), facing into the hallway (+y)
    - {name: south 1, id: 30, size: 0.3, position: [-6, -1.98], facing: 1.5708, height: 1.2}
    - {name: south 2, id: 31, size: 0.3, position: [-2, -1.98], facing: 1.5708, height: 1.2}
    - {name: south 3, id: 32, size: 0.3, position: [2, -1.98], facing: 1.5708, height: 1.2}
    - {name: south 4, id: 33, size: 0.3, position: [6, -1.98], facing: 1.5708, height: 1.2}
