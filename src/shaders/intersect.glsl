// Ray/triangle-plane intersection for the deferred passes (paper Figure 3,
// computeInterpolants): barycentrics of where a pixel's ray meets the plane of
// the visible triangle. Not clipped to the triangle: a sample-covered pixel
// whose centre lies outside is shaded at the centre, as hardware MSAA does.
#ifndef VB_INTERSECT_GLSL
#define VB_INTERSECT_GLSL

vec3 rayBarycentrics(vec3 p0, vec3 p1, vec3 p2, vec3 origin, vec3 dir) {
    vec3 e1 = p1 - p0, e2 = p2 - p0;
    vec3 pv = cross(dir, e2);
    float det = dot(e1, pv);
    float inv = abs(det) > 1e-30 ? 1.0 / det : 0.0;
    vec3 tv = origin - p0;
    float u = dot(tv, pv) * inv;
    float v = dot(dir, cross(tv, e1)) * inv;
    return vec3(1.0 - u - v, u, v);
}
#endif
