graph:
  ? {a: 1}
  : 2
