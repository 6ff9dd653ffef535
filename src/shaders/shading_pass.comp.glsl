#version 460
// Shading pass (paper Figure 3, §3.3): one indirect dispatch per material,
// one workgroup per tile of that material's worklist, one thread per pixel.
// Each pixel makes one shading record per unique visibility ID among its
// samples (weighted by sample count); records are packed in group-shared
// memory and redistributed over all threads, shaded once at the pixel centre,
// and blended into the color target.
#include "shading_bindings.glsl"

layout(local_size_x = kTileWidth, local_size_y = kTileHeight) in;  // one tile

shared uint sRecordCount;
#include "tile_lights.glsl"
shared uvec2 sRecordData[kTilePixels * SAMPLES];  // raw visibility sample, then its shaded color (half4)
shared uint sRecordPixel[kTilePixels * SAMPLES];  // local pixel | weight << 8

#define TILE_LIGHT_COUNT sLightCount
#define TILE_POINT_LIGHTS sPointLights
#define TILE_SPOT_LIGHTS sSpotLights
#define TILE_LIGHT(i) sLights[i]
#include "shade_record.glsl"

void main() {
    uint local = gl_LocalInvocationIndex;
    uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    if (group >= work[pc.material].tileCount) return;  // the last row of a 2D dispatch: the whole group leaves
    uint tile = tileList[work[pc.material].tileOffset + group];
    if (local == 0) sRecordCount = 0u;
    loadTileLights(tile);
    barrier();

    uvec2 tileOrigin = uvec2(tile % frame.tilesX, tile / frame.tilesX) * uvec2(kTileWidth, kTileHeight);
    ivec2 pixel = ivec2(tileOrigin + gl_LocalInvocationID.xy);
    bool inside = all(lessThan(pixel, ivec2(frame.width, frame.height)));

    // §3.3: one record per unique ID among this pixel's samples, weighted by
    // how many samples hold it (a raw value maps to one ID: decode uniques only).
    uvec2 raw[kMaxSamples];
    uint weight[kMaxSamples], slot[kMaxSamples];
    for (uint s = 0; s < SAMPLES; ++s) raw[s] = inside ? VB_FETCH(visIds, pixel, s).xy : uvec2(kBackgroundId);
    uniqueSamples(raw, weight);
    uint recordCount = 0u, covered = 0u;
    for (uint s = 0; s < SAMPLES; ++s) {
        slot[s] = kBackgroundId;
        if (weight[s] == 0u) continue;
        uvec2 id = decodeSample(raw[s]);
        if (id.x == kBackgroundId || instances[id.x].material != pc.material) continue;  // another dispatch shades it
        slot[s] = atomicAdd(sRecordCount, 1u);
        sRecordData[slot[s]] = raw[s];
        sRecordPixel[slot[s]] = local | (weight[s] << 8u);
        covered += weight[s];
        recordCount++;
    }
    barrier();

    // Packed records, redistributed over the whole workgroup.
    uint n = sRecordCount;
    for (uint r = local; r < n; r += kTilePixels) {
        uint lp = sRecordPixel[r] & 0xFFu;
        ivec2 p = ivec2(tileOrigin + uvec2(lp % kTileWidth, lp / kTileWidth));
        uvec2 rec = sRecordData[r];  // checked by decodeSample above
        vec3 c = shadeRecord(decodeVisId(rec, frame.triBits, frame.wideIds), rec.y, p);
        sRecordData[r] = uvec2(packHalf2x16(c.rg), packHalf2x16(vec2(c.b, 0.0)));
    }
    barrier();

    // Blend: the target starts as the clear color, i.e. all samples
    // background; each record replaces its share of background samples.
    if (recordCount > 0u) {
        vec3 sum = vec3(0.0);
        for (uint s = 0; s < SAMPLES; ++s) {
            if (slot[s] == kBackgroundId) continue;
            uvec2 packed = sRecordData[slot[s]];
            vec3 c = vec3(unpackHalf2x16(packed.x), unpackHalf2x16(packed.y).x);
            sum += float(weight[s]) * (c - frame.clearColor.rgb);
        }
        addToPixel(pixel, sum / float(SAMPLES), covered == SAMPLES);
        if ((frame.flags & kFlagShadingStats) != 0u) shadingCounts[pixel.y * frame.width + pixel.x] += recordCount;
    }
}
