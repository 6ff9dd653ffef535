#version 460
// The compute rasterizer: the visibility pass's small triangles rasterized
// in a compute shader (as Nanite and Bevy's meshlets do; Karis, "Nanite",
// SIGGRAPH 2021), into a 64-bit word per sample holding its depth and ID,
// written with one atomic max: (~depth bits) << 32 | ID, so the nearest
// depth wins and, at equal depth, the larger ID (a later triangle of the
// same instance, as the fixed-function LESS_OR_EQUAL test gives the later
// draw). compute_raster_merge.frag.glsl then merges the words into the
// depth and visibility IDs the hardware draws wrote.
//
// One workgroup per cluster the culling pass gave it (cluster_cull.comp.glsl:
// on screen, between the near and far planes, at most
// kComputeRasterMaxExtent pixels each way), one invocation per triangle,
// with the hardware's rules so its IDs are the hardware path's: the vertex
// stage of visibility_pass.vert.glsl to the same expressions, the viewport
// transform, vertices snapped to the device's subpixel grid, the cull mode
// and front face of the draw, the top-left fill convention, the standard
// sample locations, and depth interpolated linearly in screen space.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_atomic_int64 : require
#include "common.glsl"
#include "fragments/vertex.glsl"
#include "shared/cluster.h"
#include "shared/sample_locations.h"

layout(local_size_x = kComputeRasterGroup) in;
layout(set = kSetPass, binding = kBindRasterClusters, scalar) readonly buffer Clusters { Cluster clusters[]; };
layout(set = kSetPass, binding = kBindRasterSlots, scalar) readonly buffer Slots { ClusterSlot slots[]; };
layout(set = kSetPass, binding = kBindRasterList, scalar) readonly buffer List { uint list[]; };
layout(set = kSetPass, binding = kBindRasterSamples, scalar) buffer Samples { uint64_t samples[]; };
layout(push_constant, scalar) uniform Push { ComputeRasterPush p; };

// Edge a -> b of a triangle wound so every edge function is positive inside
// (y grows downwards): a sample on it is covered where the edge is a top
// edge (horizontal, going right) or a left edge (going up).
bool topLeft(ivec2 a, ivec2 b) {
    ivec2 d = b - a;
    return d.y < 0 || (d.y == 0 && d.x > 0);
}

int edge(ivec2 a, ivec2 b, ivec2 q) { return (b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x); }

void main() {
    uint slot = list[p.phase * p.slotCount + gl_WorkGroupID.x];
    ClusterSlot s = slots[slot];
    Cluster c = clusters[s.cluster];
    uint t = gl_LocalInvocationID.x;
    if (t >= c.triangleCount) return;
    uint triangle = c.firstTriangle + t;
    GpuInstance inst = instances[s.instance];
    GpuMaterial mat = materials[inst.material];
    mat3 linear = mat3(inst.objectToWorld);
    vec3 origin = inst.objectToWorld[3];
    const float grid = float(1u << p.subpixelBits);
    vec2 size = vec2(frame.width, frame.height);
    ivec2 v[3];
    float z[3];
    for (uint k = 0u; k < 3u; ++k) {
        vec3 pos = scenePosition(inst.vertexBase + sceneIndex(inst.indexBase + 3u * triangle + k));
        precise vec3 world = ShadeVertexLocal(mat.vertexShader, linear, origin, mat.vertexParams, pos) + origin;
        precise vec4 clip = frame.viewProj * vec4(world, 1.0);
        vec3 ndc = clip.xyz / clip.w;
        // The viewport transform (the whole frame, depth 0 to 1), then the subpixel grid.
        v[k] = ivec2(floor((ndc.xy * (0.5 * size) + 0.5 * size) * grid + 0.5));
        z[k] = ndc.z;
    }
    // Twice the signed area; Vulkan's front face counter-clockwise is a
    // negative value here, y growing downwards (clockwise where mirrored).
    int area = edge(v[0], v[1], v[2]);
    if (area == 0) return;  // degenerate: the hardware draws nothing
    bool front = (s.flags & kSlotMirrored) != 0u ? area > 0 : area < 0;
    if (!front && (s.flags & kSlotBackfaceCull) != 0u) return;
    if (area < 0) {  // wind it so the edge functions are positive inside
        ivec2 tv = v[1]; v[1] = v[2]; v[2] = tv;
        float tz = z[1]; z[1] = z[2]; z[2] = tz;
        area = -area;
    }
    ivec2 lo = min(min(v[0], v[1]), v[2]) >> int(p.subpixelBits);
    ivec2 hi = max(max(v[0], v[1]), v[2]) >> int(p.subpixelBits);
    lo = max(lo, ivec2(0));
    hi = min(hi, ivec2(frame.width, frame.height) - 1);
    if (any(greaterThan(lo, hi))) return;
    // Relative to the first pixel's corner: every product fits 32 bits (the cluster spans at most 64 pixels).
    ivec2 o = lo << int(p.subpixelBits);
    ivec2 a = v[0] - o, b = v[1] - o, cc = v[2] - o;
    int bias0 = topLeft(b, cc) ? 0 : 1, bias1 = topLeft(cc, a) ? 0 : 1, bias2 = topLeft(a, b) ? 0 : 1;
    uint id = encodeVisId(s.instance, triangle, frame.triBits, kIdsNarrow).x;
    float inv = 1.0 / float(area);
    for (int y = lo.y; y <= hi.y; ++y)
        for (int x = lo.x; x <= hi.x; ++x)
            for (uint k = 0u; k < frame.samples; ++k) {
                ivec2 q = (ivec2(x, y) - lo) * int(grid) + ivec2(floor(standardSampleLocation(frame.samples, k) * grid + 0.5));
                int w0 = edge(b, cc, q), w1 = edge(cc, a, q), w2 = edge(a, b, q);
                if (w0 < bias0 || w1 < bias1 || w2 < bias2) continue;
                float depth = z[0] + float(w1) * inv * (z[1] - z[0]) + float(w2) * inv * (z[2] - z[0]);
                uint64_t key = (uint64_t(~floatBitsToUint(clamp(depth, 0.0, 1.0))) << 32) | uint64_t(id);
                atomicMax(samples[(uint(y) * frame.width + uint(x)) * frame.samples + k], key);
            }
}
