// ShadeBRDF (paper Figure 3): the BRDF of the paper's G-buffer (§3.1, Listing
// 1): diffuse RGB, specular RGB and a Blinn-Phong exponent.
#ifndef VB_FRAGMENT_BRDF
#define VB_FRAGMENT_BRDF

vec3 ShadeBRDF(Surface s, Radiance r, vec3 viewDir) {
    float ndl = max(dot(s.normal, r.direction), 0.0);
    vec3 h = normalize(r.direction + viewDir);
    float spec = pow(max(dot(s.normal, h), 0.0), s.exponent) * (s.exponent + 8.0) / 25.1327;
    return (s.diffuse * 0.31830988 + s.specular * spec) * r.intensity * ndl;
}

// Shared by every pipeline: what the surface emits plus a small ambient term
// so unlit surfaces stay readable, which ambient occlusion darkens.
vec3 ShadeAmbient(Surface s) { return s.emissive + s.diffuse * (0.03 * s.occlusion); }
#endif
