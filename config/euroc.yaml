# Filter settings for EuRoC (ADIS16448 MEMS IMU). Its biases are large and
# not known at the start (V1_01_easy: the gyroscope's is about 4.6 deg/s about
# z, which dead reckoning turns into 21 deg in 4.7 s); the default prior
# (0.002 rad/s, 0.05 m/s^2, right for KITTI's OXTS) would hold the filter's
# bias near zero. With these priors the zero-velocity update (rotation rows
# included) learns the biases on the ground within a few frames.
# Measured on the V1_01_easy excerpt (drone on the ground, SIFT, run 0):
# position 0.001 m and rotation 0.46 deg at the end, against 0.91 m and 8.1 deg
# with the defaults.
# Use: fcvio run --dataset euroc --path DIR --features images --config config/euroc.yaml ...
filter:
  prior:
    gyro_bias_sigma_radps: 0.1
    accel_bias_sigma_mps2: 0.2
