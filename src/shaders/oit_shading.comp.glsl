#version 460
// Order-independent transparency, the deferred material pass: the paper's
// per-material dispatches over the tiles of the transparent layers' worklist
// (worklist_build.comp.glsl, OIT variant), each invocation shading its
// pixel's layers of the material once through the shading record every
// strategy uses (shade_record.glsl), lit by the tile's list for transparent
// surfaces, and adding each one's color times the weight the resolve gave it
// (oit_resolve.comp.glsl). The weights carry the depth order, so materials
// add in any order.
#include "common.glsl"

layout(local_size_x = 16, local_size_y = 8) in;
layout(constant_id = kSpecSurfaceShader) const uint SURFACE_SHADER = 0;
layout(constant_id = kSpecVertexShader) const uint VERTEX_SHADER = 0;
layout(set = kSetPass, binding = kBindOitHeads, scalar) readonly buffer Heads { uint heads[]; };
layout(set = kSetPass, binding = kBindOitNodes, scalar) readonly buffer Nodes { OitNode nodes[]; };
layout(set = kSetPass, binding = kBindOitWork, scalar) readonly buffer Work { WorklistHeader header; MaterialWork work[]; };
layout(set = kSetPass, binding = kBindOitTileList, scalar) readonly buffer TileList { uint tileList[]; };
layout(set = kSetPass, binding = kBindOitTileLights, scalar) readonly buffer TileLights { uint tileLights[]; };
layout(set = kSetPass, binding = kBindOitColor, rgba16f) uniform image2D colorImage;
layout(push_constant, scalar) uniform Push { ShadingPush pc; };

uint gLightBase, gLightCount;
#define TILE_LIGHT_COUNT gLightCount
#define TILE_LIGHT(i) lights[tileLights[gLightBase + kTileLightHeader + (i)]]
#define TILE_POINT_LIGHTS tileLights[gLightBase + 1u]
#define TILE_SPOT_LIGHTS tileLights[gLightBase + 2u]
#define NO_BARYCENTRICS
#include "shade_record.glsl"

void main() {
    uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    if (group >= work[pc.material].tileCount) return;  // the last row of a 2D dispatch
    uint tile = tileList[work[pc.material].tileOffset + group];
    ivec2 pixel = ivec2(uvec2(tile % frame.tilesX, tile / frame.tilesX) * uvec2(kTileWidth, kTileHeight) +
                        gl_LocalInvocationID.xy);
    if (any(greaterThanEqual(pixel, ivec2(frame.width, frame.height)))) return;
    // The lists for transparent surfaces follow the opaque surfaces' (light_cull_pass.comp.glsl).
    gLightBase = (frame.tilesX * frame.tilesY + tile) * kTileLightStride;
    gLightCount = min(tileLights[gLightBase], kMaxTileLights);

    vec3 sum = vec3(0.0);
    bool any = false;
    uint n = heads[pixel.y * frame.width + pixel.x];
    for (uint prev = n + 1u; n != kOitEnd && n < prev; prev = n, n = nodes[n].next) {
        OitNode node = nodes[n];
        float weight = float(node.cover >> 16) / 65535.0;
        if (weight == 0.0) continue;
        uvec2 id = decodeSample(uvec2(node.id, kBackgroundId));
        if (id.x == kBackgroundId || instances[id.x].material != pc.material) continue;  // another dispatch shades it
        sum += weight * shadeRecord(id, pixel, pc.material);
        any = true;
    }
    if (!any) return;
    vec4 c = imageLoad(colorImage, pixel);
    imageStore(colorImage, pixel, vec4(c.rgb + sum, c.a));
}
