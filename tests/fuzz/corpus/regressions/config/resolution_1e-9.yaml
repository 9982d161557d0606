grid:
  resolution_m: 1e-9
