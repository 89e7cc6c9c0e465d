# Simulated Logitech C920 at 1280x720: 3.67 mm lens, 4.80 mm sensor width (thesis 2.4.2),
# ideal pinhole, no distortion. Made by CameraModel.from_sensor_geometry().save_yaml().
image_width: 1280
image_height: 720
camera_name: c920_sim
camera_matrix:
  rows: 3
  cols: 3
  data: [978.6666666666666, 0.0, 640.0, 0.0, 978.6666666666666, 360.0, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.0, 0.0, 0.0, 0.0, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [978.6666666666666, 0.0, 640.0, 0.0, 0.0, 978.6666666666666, 360.0, 0.0, 0.0,
    0.0, 1.0, 0.0]
