// The push constants of a patch draw's stages (patch.{vert,tesc,tese}.glsl):
// SURFACE builds are the G-buffer's and forward's draws, the others the
// visibility pass's and the depth prepass's.
#ifndef VB_PATCH_DRAW_GLSL
#define VB_PATCH_DRAW_GLSL
#if SURFACE
layout(push_constant, scalar) uniform Push { SurfaceDraw draw; };
#else
layout(push_constant, scalar) uniform Push { VisibilityDraw draw; };
#endif
#endif
