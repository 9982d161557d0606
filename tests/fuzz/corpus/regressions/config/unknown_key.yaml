graph:
  l_max: 0.2
