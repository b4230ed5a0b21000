%YAML:1.0
---
# Example camera calibration (OpenCV FileStorage YAML; ROS camera_info YAML works too): the
# reference camera, 752x480, fx = fy = 345 px, k1 = -0.28, k2 = 0.08. Replace it with your own
# camera's (irpos-calibrate writes this format); mounted read-only at /etc/irpos/calibration/.
image_width: 752
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 345., 0., 375.5, 0., 345., 239.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.28, 0.08, 0., 0., 0. ]
