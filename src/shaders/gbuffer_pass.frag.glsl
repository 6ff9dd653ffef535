#version 460
// G-buffer pass (paper §3.1): the surface shader runs here, on every
// rasterized fragment, with hardware uv derivatives; its result is stored in
// the 24-byte G-buffer of Listing 1.
#include "common.glsl"
#include "gbuffer_layout.glsl"
#include "fragments/vertex.glsl"
#include "fragments/surface.glsl"

layout(constant_id = 0) const uint SURFACE_SHADER = 0;
layout(location = 0) in vec3 inWorld;
layout(location = 1) in vec3 inNormal;
layout(location = 2) in vec2 inUv;
layout(location = 3) flat in uint inInstance;
layout(push_constant, scalar) uniform Push { SurfaceDraw draw; };

layout(location = 0) out vec4 outPosition;
layout(location = 1) out vec2 outNormal;
layout(location = 2) out vec4 outDiffuse;
layout(location = 3) out vec4 outSpecular;
layout(location = 4) out uvec4 outId;

void main() {
    ShadedVertex v;
    v.position = inWorld;
    v.local = vec3(0.0);
    v.normal = inNormal;
    v.uv = inUv;
    vec3 viewDir = normalize(frame.cameraPos - inWorld);
    Surface s = ShadeSurface(SURFACE_SHADER, materials[draw.material], v, viewDir, dFdx(inUv), dFdy(inUv));
    outPosition = encodePosition(inWorld - frame.cameraPos);
    outNormal = encodeNormal(s.normal);
    outDiffuse = vec4(s.diffuse, 0.0);
    outSpecular = vec4(s.specular, encodeExponent(s.exponent));
    outId = uvec4(encodeVisId(inInstance, uint(gl_PrimitiveID), frame.triBits, frame.wideIds), 0u, 0u);
}
