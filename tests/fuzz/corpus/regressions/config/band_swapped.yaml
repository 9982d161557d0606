trunks:
  band_min_m: 2.0
  band_max_m: 1.0
