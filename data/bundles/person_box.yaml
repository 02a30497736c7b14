# The tags of the evaluation's person body: a box 0.3 m deep (along G's x, the facing) and 0.5 m
# wide (along G's y), 1.7 m tall, with three 0.2 m tag36h11 tags centred 1.2 m above the floor on
# its front, left and right faces. Each tag's face stands 1 mm outside the box (as the renderer
# draws it), hence the distances 0.15 + 0.001 and 0.25 + 0.001. Format: docs/bundles.md.
bundles:
  - target: 1
    name: person
    family: tag36h11
    size: 0.2            # m, across the black border; every tag's default
    tags:
      - {id: 0, face: front, distance: 0.151, height: 1.2}
      - {id: 1, face: left, distance: 0.251, height: 1.2}
      - {id: 2, face: right, distance: 0.251, height: 1.2}
