# The paper's first simulation (Navarro-Serment, Dolan and Khosla, Figs. 4 and 5): two objects
# moving at constant but different velocities and two holonomic camera robots. Format:
# docs/scenario.md.
#
# For the first 5 s no single camera position gives both objects a frontal view above the
# threshold, so each gets its own camera; afterwards, in the paper (which ignores the field of
# view), one camera can hold both and the other is released. That joint optimum lies between the
# two objects, which face 52 degrees apart: a real camera there would need a ~130 degree field of
# view to see both, so with this scenario's 56 degree camera (and in `vantage simulate`) both
# cameras stay on; `vantage placement --fov 0` and the kinematic scheduler tests show the paper's
# switch. The state at t = 0 is also data/schedule/paper_fig5_start.json.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.

# The region S: a 16 m x 16 m floor with no obstacles (the paper's Fig. 4 axes).
region:
  boundary: [[-8, -4], [8, -4], [8, 12], [-8, 12]]
  wall_height: 2.5  # m, for rendering

# The robots' cameras: 640 x 480 px, fx = fy = 600 px (a 0.98 rad horizontal field of view),
# principal point at the image centre.
camera:
  width: 640
  height: 480
  fx: 600.0
  fy: 600.0
  frame_rate: 30.0  # Hz

# The paper's parameters: d_opt = 2 m, sigma = 0.4 m, threshold 0.5, and the simulation's.
parameters:
  d_opt: 2.0       # m
  sigma: 0.4       # m
  view_angle: 0.0  # frontal views
  threshold: 0.5
  period: 0.25     # s, the scheduling period dT
  rate: 30.0       # Hz, world steps per second
  duration: 10.0   # s
  seed: 1

# Two people-sized boxes (0.3 m deep, 0.5 m wide, 1.7 m tall), each with a 0.2 m tag36h11 tag on
# its front at 0.5 m, the cameras' mount height, so the tags are seen level. They face their
# direction of travel.
targets:
  - id: 1
    body: {shape: box, length: 0.3, width: 0.5, height: 1.7}
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0}
    trajectory:
      type: constant_velocity
      start: [-4.0, 0.0]
      # 0.5 m/s at 1.0 rad: 0.5 (cos 1.0, sin 1.0)
      velocity: [0.2701511529340699, 0.42073549240394825]
  - id: 2
    body: {shape: box, length: 0.3, width: 0.5, height: 1.7}
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 1}
    trajectory:
      type: constant_velocity
      start: [2.0, 0.0]
      # 0.25 m/s at 1.9 rad: 0.25 (cos 1.9, sin 1.9)
      velocity: [-0.08082239171587584, 0.23657502192185362]

# Two holonomic camera robots (the squares of Fig. 4), 0.6 m/s, camera 0.5 m above the floor;
# battery and pan head at their defaults. The bases face -y, toward the targets' start (the paper
# assumes the targets are already being estimated): camera 1 sees object 2 and camera 2 sees
# object 1 from the first frame.
robots:
  - id: 1
    start: [1.5, 2.5, -1.5707963267948966]  # x (m), y (m), base heading (rad)
    kinematics: holonomic
    max_speed: 0.6        # m/s
    mount_height: 0.5     # m
  - id: 2
    start: [-3.5, 2.0, -1.5707963267948966]
    kinematics: holonomic
    max_speed: 0.6
    mount_height: 0.5
