#version 460
// Forward pass (z-prepass + Forward+): depth test "equal" against the
// prepass, so each pixel's visible triangle is shaded once (hardware MSAA: one
// shading sample per pixel per triangle), with the tile's light list.
#include "common.glsl"
#include "fragments/vertex.glsl"
#include "fragments/surface.glsl"
#include "fragments/light.glsl"
#include "fragments/brdf.glsl"

layout(constant_id = 0) const uint SURFACE_SHADER = 0;
layout(location = 0) in vec3 inWorld;
layout(location = 1) in vec3 inNormal;
layout(location = 2) in vec2 inUv;
layout(location = 3) flat in uint inInstance;
layout(push_constant, scalar) uniform Push { SurfaceDraw draw; };
layout(set = 1, binding = 0, scalar) readonly buffer TileLights { uint tileLights[]; };

layout(location = 0) out vec4 outColor;

void main() {
    ShadedVertex v;
    v.position = inWorld;
    v.local = vec3(0.0);
    v.normal = inNormal;
    v.uv = inUv;
    vec3 viewDir = normalize(frame.cameraPos - inWorld);
    Surface s = ShadeSurface(SURFACE_SHADER, materials[draw.material], v, viewDir, dFdx(inUv), dFdy(inUv));
    uvec2 tile = uvec2(gl_FragCoord.xy) / uvec2(kTileWidth, kTileHeight);
    uint base = (tile.y * frame.tilesX + tile.x) * (kMaxTileLights + 1u);
    uint count = min(tileLights[base], kMaxTileLights);
    vec3 color = ShadeAmbient(s);
    for (uint i = 0; i < count; ++i) color += ShadeBRDF(s, ShadeLightSource(s, lights[tileLights[base + 1u + i]]), viewDir);
    outColor = vec4(color, 1.0);
}
