# a noise density below zero
filter:
  imu:
    accel_noise_density: -0.01
