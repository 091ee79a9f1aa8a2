filter:
  ukf: {alpha: 0.5
