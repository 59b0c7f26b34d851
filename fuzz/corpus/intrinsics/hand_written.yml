%YAML 1.2
---
# hand-written: quoted strings, a flow map, a sequence at its key's column
camera_name: 'front cam'
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix { rows: 3, cols: 3, dt: d,
   data: [ 500., 0., 319.5, 0., 501., 239.5, 0., 0., 1. ] }
D:
- 0.1
- -0.2
- 0
- 0
notes: "tab\there \u00e9"
