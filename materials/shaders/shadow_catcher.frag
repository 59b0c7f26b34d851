// Shadow catcher: invisible except for the shadows virtual objects cast on it. It outputs black
// with the shadow's opacity as alpha, so blending darkens the video behind it.
#include "common.glsl"

uniform float u_shadow_opacity;

void main()
{
    gl_FragColor = vec4(0.0, 0.0, 0.0, u_shadow_opacity * (1.0 - mappedLightsVisibility(v_world_position)));
}
