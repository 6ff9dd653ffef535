#version 460
// Vertex stage of patches (paper §5.1) in every raster pass: the control
// points pass through in object space; patch.tese.glsl places the surface.
// The draw is not indexed: vertex i of the draw is position i of the index
// buffer, which this stage reads itself, so each control point knows its
// patch ((i - the mesh's first index) / 3) without gl_PrimitiveID, whose
// numbering across the tessellator not every implementation keeps.
#include "common.glsl"

layout(location = 0) out vec3 outPosition;
layout(location = 1) out vec3 outNormal;
layout(location = 2) out vec2 outUv;
layout(location = 3) flat out uint outPatch;
#include "patch_draw.glsl"

void main() {
    GpuInstance inst = instances[draw.instance];
    uint i = uint(gl_VertexIndex);
    Vertex v = sceneVertex(inst.vertexBase + sceneIndex(i));
    outPosition = v.position;
    outNormal = v.normal;
    outUv = v.uv;
    outPatch = (i - inst.indexBase) / 3u;
}
