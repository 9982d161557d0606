# Map parameters for the JoJo vineyard's surveyed vine rows (2.4 m apart):
#   agronav_plan map ../shared/data/jojo_vineyard/jojo.geojson --line-property vine_row_id \
#       --config examples/configs/jojo_vineyard.yaml -o jojo-map
# Every other parameter keeps its default (agronav_plan dump-config lists them all).
graph:
  min_separation_m: 1.8
  max_separation_m: 3.0
  d_node_m: 2.0
