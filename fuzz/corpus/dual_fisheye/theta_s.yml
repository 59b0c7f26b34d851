%YAML:1.0
---
projection: equidistant
width: 1280
height: 720
blend_band_deg: 10.
lenses:
   -
      centre_x: 9.5950000000000000e+02
      centre_y: 3.5950000000000000e+02
      radius: 3.0079999999999995e+02
      fov_deg: 190.
      yaw_deg: 0.
      pitch_deg: 0.
      roll_deg: 90.
   -
      centre_x: 3.1950000000000000e+02
      centre_y: 3.5950000000000000e+02
      radius: 3.0079999999999995e+02
      fov_deg: 190.
      yaw_deg: 180.
      pitch_deg: 0.
      roll_deg: -90.
