filter:
  ukf:
    alpha: 0.5
sim:
  trajectory:
    segments:
      - {kind: straight, duration_s: 2}
      - {kind: turn, angle_deg: 30}
  camera:
    rate_hz: 10
