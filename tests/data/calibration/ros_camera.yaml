image_width: 752
image_height: 480
camera_name: narrow_stereo
camera_matrix:
  rows: 3
  cols: 3
  data: [431.1245, 0, 375.8541, 0, 432.6512, 239.1029, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.300945, 0.09142, -0.000211, 0.000349, -0.012]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [360.4, 0, 380.1, 0, 0, 393.5, 240.3, 0, 0, 0, 1, 0]
