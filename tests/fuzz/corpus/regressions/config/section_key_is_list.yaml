? [graph]
: {d_node_m: 1}
