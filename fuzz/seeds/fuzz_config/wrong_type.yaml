sim:
  camera:
    rate_hz: fast
