// Internal toolkit of the procedural scenes (procedural.h): a portable PRNG,
// value noise, a mesh builder for flat-shaded geometry and texture makers.
// Everything is deterministic: same binary, same bytes.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace vb::procgen {

// splitmix64. Not a std:: distribution: those differ between standard
// libraries, and the scenes must be identical everywhere.
struct Rng {
    uint64_t state;
    explicit Rng(uint64_t seed) : state(seed) {}
    uint64_t next() {
        uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    float uniform() { return float(next() >> 40) * (1.0f / 16777216.0f); }  // [0, 1)
    float range(float lo, float hi) { return lo + (hi - lo) * uniform(); }
    uint32_t below(uint32_t n) { return uint32_t(((next() >> 32) * n) >> 32); }  // [0, n)
    bool chance(float p) { return uniform() < p; }
    glm::vec3 unitVector();
    glm::vec2 inDisk(float radius);
};

// Value noise in [0, 1] on an integer lattice that repeats every `period`
// cells (textures tile); fbm sums octaves, doubling frequency and period.
float valueNoise(float x, float y, int period, uint32_t seed);
float fbm(float x, float y, int period, int octaves, uint32_t seed);

// Flat-shaded geometry. Every primitive takes the side its front face must
// look at: the winding is made counter-clockwise seen from there, so winding,
// normal and outside always agree.
class MeshBuilder {
public:
    explicit MeshBuilder(std::string name, bool soup = false);
    // soup: quads become two independent triangles (3 vertices per triangle).
    void reserve(size_t vertices, size_t triangles);
    void triangle(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec2 ua, glm::vec2 ub, glm::vec2 uc,
                  const glm::vec3& front);
    // Triangle with planar UVs (world metres * uvScale) along its dominant axis.
    void triangle(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& front, float uvScale);
    void quad(const glm::vec3 p[4], const glm::vec2 uv[4], const glm::vec3& front);
    // Box of half extents `half` in the rigid frame `frame`: 24 vertices, 12
    // triangles. UVs in metres * uvScale; side faces have v up the frame's y.
    void box(const glm::mat4& frame, const glm::vec3& half, float uvScale = 1.0f);
    // Axis-aligned box from min to max corner.
    void box(const glm::vec3& lo, const glm::vec3& hi, float uvScale = 1.0f);
    // Bar of cross-section `width` x `height` from p0 to p1; its width runs
    // along `side` (made perpendicular to the bar).
    void bar(const glm::vec3& p0, const glm::vec3& p1, float width, float height, const glm::vec3& side,
             float uvScale = 1.0f);
    // Tapered tube from a to b with `sides` flat sides and optional end caps;
    // u = arc length, v = length along the axis (metres * uvScale).
    void tube(const glm::vec3& a, const glm::vec3& b, float ra, float rb, int sides, bool capA, bool capB,
              float uvScale, float twist = 0.0f);
    // Faceted rock: icosphere with `subdivisions`, radially jittered, scaled
    // by `radii` and placed by `frame`. Always triangle soup.
    void rock(const glm::mat4& frame, const glm::vec3& radii, int subdivisions, float jitter, Rng& rng,
              float uvScale = 1.0f);
    // Smooth-shaded parametric surface, the way curved real content is
    // modelled: (nu + 1) x (nv + 1) shared vertices at position(s, t) for s, t
    // in [0, 1], uv = (s, t) * uvSize, normals the area-weighted normals of
    // the faces around each vertex (front: cross(dP/ds, dP/dt)). wrapS joins
    // the normals of s = 0 and s = 1 (lathes, tubes). Triangles of no area
    // (a pole) are left out.
    void surface(int nu, int nv, const std::function<glm::vec3(float s, float t)>& position, glm::vec2 uvSize,
                 bool wrapS = false);
    // Surface of revolution about the frame's +y: profile(t) = (radius, height)
    // for t in [0, 1], `sides` around; normals face away from the axis where
    // the height rises with t.
    void lathe(const glm::mat4& frame, int sides, int rows, const std::function<glm::vec2(float t)>& profile,
               glm::vec2 uvSize);

    size_t vertexCount() const { return mesh_.vertices.size(); }
    size_t triangleCount() const { return mesh_.indices.size() / 3; }
    bool empty() const { return mesh_.indices.empty(); }
    Mesh take() { return std::move(mesh_); }

private:
    uint32_t vertex(const glm::vec3& p, const glm::vec3& n, const glm::vec2& uv);
    Mesh mesh_;
    bool soup_;
};

// Rigid frame: translation, then rotation by `yaw` about +y, then `tilt`
// radians about the rotated +x.
glm::mat4 frame(const glm::vec3& position, float yaw = 0.0f, float tilt = 0.0f);

// Procedural RGBA8 256x256 textures with full mip chains; seeds fixed inside.
Texture concreteTexture();
Texture woodPlankTexture();
Texture cardboardTexture();
Texture leafTexture();
Texture barkTexture();
Texture groundTexture();
// Height maps for patches (shared/patch.h): fbm of `octaves` octaves over a
// `period`-cell lattice in R (linear, tiling), and the tangent-space normal
// map of that surface where a height of 1 rises `rise` times the distance one
// unit of texture coordinates spans (displacement / world units per uv).
Texture heightTexture(const char* name, int period, int octaves, uint32_t seed);
Texture heightNormalTexture(const Texture& height, float rise);

// glTF metallic-roughness content made at load (the atrium, the props): one
// pattern evaluated per texel gives every map of a material, so its colour,
// relief and roughness agree. Maps are stored and filtered as file textures
// are: base color (and emissive) sRGB, normal, metal-rough and occlusion
// linear, each with generateMips' full chain.
struct PbrTexel {
    glm::vec3 color{0.5f};  // base color, sRGB-encoded [0, 1]
    float alpha = 1.0f;     // base color alpha (alpha-masked materials)
    float height = 0.5f;    // relief in [0, 1], turned into the normal map
    float metallic = 0.0f, roughness = 0.8f;
    float occlusion = 1.0f;   // only with PbrMaps::kOcclusion
    glm::vec3 emissive{0.0f};  // sRGB-encoded, only with PbrMaps::kEmissive
};
struct PbrMaps {
    enum Extra : uint32_t { kNone = 0, kOcclusion = 1, kEmissive = 2 };
    int32_t baseColor = -1, normal = -1, metalRough = -1, occlusion = -1, emissive = -1;
};
// Adds the maps of `texel(u, v)` (u, v in [0, 1), tiling when the pattern
// does) at size x size. `rise`: how far a height of 1 rises per unit of
// texture coordinates, which sets the normal map's slopes.
PbrMaps addPbrMaps(Scene& scene, const std::string& name, uint32_t size, float rise, uint32_t extra,
                   const std::function<PbrTexel(float u, float v)>& texel);
// The Material a glTF metallic-roughness material with these maps becomes
// (gltf_loader.cpp): SurfaceShader::Pbr, factors 1 (the maps hold the
// values), normal scale 1, emissive factor `emissive` where there is an
// emissive map, alpha MASK at `alphaCutoff` (< 0: opaque).
Material pbrMaterial(const std::string& name, const PbrMaps& maps, float alphaCutoff = -1.0f,
                     glm::vec3 emissive = glm::vec3(0.0f));

// Scene helpers: append and return the index.
uint32_t add(Scene& scene, Material material);
uint32_t add(Scene& scene, Mesh mesh);
uint32_t add(Scene& scene, Texture texture);
void addInstance(Scene& scene, uint32_t mesh, uint32_t material, const glm::mat4& transform = glm::mat4(1.0f));

Scene makeWarehouse();
Scene makeEcosystem();
// materialCount: 4 is the paper's scene; 1 gives every sphere one material,
// a multiple of 4 splits the four into copies of identical parameters
// ("spheres-<N>m", the material-count sweep).
Scene makeSpheres(uint32_t materialCount = 4);
// The transparency benchmark: an opaque room, tinted panes and soft particles.
Scene makeGlass();
// Patches (paper §5.1): displaced terrain and rocks, and the spheres scene's
// cloud as Phong-tessellated patch spheres, under the spheres' lights.
Scene makeTessellated();
// Real content the project owns: an architectural interior of 25 PBR
// materials (stone, brick, plaster, fabric, wood, metal; alpha-masked
// plants) under a few point and spot lights and the sun, and a few PBR
// objects on an empty background.
Scene makeAtrium();
Scene makeProps();
// The triangle-size sweep: a camera-facing grid of equal triangles of
// `pixelArea` pixels each at a frame `frameHeight` pixels tall, clustered.
Scene makeTriangleGrid(float pixelArea, uint32_t frameHeight);
std::string triangleGridName(float pixelArea);  // "triangles-<A>px"

}  // namespace vb::procgen
