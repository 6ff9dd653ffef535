// Patches (paper §5.1), GLSL side of shared/patch.h: the hull stage's
// tessellation levels and the domain point with the material's height map.
// Shared by the raster passes' tessellation shaders (patch.tesc.glsl,
// patch.tese.glsl) and the deferred shading of patch samples (shade_record.glsl).
#ifndef VB_FRAGMENT_PATCH
#define VB_FRAGMENT_PATCH
#include "../shared/patch.h"

layout(set = kSetMaterial, binding = kBindHeightTexture) uniform sampler2D heightTexture;

// Bilinear on level 0, repeating, by hand from texel fetches: the domain
// has no derivatives, and every stage that runs it (the raster passes'
// domain stage, the deferred shading, the CPU oracle: patchHeightBilinear)
// must displace a given UV to the same point, which a sampler's filtering
// precision does not promise across stages.
float heightTexel(ivec2 t, ivec2 size) { return texelFetch(heightTexture, (t % size + size) % size, 0).r; }
float patchHeight(vec2 uv) {
    ivec2 size = textureSize(heightTexture, 0);
    vec2 t = uv * vec2(size) - 0.5;
    vec2 base = floor(t);
    vec2 f = t - base;
    ivec2 i = ivec2(base);
    float h00 = heightTexel(i, size), h10 = heightTexel(i + ivec2(1, 0), size);
    float h01 = heightTexel(i + ivec2(0, 1), size), h11 = heightTexel(i + ivec2(1, 1), size);
    return mix(mix(h00, h10, f.x), mix(h01, h11, f.x), f.y);
}

PatchPoint patchPoint(Vertex c0, Vertex c1, Vertex c2, vec3 b, GpuMaterial mat) {
    PatchPoint o = patchBase(c0.position, c1.position, c2.position, c0.normal, c1.normal, c2.normal, c0.uv, c1.uv,
                             c2.uv, b, mat.phongShape);
    o.position = patchDisplaced(o, patchHeight(o.uv), mat.displacement);
    return o;
}

// The level of an edge between world-space points a and b: the fixed level,
// or (tessEdgePixels > 0) the edge's projected length over the target, from
// its length and its midpoint's distance so that the two patches sharing an
// edge agree (no cracks) and edges behind the camera stay finite.
float patchEdgeLevel(vec3 a, vec3 b) {
    if (frame.tessEdgePixels <= 0.0) return frame.tessLevel;
    precise float pixelsPerUnit = float(frame.height) / (2.0 * length(frame.cameraDown));  // at unit distance
    precise float dist = max(distance(0.5 * (a + b), frame.cameraPos), frame.nearPlane);
    precise float level = clamp(distance(a, b) * pixelsPerUnit / (dist * frame.tessEdgePixels), 1.0, frame.tessMaxLevel);
    return level;
}
#endif
