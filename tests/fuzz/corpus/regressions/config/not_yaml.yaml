graph: {l_max_m: [
