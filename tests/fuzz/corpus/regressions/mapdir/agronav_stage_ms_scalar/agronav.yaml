format: agronav-map
format_version: 1
config: {}
report:
  stage_ms: 5
