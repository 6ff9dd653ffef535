// ShadeLightSource (paper Figure 3): radiance arriving at a surface from one
// point light, with a windowed falloff that reaches zero at the light's radius
// so culled light lists change nothing.
#ifndef VB_FRAGMENT_LIGHT
#define VB_FRAGMENT_LIGHT

struct Radiance {
    vec3 direction;  // surface to light, normalized
    vec3 intensity;
};

Radiance ShadeLightSource(Surface s, GpuLight l) {
    vec3 d = l.position - s.position;
    float dist2 = max(dot(d, d), 1e-6);
    float window = clamp(1.0 - dist2 * l.invRadiusSquared, 0.0, 1.0);
    Radiance r;
    r.direction = d * inversesqrt(dist2);
    r.intensity = l.color * ((window * window) / (1.0 + dist2));
    return r;
}
#endif
