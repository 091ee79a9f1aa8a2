%YAML:1.0
sensor_type: camera
comment: fcvio bad-input template
rate_hz: 20
resolution: [752, 480]
camera_model: pinhole
intrinsics: [458.654, 457.296, 367.215, 248.375]
distortion_model: radial-tangential
distortion_coefficients: [0, 0, 0, 0]
