format: agronav-map
format_version: 1
config: {}
report:
  component_sizes: lots
