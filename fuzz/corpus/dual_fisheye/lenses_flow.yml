%YAML:1.0
---
projection: equidistant
width: 1280
height: 720
blend_band_deg: 10
lenses:
  - { centre_x: 959.5, centre_y: 359.5, radius: 300.5, fov_deg: 190, yaw_deg: 0, pitch_deg: 0, roll_deg: 90 }
  - centre_x: 319.5
    centre_y: 359.5
    radius: 301.5
    fov_deg: 191
    yaw_deg: 180
    pitch_deg: 0
    roll_deg: -90
