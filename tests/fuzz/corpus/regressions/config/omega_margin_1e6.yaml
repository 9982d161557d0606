graph:
  omega_margin_m: 1e6
