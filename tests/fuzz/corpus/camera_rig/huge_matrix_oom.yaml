%YAML:1.0
---
cameras:
  - name: "cam"
    image_width: 640
    image_height: 480
    camera_matrix: !!opencv-matrix
      rows: 3
      cols: 3
      dt: d
      data: [ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]
    distortion_coefficients: !!opencv-matrix
      rows: v-matrix
      rows: 3
      cols: 1
      dt: d
      data: [ 0., 1.5707963267948966, 0. ]
    translation: !!opencv-matrix
      rows: 3
      cols: 1
      dt: d
      data: [ 0., 0., 1. ]
    reprojection_error: 0.25
