image: map.pgm
resolution: 0.05
origin: [a, b, c]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
