# The paper's proposed method (Lee & Yoon): the baseline measurement
# (config/baseline-hu-chen.yaml) plus feature confidence in the noise, with
# the mapping of the paper's stated intent (noise grows as confidence falls;
# METHOD.md, inconsistency 1), and 3-point RANSAC with the predicted state.
# `mapping: literal` gives the formula as printed (R_m = c R).
# = `--method proposed`. Every other key keeps its default (config/default.yaml).
filter:
  measurement:
    model: transfer
    track_decimation: 1
    anchor_window: false   # Hu & Chen's filter moves the whole window
    history_frames: 0      # no moving-object check over more frames (beyond the paper)
    pixel_sigma: 1.41
  ransac:
    points_per_hypothesis: 3
  confidence:
    mapping: intent
  road:
    enabled: false      # beyond the paper: no road-plane measurement
  nhc:
    enabled: false      # beyond the paper: no non-holonomic rows
