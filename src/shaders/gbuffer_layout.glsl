// The paper's 24-byte G-buffer (§3.1, Listing 1), one definition for the
// G-buffer pass that writes it and the lighting pass that reads it:
//   positionXYZ_w    RGBA16F       8 B  camera-relative world position; w refines its length
//   normalXY         RG16F         4 B  sphere-map encoded view-space normal
//   diffuseRGB_ao    RGBA8 (sRGB)  4 B  ambient occlusion in w (linear alpha)
//   specularRGB_exp  RGBA8 (sRGB)  4 B  exponent in w, encoded below
//   triangleID       R32_UINT      4 B  the visibility ID, for anti-aliasing (§3.3);
//                                       the lighting pass also reads the material's
//                                       constant emission through it
//   emissiveRGB_     RGBA8 (sRGB)  4 B  only in scenes with emissive textures:
//                                       the texture's color (not in the paper)
// Position is stored relative to the camera. Half precision alone puts a
// surface 20 m away 1 cm off, enough to move sharp highlights; the paper's
// unused w carries the rest of its distance. The fragment was shaded at its
// pixel centre, so the lighting pass rebuilds the point on that pixel's ray.
// Colors use the sRGB encoding of the same 8 bits so dark albedo keeps precision.
#ifndef VB_GBUFFER_LAYOUT_GLSL
#define VB_GBUFFER_LAYOUT_GLSL

const float kMaxExponent = 1024.0;

// Rounds to the nearest half so the attachment stores it exactly.
vec3 quantizeHalf(vec3 v) {
    return vec3(unpackHalf2x16(packHalf2x16(v.xy)), unpackHalf2x16(packHalf2x16(vec2(v.z, 0.0))).x);
}

vec4 encodePosition(vec3 cameraRelative) {
    vec3 q = quantizeHalf(cameraRelative);
    return vec4(q, length(cameraRelative) - length(q));
}

// `rayDir` is the unit direction through the pixel centre.
vec3 decodePosition(vec4 stored, vec3 cameraPos, vec3 rayDir) {
    return cameraPos + (length(stored.xyz) + stored.w) * rayDir;
}

// Sphere-map (Lambert azimuthal) encoding of a unit normal in 2 values. It
// is singular only at n.z = -1, so it encodes the normal in view space, where
// a surface facing the viewer (normals are flipped to face it) has n.z > -1.
vec2 encodeNormal(vec3 worldNormal) {
    vec3 n = mat3(frame.view) * worldNormal;
    float f = sqrt(max(8.0 * n.z + 8.0, 1e-12));
    return n.xy / f + 0.5;
}

vec3 decodeNormal(vec2 e) {
    vec2 fe = e * 4.0 - 2.0;
    float f = dot(fe, fe);
    float g = sqrt(max(1.0 - f / 4.0, 0.0));
    vec3 n = vec3(fe * g, 1.0 - f / 2.0);
    return transpose(mat3(frame.view)) * n;  // the view matrix is a rotation and a translation
}

// Exponent in [1, kMaxExponent] on a log scale in 8 bits.
float encodeExponent(float e) { return log2(clamp(e, 1.0, kMaxExponent)) / log2(kMaxExponent); }
float decodeExponent(float v) { return exp2(v * log2(kMaxExponent)); }
#endif
