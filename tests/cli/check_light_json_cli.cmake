# The one light schema of docs/lights.md, written by `lumis lights --json`, every frame of
# `lumis live` and the estimate of `lumis render`. Included by check_lights_cli.cmake,
# check_live_cli.cmake and check_outputs_cli.cmake; it defines, it runs nothing.
set(LUMIS_LIGHT_FIELDS placement distance_m position id direction azimuth_deg elevation_deg color intensity relative_intensity irradiance
    irradiance_rgb solid_angle_sr angular_radius_deg shadow_softness saturated)

# expect_light_schema(JSON WHAT PATH...): the light at PATH in JSON has exactly the schema's
# fields (and "polarization" only where it was measured: not checked here).
function(expect_light_schema json what)
  string(JSON light ERROR_VARIABLE missing GET "${json}" ${ARGN})
  if(missing)
    message(FATAL_ERROR "${what}: no light at ${ARGN}: ${missing}\n${json}")
  endif()
  string(JSON count LENGTH "${light}")
  set(keys "")
  math(EXPR last "${count} - 1")
  foreach(i RANGE ${last})
    string(JSON key MEMBER "${light}" ${i})
    if(NOT key STREQUAL "polarization")
      list(APPEND keys ${key})
    endif()
  endforeach()
  set(expected ${LUMIS_LIGHT_FIELDS})
  list(SORT keys)
  list(SORT expected)
  if(NOT keys STREQUAL expected)
    message(FATAL_ERROR "${what}: a light must have the fields of docs/lights.md\n  expected: ${expected}\n  got:      ${keys}\n${light}")
  endif()
endfunction()
