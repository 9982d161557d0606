graph:
  driving_region: [[a, b], [1, 2], [3, 4]]
