image: [unclosed
resolution: {
