%YAML:1.0
image_width: 640
image_height: 480
K: [500, 0, 320, 0, 500, 240, 0, 0, 1]
D: [0.1, 0.01, 0, 0]
