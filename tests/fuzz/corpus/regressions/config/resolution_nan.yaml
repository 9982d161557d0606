grid:
  resolution_m: .nan
