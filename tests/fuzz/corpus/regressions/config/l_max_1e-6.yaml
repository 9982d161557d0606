graph:
  l_max_m: 1e-6
