# The paper's baseline measurement (Hu & Chen; Lee & Yoon section III):
# point-line-point transfer of the observed x3, x2 into the newest image,
# every track in every window, 1-point RANSAC with the predicted state.
# Every other key keeps its default (config/default.yaml).
# Use: fcvio run --dataset sim --config config/baseline-hu-chen.yaml --out DIR
filter:
  measurement:
    model: transfer
    track_decimation: 1
    anchor_window: false   # Hu & Chen's filter moves the whole window
    history_frames: 0      # no moving-object check over more frames (beyond the paper)
    pixel_sigma: 1.41   # Hu & Chen's code: variance 2 px^2 on the transferred point
  ransac:
    points_per_hypothesis: 1
  confidence:
    mapping: none       # uniform noise: no feature confidence
  road:
    enabled: false      # beyond the paper: no road-plane measurement
  nhc:
    enabled: false      # beyond the paper: no non-holonomic rows
