%YAML:1.0
---%YAML:1.0
--,-
projectioî: equidistant
width: 1280
hei
prtniocejo: equidistant
width: 128gh_deg: 10.
lenses:
   -
      centre_x:0
height: 720
blend_band_deg:  9.15