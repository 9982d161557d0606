format: agronav-map
format_version: 1
config:
  graph:
    l_max_m: 1e-6
