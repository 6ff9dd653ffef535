#version 460
// G-buffer pass (paper §3.1): the surface shader runs here, on every
// rasterized fragment, with hardware uv derivatives; its result is stored in
// the 24-byte G-buffer of Listing 1.
#include "common.glsl"
#include "gbuffer_layout.glsl"
#include "surface_fragment.glsl"
#if STOCHASTIC
// Transparent materials: the samples their alpha covers (the visibility pass's choice).
#include "stochastic_coverage.glsl"
#endif

// Patches: the patch (patch.tese.glsl) in place of gl_PrimitiveID; 0 from surface_pass.vert.
layout(location = 6) in float inPatch;  // a whole number
layout(location = 7) flat in uint inFirstTriangle;  // the draw's (surface_pass.vert.glsl)

layout(location = 0) out vec4 outPosition;
layout(location = 1) out vec2 outNormal;
layout(location = 2) out vec4 outDiffuse;
layout(location = 3) out vec4 outSpecular;
layout(location = 4) out uvec4 outId;
#if EMISSIVE
layout(location = 5) out vec4 outEmissive;  // the emissive texture's color; the factor is applied when lighting
#endif

void main() {
    vec3 viewDir;
    ShadedVertex v;
    Surface s = fragmentSurface(viewDir, v);
#if STOCHASTIC
    float alpha = surfaceAlpha(materials[draw.material], v, fragmentFootprint());
    uint cover = stochasticCoverage(alpha, frame.samples, uvec2(gl_FragCoord.xy), inInstance, inFirstTriangle + uint(gl_PrimitiveID),
                                    frame.transparencySeed);
    if (cover == 0u) discard;
    gl_SampleMask[0] = int(cover);
#endif
    outPosition = encodePosition(inWorld - frame.cameraPos);
    outNormal = encodeNormal(s.normal);
    outDiffuse = vec4(s.diffuse, s.occlusion);
    outSpecular = vec4(s.specular, encodeExponent(s.exponent));
    uint primitive = (MATERIAL_MAPS & kMapPatches) != 0u ? uint(round(inPatch)) : inFirstTriangle + uint(gl_PrimitiveID);
    outId = uvec4(encodeVisId(inInstance, primitive, frame.triBits, frame.wideIds), 0u, 0u);
#if EMISSIVE
    outEmissive = vec4(emissiveTexel(materials[draw.material], v, fragmentFootprint()), 0.0);
#endif
}
