sim:
  imu:
    gravity_mps2: .nan
