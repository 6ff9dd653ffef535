// ShadeLightSource (paper Figure 3), one function per light type: radiance
// arriving at a surface. Point and spot lights fall off with a window that
// reaches zero at the light's radius, so culled light lists change nothing; a
// spot light's cone fades between its inner and outer angle as the glTF
// KHR_lights_punctual spec recommends; a directional light arrives unchanged.
#ifndef VB_FRAGMENT_LIGHT
#define VB_FRAGMENT_LIGHT

struct Radiance {
    vec3 direction;  // surface to light, normalized
    vec3 intensity;
};

Radiance ShadePointLight(Surface s, GpuLight l) {
    vec3 d = l.position - s.position;
    float dist2 = max(dot(d, d), 1e-6);
    float window = clamp(1.0 - dist2 * l.invRadiusSquared, 0.0, 1.0);
    Radiance r;
    r.direction = d * inversesqrt(dist2);
    r.intensity = l.color * ((window * window) / (1.0 + dist2));
    return r;
}

Radiance ShadeSpotLight(Surface s, GpuLight l) {
    Radiance r = ShadePointLight(s, l);
    float cone = clamp(dot(l.direction, -r.direction) * l.spotScale + l.spotOffset, 0.0, 1.0);
    r.intensity *= cone * cone;
    return r;
}

Radiance ShadeDirectionalLight(GpuLight l) {
    Radiance r;
    r.direction = -l.direction;
    r.intensity = l.color;
    return r;
}

// The light types the scene has (bit 1 << kLight*): a type it lacks has no
// loop, as a loop whose count is zero at run time still costs its tests, and
// its code pressures registers, every pixel (GpuScene::specConstants).
layout(constant_id = kSpecLightTypes) const uint LIGHT_TYPES = 7u;

// A tile's lights added to `color`, one loop per type over the list's ranges
// (gpu_types.h, kTileLightHeader): a branch per light would run every type's
// code for every light where lanes execute both sides of a branch.
// LIGHT(i) is the i-th light of the list.
#define VB_ADD_TILE_LIGHTS(color, s, viewDir, count, points, spots, LIGHT)                                       \
    if ((LIGHT_TYPES & (1u << kLightPoint)) != 0u)                                                               \
        for (uint li = 0u; li < (points); ++li) color += ShadeBRDF(s, ShadePointLight(s, LIGHT(li)), viewDir);   \
    if ((LIGHT_TYPES & (1u << kLightSpot)) != 0u)                                                                \
        for (uint li = (points); li < (points) + (spots); ++li)                                                  \
            color += ShadeBRDF(s, ShadeSpotLight(s, LIGHT(li)), viewDir);                                        \
    if ((LIGHT_TYPES & (1u << kLightDirectional)) != 0u)                                                         \
        for (uint li = (points) + (spots); li < (count); ++li)                                                   \
            color += ShadeBRDF(s, ShadeDirectionalLight(LIGHT(li)), viewDir);
#endif
