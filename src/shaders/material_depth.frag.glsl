#version 460
// Material depth (the material-depth shading strategy; the "material depth"
// target of Nanite 5.0 and Bevy): each sample's depth becomes its material's
// (materialDepth), the background's 1.0. The shading draws then test for
// equality with their material's depth, so the depth test, early and per
// sample, keeps each material's fragments to its own samples.
#include "common.glsl"
#include "vis_sampling.glsl"

layout(set = kSetPass, binding = kBindMaterialDepthIds) uniform VB_USAMPLER visIds;

void main() {
#if MS
    uint s = uint(gl_SampleID);  // runs once per sample (sample-rate shading)
#else
    uint s = 0u;
#endif
    uvec2 id = decodeSample(VB_FETCH(visIds, ivec2(gl_FragCoord.xy), s).xy);
    gl_FragDepth = id.x == kBackgroundId ? 1.0 : float(instances[id.x].material + 1u) * kMaterialDepthScale;
}
