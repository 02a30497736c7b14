# An example scenario (format: docs/scenario.md): a 10 m x 8 m room with a pillar, a wall segment
# and an L-shaped shelf, one 640 x 480 camera model and the paper's operation parameters.
#
# Try it with two targets, one at the origin facing +y and one at (1.5, 0.5) facing 2.2 rad:
#
#   vantage placement --scenario data/placement/obstacles.yaml \
#       --target 0,0,1.5708 --target 1.5,0.5,2.2
#
# Both targets' ideal frontal camera positions (2 m in front of them) fall inside the pillar, so
# the optimum has to move around it.
#
# Coordinates are in the world frame W: x, y on the floor in metres, angles in radians
# counter-clockwise from +x. Polygons are lists of [x, y] vertices in order (either direction),
# not repeating the first vertex at the end.

# The region S: where cameras and targets may be. Its walls block the line of sight.
region:
  # Outer boundary (m): the room, x in [-5, 5], y in [-4, 4].
  boundary: [[-5, -4], [5, -4], [5, 4], [-5, 4]]
  # Obstacles: cameras cannot stand in them and they block the line of sight. Each lies inside
  # the boundary; `height` (m, > 0, default 1) is only used for drawing.
  obstacles:
    # A 1 m x 1 m pillar centred at (0, 2): right in front of the target at the origin facing +y.
    - polygon: [[-0.5, 1.5], [0.5, 1.5], [0.5, 2.5], [-0.5, 2.5]]
      height: 2.5
    # A free-standing wall segment 2 m long and 0.1 m thick along y = -1.5.
    - polygon: [[-4.0, -1.55], [-2.0, -1.55], [-2.0, -1.45], [-4.0, -1.45]]
      height: 2.0
    # An L-shaped (non-convex) shelf in the lower-right corner: 2 m along the x axis, 2 m along y,
    # 0.5 m deep.
    - polygon: [[2.0, -3.0], [4.0, -3.0], [4.0, -2.5], [2.5, -2.5], [2.5, -1.0], [2.0, -1.0]]
      height: 1.8

# The cameras' pinhole intrinsics. width, height, fx, fy are required; cx, cy default to the
# image centre ((width - 1) / 2, (height - 1) / 2). The horizontal field of view
# 2 atan(320 / 600) = 0.98 rad becomes the FOV term of the evaluation.
camera:
  width: 640   # image width (px, integer > 0)
  height: 480  # image height (px, integer > 0)
  fx: 600.0    # focal length along u (px, > 0)
  fy: 600.0    # focal length along v (px, > 0)
  # cx: 319.5  # principal point u (px), pixel-centre convention; default (width - 1) / 2
  # cy: 239.5  # principal point v (px); default (height - 1) / 2

# The operation parameters of the paper (section IV).
parameters:
  d_opt: 2.0       # optimal camera-target distance (m, > 0), eq. (1)
  sigma: 0.4       # distance tolerance (m, > 0), eq. (1): smaller makes the optimum sharper
  view_angle: 0.0  # desired viewing angle (rad) counter-clockwise from the target's facing
                   # direction: 0 is the frontal view, 1.5708 the left profile
  threshold: 0.5   # evaluation in [0, 1] below which more cameras are scheduled
