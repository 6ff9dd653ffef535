// Fragment side of the raster pipelines' surface passes (G-buffer, forward):
// the interpolated outputs of surface_pass.vert.glsl through the material's
// surface shader, with hardware uv derivatives.
#ifndef VB_SURFACE_FRAGMENT_GLSL
#define VB_SURFACE_FRAGMENT_GLSL
#include "fragments/vertex.glsl"
#include "fragments/surface.glsl"

layout(constant_id = kSpecSurfaceShader) const uint SURFACE_SHADER = 0;
// Alpha-tested material in a pass that decides visibility itself (G-buffer);
// the forward pass's depth test "equal" already rejects what the prepass discarded.
layout(constant_id = kSpecAlphaTest) const bool ALPHA_TEST = false;
layout(location = 0) in vec3 inWorld;
layout(location = 1) in vec3 inNormal;
layout(location = 2) in vec2 inUv;
layout(location = 3) flat in uint inInstance;
layout(location = 4) in vec2 inUv1;
layout(location = 5) in vec4 inTangent;
layout(location = 8) in vec4 inColor;
layout(push_constant, scalar) uniform Push { SurfaceDraw draw; };

Footprint fragmentFootprint() {
    return Footprint(dFdx(inUv), dFdy(inUv), dFdx(inUv1), dFdy(inUv1), dFdx(inWorld), dFdy(inWorld));
}

Surface fragmentSurface(out vec3 viewDir, out ShadedVertex v) {
    v.position = inWorld;
    v.local = vec3(0.0);
    v.normal = inNormal;
    v.uv = inUv;
    v.uv1 = inUv1;
    v.tangent = inTangent;
    v.color = inColor;
    viewDir = normalize(frame.cameraPos - inWorld);
    Footprint f = fragmentFootprint();
    if (ALPHA_TEST && alphaDiscarded(materials[draw.material], v, f)) discard;
    return ShadeSurface(SURFACE_SHADER, materials[draw.material], v, viewDir, f);
}
#endif
