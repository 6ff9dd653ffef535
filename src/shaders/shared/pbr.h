// glTF 2.0 metallic-roughness onto the paper's BRDF (Listing 1: diffuse RGB,
// specular RGB, a Blinn-Phong exponent), one definition for the loader's
// constant materials and the Pbr surface shader's per-texel values.
//   diffuse  = baseColor * (1 - metallic)
//   specular = mix(0.04, baseColor, metallic)   (F0 of dielectrics and metals)
//   exponent = 2 / alpha^2 - 2, alpha = roughness^2 (the Blinn-Phong lobe of a
//              Beckmann/GGX lobe of that roughness; Walter et al. 2007, eq. 30)
#ifndef VB_PBR_H
#define VB_PBR_H
#include "prelude.h"

VB_NAMESPACE_BEGIN

VB_CONST float kDielectricF0 = 0.04f;
VB_CONST float kMinRoughness = 0.03f;  // keeps the exponent finite
VB_CONST float kMaxPbrExponent = 1024.0f;

VB_INLINE float exponentFromRoughness(float roughness) {
    float r = max(roughness, kMinRoughness);
    return clamp(2.0f / (r * r * r * r) - 2.0f, 1.0f, kMaxPbrExponent);
}

VB_NAMESPACE_END
#endif
