// The shading-fragment selectors a material names (paper Figure 3): one list
// each, expanded into the C++ enums (scene/scene.h) and the GLSL constants
// (kSurface<Name>, kVertex<Name>) the fragments switch on.
#ifndef VB_SCENE_TYPES_H
#define VB_SCENE_TYPES_H
#include "prelude.h"

// X(name, value, what it does)
#define VB_SURFACE_SHADERS(X)                                                      \
    X(Constant, 0, "diffuse/specular from parameters")                             \
    X(Textured, 1, "diffuse * texture(uv * params.xy)")                            \
    X(Checker, 2, "procedural checkerboard, params.x = squares per uv unit")       \
    X(Brick, 3, "procedural bricks, params.xy = bricks per uv unit")               \
    X(Stripes, 4, "painted stripes along uv.x, params.x = frequency")              \
    X(Rings, 5, "wood rings around the object-space y axis, params.x = frequency") \
    X(Noise, 6, "value noise mottling, params.x = scale")                          \
    X(NormalTint, 7, "tint by the world normal (metal sheets)")                    \
    X(Leaf, 8, "textured leaf with vein darkening")                                 \
    X(Pbr, 9, "glTF metallic-roughness: base color, metallic and roughness maps")

#define VB_VERTEX_SHADERS(X)                 \
    X(Static, 0, "the mesh as it is")        \
    X(Foliage, 1, "wind sway (foliage.h)")

#ifndef __cplusplus
#define VB_GLSL_SELECTOR_SURFACE(name, value, what) const uint kSurface##name = uint(value);
#define VB_GLSL_SELECTOR_VERTEX(name, value, what) const uint kVertex##name = uint(value);
VB_SURFACE_SHADERS(VB_GLSL_SELECTOR_SURFACE)
VB_VERTEX_SHADERS(VB_GLSL_SELECTOR_VERTEX)
#endif

#endif
