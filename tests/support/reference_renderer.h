// CPU reference renderer: an independent statement of what every pipeline's
// image should be, written from the definitions (shading fragments, Vulkan
// sampling rules) in plain C++ and double precision, sharing no source with
// the shaders. Tests compare the GPU pipelines against it.
//
// Visibility by ray casting (its own Embree scene) at the standard sample
// locations; one shading record per unique (instance, triangle) among a
// pixel's samples, weighted by sample count and shaded at the pixel centre
// (paper §3.3); background samples take the clear colour; every scene light
// is evaluated (no culling: the windowed falloff is what makes culling exact).
// Transparent (alphaMode BLEND) triangles in front of a sample's opaque
// surface are each shaded once per pixel at its centre, composited per sample
// in the order they are drawn (instances back to front by the distance to
// their bounds' centre, triangles in index order) and resolved; what they
// transmit multiplies the opaque pixel.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "core/image_io.h"
#include "scene/scene.h"

typedef struct RTCDeviceTy* RTCDevice;
typedef struct RTCSceneTy* RTCScene;

namespace vb::test::ref {

inline constexpr uint32_t kNone = 0xFFFFFFFFu;

// Vulkan spec, "Multisampling" > "Standard sample locations", in pixel units
// (origin at the pixel's top-left corner). 1, 2, 4, 8 or 16 samples.
std::vector<glm::dvec2> standardSampleLocations(uint32_t samples);

// Vulkan spec, "Scale Factor Operation, Level-of-Detail Operation and Image
// Level(s) Selection": lambda_base = log2(rho_max) from the uv gradients in
// texels of level 0 (the exact, non-approximated rho).
double lodLambda(const Texture& tex, glm::dvec2 dUVdx, glm::dvec2 dUVdy);

// textureGrad(): level selection, magnification/minification filter, mip
// blend and wrap per the Vulkan spec ("Texel Filtering", "Wrapping
// Operation"); RGB decoded from sRGB before filtering, alpha linear.
// `lodShift` is added to lambda (tests use it to show a one-level shift is visible).
glm::dvec4 sampleTextureGrad(const Texture& tex, glm::dvec2 uv, glm::dvec2 dUVdx, glm::dvec2 dUVdy, double lodShift = 0.0);

// The sRGB transfer function (IEC 61966-2-1) to 8 bits, clamped, rounded to nearest.
uint8_t encodeSrgb8(double linear);
double decodeSrgb8(uint8_t v);

struct Settings {
    uint32_t width = 320, height = 180, samples = 1;
    Camera camera;
    float time = 0.0f;
    double lodShift = 0.0;  // added to every texture lookup's lambda (negative controls in tests)
    // Where the uv differentials come from: the visibility pipeline's rays
    // through the next pixel centres (on the triangle's plane), or a raster
    // pipeline's 2x2-quad differences (fine dFdx/dFdy: along the pixel's own
    // row and column of the quad, what llvmpipe computes).
    enum class Derivatives { NeighbourRays, QuadFine } derivatives = Derivatives::NeighbourRays;
    // Transparent layers: back to front by the sorted pass's per-instance
    // order, forward-shaded (quad differences); or by depth along each
    // sample's ray, the nearest `maxLayers` of them, shaded as the visibility
    // buffer shades records (--transparency oit: alpha still from quads, as
    // its transparent visibility pass evaluates it).
    enum class LayerOrder { Instances, Depth } layerOrder = LayerOrder::Instances;
    uint32_t maxLayers = UINT32_MAX;
};

// What the tests read: the resolved linear colour, its sRGB 8-bit encoding
// (what readColorRGBA8 returns for the GPU), and per-pixel facts.
struct Frame {
    uint32_t width = 0, height = 0, samples = 0;
    std::vector<glm::dvec3> linear;     // per pixel
    Rgba8Image srgb;
    std::vector<uint8_t> lightReached;  // per pixel: 1 if any light's window is open at any of its records
    std::vector<glm::uvec2> ids;        // per sample (instance, triangle); kNone twice for background
};

// Camera rays exactly as the definition of the frame constants: view basis
// from position/target/up, tan(fov/2) and the aspect ratio, NDC y downwards.
struct CameraRays {
    CameraRays(const Camera& camera, uint32_t width, uint32_t height);
    glm::dvec3 origin, forward, right, down;  // right, down scaled by tan(fov/2) (x aspect)
    uint32_t width, height;
    double nearPlane, farPlane;
    glm::dvec3 through(glm::dvec2 pixel) const;  // unnormalized, forward component 1
};

class Renderer {
public:
    // World-space geometry at `time` (its own vertex shaders: transform and
    // foliage sway).
    Renderer(const Scene& scene, float time);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    Frame render(const Settings& s) const;

    // The triangle's world-space corners (its own vertex shader).
    std::array<glm::dvec3, 3> triangle(uint32_t instance, uint32_t tri) const;
    // View-space depth (distance along the camera's forward axis) of the point
    // where the ray through `pixel` meets the plane of (instance, tri).
    double viewDepth(const CameraRays& rays, glm::dvec2 pixel, uint32_t instance, uint32_t tri) const;
    // Same, the world-space point.
    glm::dvec3 planePoint(const CameraRays& rays, glm::dvec2 pixel, uint32_t instance, uint32_t tri) const;

private:
    struct TexCoords {
        glm::dvec2 uv0, dx0, dy0;  // the mesh's coordinates and their pixel differentials
        glm::dvec2 uv1, dx1, dy1;  // TEXCOORD_1 (Mesh::extras) and its differentials, zero without extras
        glm::dvec2 uv, dx, dy;     // after the material's transform (the base color texture's)
        glm::dvec3 dpx, dpy;       // the surface point's differentials, by the same rule as uv's
        glm::dvec4 color{1.0};     // COLOR_0 at the pixel centre (Material::vertexColors), else white
    };
    std::array<const Vertex*, 3> corners(uint32_t instance, uint32_t tri) const;  // the mesh's vertices
    TexCoords texCoords(const Settings& s, const CameraRays& rays, glm::uvec2 pixel, uint32_t instance, uint32_t tri) const;
    glm::dvec3 shadeRecord(const Settings& s, const CameraRays& rays, glm::uvec2 pixel, uint32_t instance, uint32_t tri, bool& lit) const;
    // With `layers`, also the transparent (Material::blend) triangles in front
    // of the opaque surface it returns, as (instance, triangle).
    glm::uvec2 cast(const CameraRays& rays, glm::dvec2 sample, std::vector<glm::uvec2>* layers = nullptr) const;
    // What a pixel's transparent layers add and transmit (transparent_pass).
    glm::dvec3 compositeLayers(const Settings& s, const CameraRays& rays, glm::uvec2 pixel,
                               const std::vector<std::vector<glm::uvec2>>& sampleLayers, glm::dvec3 opaque) const;

    const Scene& scene_;
    float time_;
    std::vector<std::vector<glm::dvec3>> positions_;  // per instance, per mesh vertex
    std::vector<glm::dmat3> normalToWorld_;           // per instance
    std::vector<bool> mirrored_;                      // per instance: the transform flips winding
    std::vector<uint32_t> drawRank_;                  // per transparent instance: its place back to front
    bool transparency_ = false;
    RTCDevice device_ = nullptr;
    RTCScene rtc_ = nullptr;
};

// Per-tile light lists by the rule of the light-cull pass (16x8 tiles, depth
// bounds, 32-cell depth mask, tile frustum planes and view-space box), from
// per-sample view depths (0 = background), row-major, samples innermost.
// Margins for borderline cases: `radiusScale` scales every radius;
// `depthSlop` treats each sample's depth as uncertain by that relative
// amount: > 0 marks every depth cell it might fall in (lists that may hold a
// light), < 0 only cells it surely falls in (lists that must hold it).
std::vector<std::vector<uint32_t>> cullTileLights(const Scene& scene, const CameraRays& rays, uint32_t samples,
                                                  const std::vector<double>& sampleViewDepth, double radiusScale,
                                                  double depthSlop);

}  // namespace vb::test::ref
