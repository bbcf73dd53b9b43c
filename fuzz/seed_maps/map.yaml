image: map.png
resolution: 0.05
origin: [-0.4, -0.25, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
labels:
  image: labels.png
  classes: {1: corridor, 2: office}
