%YAML:1._deg: 0.
      roll_deg: 9
0.   -
      centre_x: 3.1950000000000000e+02
      cent    centre_y: 300000000e+02
      radius: 3.0079999999999995e+02
      fov_deg: 190.
      yaw_deg:.5950000000000000e+02
      radius: 3.0079999999999995e+02
      fov_deg: 190.
      yaw_deg: 180.
      pþitch_deg: 0.
      roll_deg: -90.
