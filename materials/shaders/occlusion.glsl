// Ambient occlusion by the virtual objects: the fraction of the SH ambient that reaches the
// world point p with normal n (1 = nothing in the way).
float ambientOcclusion(vec3 p, vec3 n) { return 1.0; }
