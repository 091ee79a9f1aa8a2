sim:
  camera:
    max_depth_m: [80]
