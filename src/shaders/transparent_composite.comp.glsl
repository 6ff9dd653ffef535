#version 460
// The transparent layers over the opaque frame, in place:
// color = layers.rgb + layers.a * color, layers.a being their transmittance
// (transparent_pass.frag.glsl). Both are resolved, one value per pixel.
#include "common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = kSetPass, binding = kBindCompositeLayers) uniform sampler2D layers;
layout(set = kSetPass, binding = kBindCompositeColor, rgba16f) uniform image2D colorImage;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(p, ivec2(frame.width, frame.height)))) return;
    vec4 l = texelFetch(layers, p, 0);
    vec4 c = imageLoad(colorImage, p);
    imageStore(colorImage, p, vec4(l.rgb + l.a * c.rgb, c.a));
}
