# Settings for runs on real images (fcvio run ... --features images --config
# config/real-images.yaml), on top of the defaults.
#
# filter.standstill.max_gate_nis: the zero-velocity update is gated by its NIS
# (default 16.81, chi-square 99 %). On real images with the real IMU the gate
# refuses the update at the very frame the car stops (0052 frame 53: NIS 16.98)
# or on the ground (EuRoC: real, uncalibrated accelerometer bias, the state
# starts with zero bias, so the NIS of "v = 0" is large exactly when the update
# is needed). The image already says "at rest" (median flow < 2.5 px, radial
# flow < 0.3 px) and the filter's speed is < 1.5 m/s, so the gate adds nothing
# but a refusal. Measured 2026-12-13 (SIFT front-end, run 0):
#   drift at standstill   default     this file
#   0052 frames 53..77    3.39 m      0.18 m   (fcvio; baseline 1.66 -> 0.31 m)
#   EuRoC whole excerpt   1.87 m      0.009 m  (fcvio; baseline 1.04 -> 0.009 m)
#   0005, 0027            unchanged (the update never fires while moving)
filter:
  standstill:
    max_gate_nis: 1000
