graph:
  driving_region: [[1e300, 0], [1, 2], [3, 4]]
