sim:
  camera:
    rate_hz: 10
    rate_hz: 20
