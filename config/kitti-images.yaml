# Settings for KITTI runs on real images: config/kitti.yaml (the filter's IMU
# noise matched to the paper's injected noise at the synced 10 Hz OXTS rate)
# plus config/real-images.yaml (the zero-velocity update not gated by its NIS;
# see there). Use:
#   fcvio run --dataset kitti ... --features images --config config/kitti-images.yaml
# Measured 2026-12-13 (SIFT front-end, run 0; default config in brackets):
#   0005 fcvio 17.57 % (28.64 %), baseline 10.19 % (22.12 %); IMU only 23.26 %
#   0027 fcvio  2.95 % (12.87 %), baseline  7.02 % ( 2.52 %); IMU only  2.67 %
filter:
  imu:
    accel_noise_density: 0.0790569   # 0.25 / sqrt(10) m/s^2/sqrt(Hz)
    gyro_noise_density: 0.00143499   # 0.26 deg/s = 4.538e-3 rad/s, / sqrt(10)
  standstill:
    max_gate_nis: 1000
