# Filter settings for KITTI raw. The OXTS RT3003's own white noise is what
# the filter.imu keys describe (the defaults, written out here); the noise a
# run injects on top (the paper's 0.25 m/s^2 and 0.26 deg/s per sample) is
# added by the runner in quadrature, sigma^2 / rate, before the filter starts,
# so `fcvio run --dataset kitti` needs no config at all (metrics.json records
# the densities used: filter_imu_noise_density). Up to commit 239663a this file
# held the injected densities themselves (0.0790569, 0.00143499), which the
# runner now derives (at the median OXTS period of 0.1 s the effective values
# are 0.0829 and 0.00151).
# Use: fcvio bench --config config/kitti.yaml ...  or  fcvio run --dataset kitti --config config/kitti.yaml ...
filter:
  imu:
    accel_noise_density: 0.025       # m/s^2/sqrt(Hz), the default
    gyro_noise_density: 0.0004538    # rad/s/sqrt(Hz), the default
# The left cameras ride 1.65 m above the road (KITTI's setup figure; the
# default): the road-plane measurement's camera-height prior.
vehicle:
  camera_height_m: 1.65
  camera_height_sigma_m: 0.05
