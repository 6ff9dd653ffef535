// ShadeLightSource (paper Figure 3): radiance arriving at a surface from one
// light. Point and spot lights fall off with a window that reaches zero at
// the light's radius, so culled light lists change nothing; a spot light's
// cone fades between its inner and outer angle as the glTF
// KHR_lights_punctual spec recommends; a directional light arrives unchanged.
#ifndef VB_FRAGMENT_LIGHT
#define VB_FRAGMENT_LIGHT

struct Radiance {
    vec3 direction;  // surface to light, normalized
    vec3 intensity;
};

Radiance ShadeLightSource(Surface s, GpuLight l) {
    Radiance r;
    if (l.type == kLightDirectional) {
        r.direction = -l.direction;
        r.intensity = l.color;
        return r;
    }
    vec3 d = l.position - s.position;
    float dist2 = max(dot(d, d), 1e-6);
    float window = clamp(1.0 - dist2 * l.invRadiusSquared, 0.0, 1.0);
    r.direction = d * inversesqrt(dist2);
    r.intensity = l.color * ((window * window) / (1.0 + dist2));
    if (l.type == kLightSpot) {
        float cone = clamp(dot(l.direction, -r.direction) * l.spotScale + l.spotOffset, 0.0, 1.0);
        r.intensity *= cone * cone;
    }
    return r;
}
#endif
