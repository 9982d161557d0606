rows:
  min_trunks: 1000000000000
