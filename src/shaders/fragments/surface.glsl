// ShadeSurface (paper Figure 3): the material's surface shader. Texture
// lookups take explicit uv gradients so every pipeline samples the same mip:
// analytic ray differentials in the visibility pipeline, hardware dFdx/dFdy
// in raster pipelines.
#ifndef VB_FRAGMENT_SURFACE
#define VB_FRAGMENT_SURFACE


// The selectors kSurface<Name> come from shared/scene_types.h (common.glsl).

struct Surface {
    vec3 position;
    vec3 normal;     // normalized, normal-mapped, on the side facing the viewer
    vec3 diffuse;
    vec3 specular;
    float exponent;
    vec3 emissive;
    float occlusion;  // ambient occlusion, on the ambient term only
};

// A pixel's footprint on the surface: the uv and world-position differences
// to the neighbouring pixel centres (hardware dFdx/dFdy in raster pipelines,
// ray differentials in the visibility pipeline).
struct Footprint {
    vec2 dUVdx;
    vec2 dUVdy;
    vec2 dUV1dx;  // TEXCOORD_1's (kMapUv1 materials)
    vec2 dUV1dy;
    vec3 dPdx;
    vec3 dPdy;
};

// Passes that only light a stored surface (G-buffer lighting) stop here.
#ifndef VB_SURFACE_STRUCT_ONLY

// Which maps the material samples (kMap* bits): a specialization constant, so
// a material without a map has no code for it.
layout(constant_id = kSpecMaterialMaps) const uint MATERIAL_MAPS = 0u;

// Per-material textures (set 2), a 1x1 white texture where a material has none.
layout(set = kSetMaterial, binding = kBindMaterialTexture) uniform sampler2D materialTexture;
layout(set = kSetMaterial, binding = kBindEmissiveTexture) uniform sampler2D emissiveTexture;
layout(set = kSetMaterial, binding = kBindMetalRoughTexture) uniform sampler2D metalRoughTexture;
layout(set = kSetMaterial, binding = kBindOcclusionTexture) uniform sampler2D occlusionTexture;
layout(set = kSetMaterial, binding = kBindNormalTexture) uniform sampler2D normalTexture;
// The same material's parameters as materials[draw.material] (every pass binds
// set 2 per material), as a uniform block: the deferred shading passes
// (shade_record.glsl) read it, one load for all invocations where a storage
// buffer costs one per invocation on some devices (atrium on lavapipe, 1080p:
// bins 7%, material-depth 12% faster). The raster surface passes keep
// materials[]: there the block measured 10-40% slower on lavapipe.
layout(set = kSetMaterial, binding = kBindMaterialParams, scalar) uniform MaterialParams { GpuMaterial boundMaterial; };

float hash12(vec2 p) {
    vec3 p3 = fract(vec3(p.xyx) * 0.1031);
    p3 += dot(p3, p3.yzx + 33.33);
    return fract((p3.x + p3.y) * p3.z);
}

float valueNoise(vec2 p) {
    vec2 i = floor(p), f = fract(p);
    vec2 u = f * f * (3.0 - 2.0 * f);
    return mix(mix(hash12(i), hash12(i + vec2(1, 0)), u.x), mix(hash12(i + vec2(0, 1)), hash12(i + vec2(1, 1)), u.x), u.y);
}

// Box-filtered checker: fades to grey as the footprint grows, so it does not alias.
float filteredChecker(vec2 p, vec2 dpdx, vec2 dpdy) {
    vec2 w = max(abs(dpdx), abs(dpdy)) + 1e-5;
    vec2 i = 2.0 * (abs(fract((p - 0.5 * w) * 0.5) - 0.5) - abs(fract((p + 0.5 * w) * 0.5) - 0.5)) / w;
    return 0.5 - 0.5 * i.x * i.y;
}

// A texture's coordinates, TEXCOORD_0 or TEXCOORD_1, and their differences
// across the footprint; without kMapUv1 the choice folds away.
bool readsUv1(uint texCoord) { return (MATERIAL_MAPS & kMapUv1) != 0u && texCoord == 1u; }
vec2 texCoordOf(uint texCoord, ShadedVertex v) { return readsUv1(texCoord) ? v.uv1 : v.uv; }
vec2 texCoordDx(uint texCoord, Footprint f) { return readsUv1(texCoord) ? f.dUV1dx : f.dUVdx; }
vec2 texCoordDy(uint texCoord, Footprint f) { return readsUv1(texCoord) ? f.dUV1dy : f.dUVdy; }

// The material's texture coordinates: its affine transform, then the
// surface shader's scale; the same linear part for uv differentials.
vec2 materialUv(GpuMaterial m, vec2 uv) {
    return vec2(dot(m.uvRow0, vec3(uv, 1.0)), dot(m.uvRow1, vec3(uv, 1.0))) * m.params.xy;
}
vec2 materialUvDelta(GpuMaterial m, vec2 d) { return vec2(dot(m.uvRow0.xy, d), dot(m.uvRow1.xy, d)) * m.params.xy; }

// The material's alpha: opacity times the base texture's alpha (also the
// coverage of a transparent, alphaMode BLEND, material), and for
// surfaceAlpha times the vertex color's alpha. `uv` is the base texture's
// own coordinates (baseTexCoord's set); surfaceAlphaAt's callers multiply
// in the vertex alpha themselves.
float surfaceAlphaAt(GpuMaterial m, vec2 uv, vec2 dUVdx, vec2 dUVdy) {
    float a = m.opacity;
    if (m.textured != 0u)
        a *= textureGrad(materialTexture, materialUv(m, uv), materialUvDelta(m, dUVdx), materialUvDelta(m, dUVdy)).a;
    return a;
}
float surfaceAlpha(GpuMaterial m, ShadedVertex v, Footprint f) {
    float a = surfaceAlphaAt(m, texCoordOf(m.baseTexCoord, v), texCoordDx(m.baseTexCoord, f), texCoordDy(m.baseTexCoord, f));
    if ((MATERIAL_MAPS & kMapVertexColors) != 0u) a *= v.color.a;
    return a;
}
// Alpha testing (glTF alphaMode MASK), the same test in every raster pass
// that decides visibility: the visibility and depth passes and the G-buffer.
bool alphaDiscardedAt(GpuMaterial m, vec2 uv, vec2 dUVdx, vec2 dUVdy, float vertexAlpha) {
    return m.alphaCutoff >= 0.0 && surfaceAlphaAt(m, uv, dUVdx, dUVdy) * vertexAlpha < m.alphaCutoff;
}
bool alphaDiscarded(GpuMaterial m, ShadedVertex v, Footprint f) {
    return m.alphaCutoff >= 0.0 && surfaceAlpha(m, v, f) < m.alphaCutoff;
}

// A map's texel at uv through its own KHR_texture_transform.
vec2 transformUv(GpuUvTransform t, vec2 uv) { return vec2(dot(t.row0, vec3(uv, 1.0)), dot(t.row1, vec3(uv, 1.0))); }
vec2 transformUvDelta(GpuUvTransform t, vec2 d) { return vec2(dot(t.row0.xy, d), dot(t.row1.xy, d)); }
vec4 sampleMap(sampler2D map, GpuUvTransform t, ShadedVertex v, Footprint f) {
    return textureGrad(map, transformUv(t, texCoordOf(t.texCoord, v)), transformUvDelta(t, texCoordDx(t.texCoord, f)),
                       transformUvDelta(t, texCoordDy(t.texCoord, f)));
}

// The emissive texture's color at uv, white where the material has none.
vec3 emissiveTexel(GpuMaterial m, ShadedVertex v, Footprint f) {
    if ((MATERIAL_MAPS & kMapEmissive) == 0u) return vec3(1.0);
    return sampleMap(emissiveTexture, m.emissiveUv, v, f).rgb;
}

// Normal mapping without precomputed tangents (C. Schuler, "Normal Mapping
// without Precomputed Tangents", ShaderX5, 2006): the tangent frame is the
// gradient of u and of v along the surface, solved from the footprint's
// position and uv differences; on a triangle that is the triangle's own uv
// parametrisation, so every pipeline derives the same frame, and mirrored uvs
// flip it by themselves. glTF's tangent-space +Y points along decreasing v
// (its bitangent cross(N, T) * w for MikkTSpace tangents). `n` is the
// interpolated normal as the mesh orients it.
vec3 perturbNormal(vec3 n, vec3 tangentNormal, vec2 dUVdx, vec2 dUVdy, vec3 dPdx, vec3 dPdy) {
    vec3 dp2perp = cross(dPdy, n), dp1perp = cross(n, dPdx);
    // Cramer's rule for grad u, grad v on the plane normal to n, up to the
    // determinant's magnitude (the frame is normalized below); its sign
    // depends on the screen's handedness and is divided out.
    float det = dot(dPdx, dp2perp);
    float orient = det < 0.0 ? -1.0 : 1.0;
    vec3 t = orient * (dp2perp * dUVdx.x + dp1perp * dUVdy.x);   // along +u
    vec3 b = -orient * (dp2perp * dUVdx.y + dp1perp * dUVdy.y);  // along -v
    float len2 = max(dot(t, t), dot(b, b));
    if (!(len2 > 0.0)) return n;  // no uv variation: nothing to orient the map by
    vec3 p = (t * tangentNormal.x + b * tangentNormal.y) * inversesqrt(len2) + n * tangentNormal.z;
    return dot(p, p) > 0.0 ? normalize(p) : n;
}

// Normal mapping with the mesh's tangents (glTF TANGENT, MikkTSpace): the
// tangent made orthogonal to the interpolated normal, bitangent
// cross(normal, tangent) times its sign, as glTF defines them.
vec3 tangentFrameNormal(vec3 n, vec4 tangent, vec3 tangentNormal) {
    vec3 t = tangent.xyz - n * dot(n, tangent.xyz);
    float len2 = dot(t, t);
    if (!(len2 > 0.0)) return n;  // no tangent (or one along the normal): nothing to orient the map by
    t *= inversesqrt(len2);
    vec3 b = cross(n, t) * (tangent.w < 0.0 ? -1.0 : 1.0);
    vec3 p = t * tangentNormal.x + b * tangentNormal.y + n * tangentNormal.z;
    return dot(p, p) > 0.0 ? normalize(p) : n;
}

Surface ShadeSurface(uint shader, GpuMaterial m, ShadedVertex v, vec3 viewDir, Footprint f) {
    // glTF COLOR_0 multiplies the base color: every surface shader reads it
    // as m.diffuse (m is this call's copy).
    if ((MATERIAL_MAPS & kMapVertexColors) != 0u) m.diffuse *= v.color.rgb;
    Surface s;
    s.position = v.position;
    vec3 n = normalize(v.normal);
    vec3 shading = n;
    if ((MATERIAL_MAPS & kMapNormal) != 0u) {
        vec3 tn = sampleMap(normalTexture, m.normalUv, v, f).rgb * 2.0 - 1.0;
        tn.xy *= m.normalScale;
        if ((MATERIAL_MAPS & kMapTangents) != 0u)
            shading = tangentFrameNormal(n, v.tangent, tn);
        else
            shading = perturbNormal(n, tn, transformUvDelta(m.normalUv, texCoordDx(m.normalUv.texCoord, f)),
                                    transformUvDelta(m.normalUv, texCoordDy(m.normalUv.texCoord, f)), f.dPdx, f.dPdy);
    }
    s.normal = dot(n, viewDir) < 0.0 ? -shading : shading;  // two-sided lighting: a back face's normals reversed
    s.diffuse = m.diffuse;
    s.specular = m.specular;
    s.exponent = m.exponent;
    s.emissive = m.emissive * emissiveTexel(m, v, f);
    s.occlusion = 1.0;
    if ((MATERIAL_MAPS & kMapOcclusion) != 0u)
        s.occlusion = 1.0 + m.occlusionStrength * (sampleMap(occlusionTexture, m.occlusionUv, v, f).r - 1.0);
    vec2 uv = materialUv(m, texCoordOf(m.baseTexCoord, v));
    vec2 dx = materialUvDelta(m, texCoordDx(m.baseTexCoord, f)), dy = materialUvDelta(m, texCoordDy(m.baseTexCoord, f));
    if (shader == kSurfacePbr) {
        // glTF metallic-roughness (shared/pbr.h): the maps times the factors, per texel.
        vec3 base = m.diffuse;
        if (m.textured != 0u) base *= textureGrad(materialTexture, uv, dx, dy).rgb;
        float metallic = m.metallic, roughness = m.roughness;
        if ((MATERIAL_MAPS & kMapMetalRough) != 0u) {
            vec4 mr = sampleMap(metalRoughTexture, m.metalRoughUv, v, f);
            metallic *= mr.b;
            roughness *= mr.g;
        }
        s.diffuse = base * (1.0 - metallic);
        s.specular = mix(vec3(kDielectricF0), base, metallic);
        s.exponent = exponentFromRoughness(roughness);
    } else if (shader == kSurfaceTextured) {
        s.diffuse *= textureGrad(materialTexture, uv, dx, dy).rgb;
    } else if (shader == kSurfaceChecker) {
        s.diffuse *= mix(0.25, 1.0, filteredChecker(uv, dx, dy));
    } else if (shader == kSurfaceBrick) {
        vec2 b = uv;
        b.x += 0.5 * step(1.0, mod(floor(b.y), 2.0));
        vec2 f = fract(b);
        float mortar = step(0.06, f.x) * step(0.1, f.y);
        float tone = 0.8 + 0.4 * hash12(floor(b));
        s.diffuse = mix(vec3(0.55), m.diffuse * tone, mortar);
    } else if (shader == kSurfaceStripes) {
        float stripe = smoothstep(0.4, 0.5, abs(fract(uv.x) - 0.5));
        s.diffuse = mix(m.diffuse, vec3(0.9, 0.75, 0.1), stripe);
    } else if (shader == kSurfaceRings) {
        float r = length(v.position.xz * m.params.z);
        float ring = 0.5 + 0.5 * sin(r * m.params.x * 6.2831853 + 3.0 * valueNoise(uv * 4.0));
        s.diffuse *= mix(0.6, 1.0, ring);
    } else if (shader == kSurfaceNoise) {
        float nz = 0.5 * valueNoise(uv) + 0.25 * valueNoise(uv * 2.03) + 0.125 * valueNoise(uv * 4.01);
        s.diffuse *= 0.5 + nz;
    } else if (shader == kSurfaceNormalTint) {
        s.diffuse *= 0.75 + 0.25 * abs(n);
    } else if (shader == kSurfaceLeaf) {
        vec4 t = textureGrad(materialTexture, uv, dx, dy);
        s.diffuse *= t.rgb;
        s.specular *= t.a;
    }
    return s;
}
#endif  // VB_SURFACE_STRUCT_ONLY
#endif
