filter:
  imu:
    acel_noise_density: 0.01
