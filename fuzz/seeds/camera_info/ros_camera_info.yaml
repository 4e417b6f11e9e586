image_width: 512
image_height: 424
camera_name: kinect2_ir
camera_matrix:
  rows: 3
  cols: 3
  data: [366.38, 0, 255.65, 0, 367.14, 203.98, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.0952, -0.2830, 0.0001, -0.0005, 0.1052]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [366.38, 0, 255.65, 0, 0, 367.14, 203.98, 0, 0, 0, 1, 0]
