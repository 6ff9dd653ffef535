#version 460
// Per-tile light lists (Forward+ style culling, paper §3): each 16x8 tile
// finds its depth bounds and a 32-cell mask of the depths its samples occupy (Harada 2012, "2.5D culling"), tests every light's sphere
// against the tile frustum and the occupied cells, and writes the surviving
// indices in ascending order. A spot light is tested by its cone's bounding
// sphere and then its cone against the tile box's bounding sphere (B. Wronski,
// "Cull that cone!", 2017); a directional light reaches every covered tile.
#include "common.glsl"
#include "vis_sampling.glsl"

// One invocation per tile (kCullTilesPerGroup tiles a workgroup): no shared
// memory, no barriers, and a background tile stops after reading its depths.
// The tiles of a workgroup are independent, so the fixed cost of a workgroup
// (launch, barrier bookkeeping) is paid once for many tiles.
layout(local_size_x = kCullTilesPerGroup) in;
layout(set = kSetPass, binding = kBindCullDepth) uniform VB_SAMPLER depthTex;
layout(set = kSetPass, binding = kBindCullStats, scalar) buffer LightStats { uint droppedLights; };
layout(set = kSetPass, binding = kBindCullTileLights, scalar) writeonly buffer TileLights { uint tileLights[]; };
layout(set = kSetPass, binding = kBindCullTileCoverage, scalar) writeonly buffer TileCoverage { uint tileCoverage[]; };
// The scene has transparent surfaces: each tile has a second list for them.
layout(constant_id = kSpecTransparentLists) const bool TRANSPARENT_LISTS = false;

float linearDepth(float d) {
    return frame.nearPlane * frame.farPlane / (frame.farPlane - d * (frame.farPlane - frame.nearPlane));
}

// Writes the list at `base`: every light that reaches the tile's view-space
// box between zMin and zMax, inside its side planes, and whose depth range
// spans a cell of `occupied` (the 32 depth cells between zMin and zMax that
// hold a sample; all ones: any depth).
void cullLights(uint base, ivec2 q0, ivec2 q1, float zMin, float zMax, uint occupied) {
    float cellsPerUnit = 32.0 / max(zMax - zMin, 1e-6);
    // Side planes through the eye and the tile's edges, normals pointing inwards.
    vec2 p0 = vec2(q0), p1 = vec2(q1);
    vec3 c00 = primaryRay(p0), c10 = primaryRay(vec2(p1.x, p0.y));
    vec3 c01 = primaryRay(vec2(p0.x, p1.y)), c11 = primaryRay(p1);
    vec3 centre = primaryRay(0.5 * (p0 + p1));
    vec3 planes[4] = vec3[](normalize(cross(c00, c01)), normalize(cross(c10, c00)),
                            normalize(cross(c11, c10)), normalize(cross(c01, c11)));
    for (int i = 0; i < 4; ++i)
        if (dot(planes[i], centre) < 0.0) planes[i] = -planes[i];
    // The tile's view-space box between zMin and zMax: tiles are thin, and
    // a plane test alone accepts spheres near the frustum's edges that
    // miss it (about 1.7x too many lights in the warehouse).
    float tanX = length(frame.cameraRight), tanY = length(frame.cameraDown);
    vec3 axisX = frame.cameraRight / tanX, axisY = frame.cameraDown / tanY;
    vec3 forward = normalize(frame.cameraForward);
    vec2 ndc0 = p0 / vec2(frame.width, frame.height) * 2.0 - 1.0;
    vec2 ndc1 = p1 / vec2(frame.width, frame.height) * 2.0 - 1.0;
    vec2 tan2 = vec2(tanX, tanY);
    vec2 a = ndc0 * tan2 * zMin, b = ndc0 * tan2 * zMax, c = ndc1 * tan2 * zMin, d = ndc1 * tan2 * zMax;
    vec3 boxMin = vec3(min(min(a, b), min(c, d)), zMin);
    vec3 boxMax = vec3(max(max(a, b), max(c, d)), zMax);
    // Lights in ascending order, so lists (and images) are deterministic.
    vec3 tileCentre = 0.5 * (boxMin + boxMax);
    float tileRadius = 0.5 * length(boxMax - boxMin);
    uint count = 0u, dropped = 0u, points = 0u, spots = 0u;
    for (uint l = 0u; l < frame.lightCount; ++l) {
        GpuLight light = lights[l];
        bool spot = light.type == kLightSpot;
        vec3 apex = light.position - frame.cameraPos;
        float r = light.radius;
        vec3 cw = apex;
        if (spot) {  // the sector's bounding sphere: through the apex and the rim, or around the rim's disc
            bool wide = light.cosOuter < 0.70710678;
            float along = wide ? light.cosOuter * r : r / (2.0 * light.cosOuter);
            cw = apex + light.direction * along;
            r = wide ? light.sinOuter * light.radius : along;
        }
        vec3 cv = vec3(dot(cw, axisX), dot(cw, axisY), dot(cw, forward));
        vec3 nearest = clamp(cv, boxMin, boxMax);
        bool hit = dot(cv - nearest, cv - nearest) <= r * r;
        for (int i = 0; i < 4; ++i) hit = hit && dot(planes[i], cw) >= -r;
        float z = cv.z;
        if (hit) {
            // Cells the sphere's depth range spans must hold a sample.
            uint c0 = uint(clamp((z - r - zMin) * cellsPerUnit, 0.0, 31.0));
            uint c1 = uint(clamp((z + r - zMin) * cellsPerUnit, 0.0, 31.0));
            uint span = (c1 - c0 == 31u) ? 0xFFFFFFFFu : ((1u << (c1 - c0 + 1u)) - 1u) << c0;
            hit = (span & occupied) != 0u;
        }
        if (hit && spot) {  // the cone against the tile box's bounding sphere, in view space
            vec3 v = tileCentre - vec3(dot(apex, axisX), dot(apex, axisY), dot(apex, forward));
            vec3 dir = vec3(dot(light.direction, axisX), dot(light.direction, axisY), dot(light.direction, forward));
            float along = dot(v, dir);
            float closest = light.cosOuter * sqrt(max(dot(v, v) - along * along, 0.0)) - along * light.sinOuter;
            hit = closest <= tileRadius && along <= tileRadius + light.radius && along >= -tileRadius;
        }
        hit = hit || light.type == kLightDirectional;
        if (!hit) continue;
        if (count < kMaxTileLights) {
            tileLights[base + kTileLightHeader + count++] = l;
            points += light.type == kLightPoint ? 1u : 0u;
            spots += spot ? 1u : 0u;
        } else {
            dropped++;
        }
    }
    tileLights[base] = count;
    tileLights[base + 1u] = points;
    tileLights[base + 2u] = spots;
    if (dropped > 0u) atomicAdd(droppedLights, dropped);
}

void main() {
    uint tile = gl_GlobalInvocationID.x;
    uint tiles = frame.tilesX * frame.tilesY;
    if (tile >= tiles) return;
    uint base = tile * kTileLightStride;
    uvec2 tileXY = uvec2(tile % frame.tilesX, tile / frame.tilesX);
    ivec2 q0 = ivec2(tileXY * uvec2(kTileWidth, kTileHeight));
    ivec2 q1 = min(q0 + ivec2(kTileWidth, kTileHeight), ivec2(frame.width, frame.height));

    // The tile's depth bounds over every covered sample.
    float dMin = 1.0, dMax = 0.0;
    bool background = false;
    for (int y = q0.y; y < q1.y; ++y)
        for (int x = q0.x; x < q1.x; ++x)
            for (uint s = 0; s < frame.samples; ++s) {
                float d = VB_FETCH(depthTex, ivec2(x, y), s).r;
                if (d < 1.0) { dMin = min(dMin, d); dMax = max(dMax, d); }
                else background = true;
            }
    tileCoverage[tile] = dMin < 1.0 ? 1u : 0u;  // the worklist skips background tiles by it
    // Transparent surfaces lie anywhere between the near plane and the
    // opaque depth behind them (the far plane over background): their lists
    // follow the opaque ones in the same buffer.
    if (TRANSPARENT_LISTS)
        cullLights(tiles * kTileLightStride + base, q0, q1, frame.nearPlane,
                   background ? frame.farPlane : linearDepth(dMax), 0xFFFFFFFFu);
    if (dMin >= 1.0) {  // background only: no lights
        tileLights[base] = 0u;
        tileLights[base + 1u] = 0u;
        tileLights[base + 2u] = 0u;
        return;
    }
    float zMin = linearDepth(dMin);
    float zMax = linearDepth(dMax);
    float cellsPerUnit = 32.0 / max(zMax - zMin, 1e-6);
    uint tileMask = 0u;  // the depth cells the tile's samples occupy (second read hits the cache)
    for (int y = q0.y; y < q1.y; ++y)
        for (int x = q0.x; x < q1.x; ++x)
            for (uint s = 0; s < frame.samples; ++s) {
                float d = VB_FETCH(depthTex, ivec2(x, y), s).r;
                if (d < 1.0) tileMask |= 1u << uint(clamp((linearDepth(d) - zMin) * cellsPerUnit, 0.0, 31.0));
            }
    cullLights(base, q0, q1, zMin, zMax, tileMask);
}
