// Reads one sample of a visibility-buffer image bound as a sampled image.
// MS=1 builds bind a multisampled image (usampler2DMS), MS=0 a 1-sample one.
#ifndef VB_VIS_SAMPLING_GLSL
#define VB_VIS_SAMPLING_GLSL
#if MS
#define VB_USAMPLER usampler2DMS
#define VB_SAMPLER sampler2DMS
#define VB_FETCH(tex, p, s) texelFetch(tex, p, int(s))
#else
#define VB_USAMPLER usampler2D
#define VB_SAMPLER sampler2D
#define VB_FETCH(tex, p, s) texelFetch(tex, p, 0)
#endif
#endif
