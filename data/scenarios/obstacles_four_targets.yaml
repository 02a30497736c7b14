# Four targets with different motion models in a furnished 16 m x 12 m room, four camera robots
# and mildly degraded images: the simulator's general test bed. Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.

# The room, x in [-8, 8] and y in [-6, 6], with two doors, a pillar, a partition wall, a table
# and an L-shaped shelf. Obstacles block robots, targets and the line of sight; their heights
# are drawn by the renderer.
region:
  boundary: [[-8, -6], [8, -6], [8, 6], [-8, 6]]
  wall_height: 2.8  # m
  obstacles:
    # A 0.8 m square pillar in the middle of the room.
    - polygon: [[-0.4, -0.4], [0.4, -0.4], [0.4, 0.4], [-0.4, 0.4]]
      height: 2.8
    # A partition wall 4 m long and 0.2 m thick along y = 2.5.
    - polygon: [[-6.0, 2.4], [-2.0, 2.4], [-2.0, 2.6], [-6.0, 2.6]]
      height: 2.0
    # A 1.6 m x 0.8 m table, low enough to see tags over when they are high.
    - polygon: [[3.2, -3.4], [4.8, -3.4], [4.8, -2.6], [3.2, -2.6]]
      height: 0.75
    # An L-shaped (non-convex) shelf in the upper-right corner.
    - polygon: [[5.0, 5.5], [7.5, 5.5], [7.5, 3.0], [7.0, 3.0], [7.0, 5.0], [5.0, 5.0]]
      height: 1.8
  # Doors: segments on the boundary where targets may come in or go out.
  entrances:
    - [[-8.0, -1.0], [-8.0, 1.0]]  # a 2 m door in the left wall
    - [[2.0, -6.0], [3.5, -6.0]]   # a 1.5 m door in the bottom wall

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
  period: 0.5     # s, the scheduling period dT
  rate: 30.0      # Hz
  duration: 30.0  # s
  seed: 7         # seeds target 3's random walk and the image noise

# Mild sensor noise and a little defocus and motion blur.
degradations:
  noise_sigma: 2.0        # grey levels (0-255)
  defocus_sigma_px: 0.5   # px
  exposure_time: 0.0      # s; motion blur off: see tests/data/golden/README
  gain: 1.0

targets:
  # 1: constant velocity, diagonally up the room below the pillar and above the table.
  - id: 1
    body: {shape: box, length: 0.3, width: 0.5, height: 1.7}
    tags: {family: tag36h11, size: 0.2, height: 1.2, front: 0}
    trajectory: {type: constant_velocity, start: [-6.0, -4.0], velocity: [0.4, 0.1]}

  # 2: waypoints, along the top of the partition wall, down, across and up again, each leg at its
  # own speed; it stops at the last point, facing its last leg (+y).
  - id: 2
    body: {shape: box, length: 0.3, width: 0.5, height: 1.7}
    tags: {family: tag36h11, size: 0.2, height: 1.2, front: 1}
    trajectory:
      type: waypoints
      start: [-5.0, 4.0]
      points: [[-1.0, 4.0], [-1.0, 1.5], [3.0, 1.5], [3.0, 4.0]]
      speeds: [0.5, 0.4, 0.6, 0.3]  # m/s, one per leg

  # 3: a random walk at 0.4 m/s with manoeuvring index 0.3 rad/s^0.5, turning back at walls and
  # obstacles; reproducible from parameters.seed.
  - id: 3
    body: {shape: box, length: 0.3, width: 0.5, height: 1.7}
    tags: {family: tag36h11, size: 0.2, height: 1.2, front: 2}
    trajectory:
      type: random
      start: [2.0, -1.0]
      speed: 0.4            # m/s
      heading: 0.0          # rad, initially +x
      manoeuvre_index: 0.3  # rad/s^0.5

  # 4: a person (a 0.5 m cylinder) with tags all round, walking sideways: moving +y while facing
  # -x (a fixed facing), so cameras see its front, side or back.
  - id: 4
    body: {shape: cylinder, width: 0.5, height: 1.7}
    tags: {family: tag36h11, size: 0.16, height: 1.3, front: 3, left: 4, back: 5, right: 6}
    trajectory: {type: constant_velocity, start: [6.5, -4.5], velocity: [0.0, 0.2]}
    facing: 3.141592653589793  # rad, -x

robots:
  # Holonomic robots on the four sides of the room, and one unicycle.
  - id: 1
    start: [-7.0, 0.0, 0.0]
    kinematics: holonomic
    max_speed: 0.6
    max_acceleration: 1.0
    mount_height: 1.2
  - id: 2
    start: [0.0, -5.0, 1.5707963267948966]
    kinematics: holonomic
    max_speed: 0.6
    mount_height: 1.2
    battery: {capacity: 1500, charge: 1200}  # J; a part-used battery
  - id: 3
    start: [7.0, 0.0, 3.141592653589793]
    kinematics: unicycle
    max_speed: 0.5
    max_acceleration: 0.8
    max_turn_rate: 1.5
    mount_height: 1.2
    # A pan head that turns only +-2.5 rad, slowly.
    pan: {start: 0.0, min: -2.5, max: 2.5, max_rate: 1.0}
  - id: 4
    start: [0.0, 5.0, -1.5707963267948966]
    kinematics: holonomic
    max_speed: 0.6
    mount_height: 1.2
    battery:
      capacity: 2000     # J
      per_metre: 25.0    # J/m
      per_radian: 0.5    # J/rad
      idle_power: 0.2    # W
      camera_power: 1.0  # W
