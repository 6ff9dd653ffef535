#version 460
// Order-independent transparency, the deferred material pass: the paper's
// per-material dispatches over the tiles of the transparent layers' worklist
// (worklist_build.comp.glsl, OIT variant), shading each of the tile's layers
// of the material once through the shading record every strategy uses
// (shade_record.glsl), lit by the tile's list for transparent
// surfaces, and adding each one's color times the weight the resolve gave it
// (oit_resolve.comp.glsl). The weights carry the depth order, so materials
// add in any order.
#include "common.glsl"

layout(local_size_x = 16, local_size_y = 8) in;
layout(constant_id = kSpecSurfaceShader) const uint SURFACE_SHADER = 0;
layout(constant_id = kSpecVertexShader) const uint VERTEX_SHADER = 0;
layout(constant_id = kSpecSamples) const uint SAMPLES = 1;
layout(set = kSetPass, binding = kBindOitHeads, scalar) readonly buffer Heads { uint heads[]; };
layout(set = kSetPass, binding = kBindOitNodes, scalar) readonly buffer Nodes { OitNode nodes[]; };
layout(set = kSetPass, binding = kBindOitWork, scalar) readonly buffer Work { WorklistHeader header; MaterialWork work[]; };
layout(set = kSetPass, binding = kBindOitTileList, scalar) readonly buffer TileList { uint tileList[]; };
layout(set = kSetPass, binding = kBindOitTileLights, scalar) readonly buffer TileLights { uint tileLights[]; };
layout(set = kSetPass, binding = kBindOitColor, rgba16f) uniform image2D colorImage;
layout(push_constant, scalar) uniform Push { ShadingPush pc; };

#include "tile_list_lights.glsl"
#define NO_BARYCENTRICS
#include "shade_record.glsl"

// One round's records, packed: each pixel gives at most one, so the
// workgroup's invocations shade them side by side whichever pixels hold them
// (the paper's packing of records, §3.3), and the pixel's own invocation
// adds the colors shaded for it.
shared uint sCount;
shared uvec2 sRecord[kTilePixels];  // (node, pixel index in the tile)
shared vec3 sColor[kTilePixels];

void main() {
    uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    if (group >= work[pc.material].tileCount) return;  // the last row of a 2D dispatch: the whole group
    uint tile = tileList[work[pc.material].tileOffset + group];
    uvec2 tileOrigin = uvec2(tile % frame.tilesX, tile / frame.tilesX) * uvec2(kTileWidth, kTileHeight);
    // The lists for transparent surfaces follow the opaque surfaces' (light_cull_pass.comp.glsl).
    useTileLights(frame.tilesX * frame.tilesY + tile);

    ivec2 pixel = ivec2(tileOrigin + gl_LocalInvocationID.xy);
    bool inside = all(lessThan(pixel, ivec2(frame.width, frame.height)));
    uint n = inside ? heads[pixel.y * frame.width + pixel.x] : kOitEnd, prev = n + 1u;
    vec3 sum = vec3(0.0);
    bool any = false;
    for (;;) {
        if (gl_LocalInvocationIndex == 0u) sCount = 0u;
        barrier();
        uint slot = kOitEnd;
        // This pixel's next layer of the material with a weight, if any.
        for (; n != kOitEnd && n < prev; prev = n, n = nodes[n].next) {
            OitNode node = nodes[n];
            if ((node.cover >> 16) == 0u) continue;
            uvec2 id = decodeSample(uvec2(node.id, kBackgroundId));
            if (id.x == kBackgroundId || instances[id.x].material != pc.material) continue;  // another dispatch shades it
            slot = atomicAdd(sCount, 1u);
            sRecord[slot] = uvec2(n, gl_LocalInvocationIndex);
            any = true;
            prev = n, n = node.next;
            break;
        }
        barrier();
        uint count = sCount;
        if (count == 0u) break;  // the same for the whole group
        uint t = gl_LocalInvocationIndex;
        if (t < count) {
            OitNode node = nodes[sRecord[t].x];
            uvec2 at = tileOrigin + uvec2(sRecord[t].y % kTileWidth, sRecord[t].y / kTileWidth);
            float weight = float(node.cover >> 16) / 65535.0;
            sColor[t] = weight * shadeRecord(decodeSample(uvec2(node.id, kBackgroundId)), 0u, ivec2(at));
        }
        barrier();
        if (slot != kOitEnd) sum += sColor[slot];
        barrier();  // sCount, sRecord and sColor are rewritten next round
    }
    if (!any) return;
    vec4 c = imageLoad(colorImage, pixel);
    imageStore(colorImage, pixel, vec4(c.rgb + sum, c.a));
}
