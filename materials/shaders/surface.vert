// Shared vertex shader of the lumis surface materials (GLSL 1.20, OSG compatibility context).
// World-space position, normal and tangent frame for the fragment shaders (shadows.glsl takes
// each shadow map's coordinates from the world position).
#include "common.glsl"

attribute vec4 a_tangent; // xyz tangent, w handedness (at kTangentAttribute, shader_interface.hpp)

varying vec3 v_world_position;
varying vec3 v_world_normal;
varying vec4 v_world_tangent;
varying vec2 v_uv;
#ifdef PER_VERTEX_LIGHTING
varying vec3 v_light_shadowed;   // lights + SH ambient evaluated at the vertex (the thesis'
varying vec3 v_light_unshadowed; // Gouraud mode); shadows are still taken per fragment
#endif

void main()
{
    // Model → world: OSG's modelview is view · model, so world = inverse(view) · modelview.
    mat4 model = osg_ViewMatrixInverse * gl_ModelViewMatrix;
    mat3 model3 = mat3(model[0].xyz, model[1].xyz, model[2].xyz);
    vec4 world = model * gl_Vertex;
    v_world_position = world.xyz;
    v_world_normal = normalize(model3 * gl_Normal);
    v_world_tangent = vec4(normalize(model3 * a_tangent.xyz), a_tangent.w);
    v_uv = gl_MultiTexCoord0.xy;
#ifdef PER_VERTEX_LIGHTING
    diffuseLight(v_world_normal, v_world_position, v_light_shadowed, v_light_unshadowed);
#endif
    gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex;
}
