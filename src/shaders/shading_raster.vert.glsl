#version 460
// Material-depth shading strategy, vertex stage: one instance per tile of the
// material's worklist (the draw's firstInstance is the material's offset into
// the packed tile list), two triangles covering the tile at the material's depth.
#include "common.glsl"

layout(set = kSetPass, binding = kBindRasterTileList, scalar) readonly buffer TileList { uint tileList[]; };
layout(push_constant, scalar) uniform Push { ShadingPush pc; };

void main() {
    uint tile = tileList[gl_InstanceIndex];
    // Corners (0,0) (1,0) (0,1) / (0,1) (1,0) (1,1) of the tile.
    const uvec2 corners[6] = uvec2[](uvec2(0, 0), uvec2(1, 0), uvec2(0, 1), uvec2(0, 1), uvec2(1, 0), uvec2(1, 1));
    uvec2 corner = uvec2(tile % frame.tilesX, tile / frame.tilesX) + corners[gl_VertexIndex];
    vec2 p = min(vec2(corner * uvec2(kTileWidth, kTileHeight)), vec2(frame.width, frame.height));
    // A constant depth: exactly the value material_depth.frag.glsl wrote (zero slopes, no interpolation error).
    float depth = float(pc.material + 1u) * kMaterialDepthScale;
    gl_Position = vec4(p / vec2(frame.width, frame.height) * 2.0 - 1.0, depth, 1.0);  // row 0 at the top (Vulkan NDC)
}
