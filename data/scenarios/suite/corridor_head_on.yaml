# Suite: two targets meet head-on in a narrow corridor. A corridor 1.6 m wide and 8 m long joins
# two open ends; target 1 walks through it +x and target 2 -x, both at 0.45 m/s, passing each
# other near its middle at t ~ 10 s (0.5 m apart across). Each frontal view point lies 2 m ahead
# of its target in the corridor, right where the other target and its camera come from. A good
# team does not put two robots nose to nose in the corridor (no `contact` or `blocked` storm):
# it watches along the corridor from its ends, or lets each camera back out of the corridor
# ahead of its target, accepting lower evaluations while the targets overlap.
# Format: docs/scenario.md.
#
# World frame W: x, y on the floor in metres; angles in radians counter-clockwise from +x.
# The hall is 18 m x 8 m, x in [-9, 9], y in [-4, 4]; the corridor is x in [-4, 4],
# y in [-0.8, 0.8].

region:
  boundary: [[-9, -4], [9, -4], [9, 4], [-9, 4]]
  wall_height: 2.5
  obstacles:
    - polygon: [[-4.0, 0.8], [4.0, 0.8], [4.0, 4.0], [-4.0, 4.0]]
      height: 2.5
    - polygon: [[-4.0, -4.0], [4.0, -4.0], [4.0, -0.8], [-4.0, -0.8]]
      height: 2.5

camera: {width: 640, height: 480, fx: 600.0, fy: 600.0, frame_rate: 30.0}

parameters:
  d_opt: 2.0
  sigma: 0.4
  threshold: 0.5
  period: 0.5
  rate: 30.0
  duration: 20.0
  seed: 52

targets:
  - id: 1
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 0, back: 1}
    trajectory:
      type: waypoints
      start: [-4.5, 0.25]
      points: [[4.5, 0.25], [5.5, 2.0]]
      speed: 0.45
  - id: 2
    tags: {family: tag36h11, size: 0.2, height: 0.5, front: 2, back: 3}
    trajectory:
      type: waypoints
      start: [4.5, -0.25]
      points: [[-4.5, -0.25], [-5.5, -2.0]]
      speed: 0.45

# Bases turned toward the targets' starts so the cameras see them (their back or side tags).
robots:
  - {id: 1, start: [-6.5, 2.5, -0.84], max_speed: 0.6, mount_height: 0.5}
  - {id: 2, start: [6.5, -2.5, 2.3], max_speed: 0.6, mount_height: 0.5}
  - {id: 3, start: [6.5, 2.5, -2.19], max_speed: 0.6, mount_height: 0.5}
