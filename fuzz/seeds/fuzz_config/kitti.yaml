# Filter settings for KITTI raw with the paper's injected IMU noise
# (0.25 m/s^2 and 0.26 deg/s per sample) at the synced OXTS rate of 10 Hz:
# a per-sample std sigma at rate f is the density sigma / sqrt(f).
# Every other key keeps its default (config/default.yaml).
# Use: fcvio bench --config config/kitti.yaml ...  or  fcvio run --dataset kitti --config config/kitti.yaml ...
filter:
  imu:
    accel_noise_density: 0.0790569   # 0.25 / sqrt(10) m/s^2/sqrt(Hz)
    gyro_noise_density: 0.00143499   # 0.26 deg/s = 4.538e-3 rad/s, / sqrt(10)
