grid:
  margin_m: .inf
