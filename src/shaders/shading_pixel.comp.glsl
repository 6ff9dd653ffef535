#version 460
// Shading strategy "pixel": the paper's per-material dispatches over the
// worklist's tiles (§3.2), but each invocation shades its own pixel's records
// of the material, with the tile's lights read from the light list as the
// forward pass reads them. No group-shared memory and no barriers: a
// workgroup costs what its pixels cost, at the price of idle invocations
// where a tile's pixels belong to other materials.
#include "shading_bindings.glsl"

layout(local_size_x = kTileWidth, local_size_y = kTileHeight) in;  // one tile

#include "tile_list_lights.glsl"
#include "shade_record.glsl"
#include "pixel_records.glsl"

void main() {
    uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    if (group >= work[pc.material].tileCount) return;  // the last row of a 2D dispatch
    uint tile = tileList[work[pc.material].tileOffset + group];
    ivec2 pixel = ivec2(uvec2(tile % frame.tilesX, tile / frame.tilesX) * uvec2(kTileWidth, kTileHeight) +
                        gl_LocalInvocationID.xy);
    if (any(greaterThanEqual(pixel, ivec2(frame.width, frame.height)))) return;
    useTileLights(tile);

    // §3.3: one record per unique ID among the pixel's samples, weighted by its sample count.
    // The target starts as the clear color; each record replaces its share of background samples.
    PixelRecords r = shadePixelRecords(pixel, (1u << SAMPLES) - 1u, frame.clearColor.rgb);
    if (r.records == 0u) return;
    addToPixel(pixel, r.sum / float(SAMPLES), r.samples == SAMPLES);
    if ((frame.flags & kFlagShadingStats) != 0u) shadingCounts[pixel.y * frame.width + pixel.x] += r.records;
}
