format: agronav-map
format_version: one
