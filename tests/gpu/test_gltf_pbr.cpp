// glTF PBR maps in every pipeline: generated files whose quad has a
// different texel on its left and right half, rendered and checked at
// chosen pixels against values computed by hand from the glTF 2.0 spec's
// definitions (metallic-roughness, occlusion, normal textures and their
// KHR_texture_transform) through the paper's BRDF (shared/pbr.h), and over
// the whole image against the CPU reference renderer. Each case also checks
// that dropping its map would move those pixels, so it fails if the feature
// is removed.
#include <cmath>
#include <filesystem>
#include <unistd.h>
#include <fstream>
#include <optional>

#include <fmt/format.h>
#include <webp/encode.h>

#include "core/image_compare.h"
#include "gltf_writer.h"
#include "gpu_test.h"
#include "reference_check.h"
#include "scene/gltf_loader.h"

namespace vb::test {
namespace {

using namespace vb::test::gltf;
namespace fs = std::filesystem;

constexpr uint32_t kSize = 64;  // square image; the quad spans pixels 4..59
constexpr double kPi = 3.14159265358979323846;

using Texel = std::array<uint8_t, 3>;
struct Map {
    Texel left, right;        // texel 0 (u < 0.5) and texel 1 of a 2x1 texture, NEAREST
    json extra = json::object();  // merged into the texture reference (scale, strength, extensions)
    bool webp = false;            // stored as a lossless WebP image (EXT_texture_webp) instead of a PNG
    bool dataUri = false;         // the WebP image in a data URI instead of a buffer view
};

struct Case {
    std::string name;
    glm::dvec3 baseFactor{1.0};
    std::optional<double> metallicFactor, roughnessFactor;  // unset: the glTF defaults (1, 1)
    std::optional<Map> base, metalRough, occlusion, normal;
    bool mirrored = false;  // u runs right to left across the quad
    // A TANGENT attribute (the same at every corner), which the normal map then uses.
    std::optional<glm::dvec4> tangent;
    // A TEXCOORD_1 attribute, (1 - u, v): a map whose reference has texCoord 1 reads it.
    bool uv1 = false;
    std::vector<Light> lights;
};

double srgbToLinear(uint8_t c) {
    double v = c / 255.0;
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

// A 2x1 RGBA image: PNG, or lossless WebP (libwebp).
std::vector<uint8_t> imageBytes(const Map& m) {
    std::vector<uint8_t> rgba = {m.left[0], m.left[1], m.left[2], 255, m.right[0], m.right[1], m.right[2], 255};
    if (!m.webp) return pngBytes(2, 1, rgba);
    uint8_t* out = nullptr;
    size_t n = WebPEncodeLosslessRGBA(rgba.data(), 2, 1, 8, &out);
    std::vector<uint8_t> bytes(out, out + n);
    WebPFree(out);
    return bytes;
}

// The quad [-1, 1]^2 at z = 0 facing +z, uv (0, 0) at the top left (or top
// right when mirrored), with the case's material; as .gltf text with data URIs.
std::string caseFile(const Case& c) {
    Bin bin;
    json d = quadDoc(bin, 1.0f, c.mirrored);
    json& attributes = d["meshes"][0]["primitives"][0]["attributes"];
    if (c.tangent) {
        std::vector<float> t;
        for (int i = 0; i < 4; ++i) t.insert(t.end(), {float(c.tangent->x), float(c.tangent->y), float(c.tangent->z), float(c.tangent->w)});
        attributes["TANGENT"] = addAccessor(d, addView(d, bin.add(t), 64), kFloat, 4, "VEC4");
    }
    if (c.uv1) {
        float u0 = c.mirrored ? 0.0f : 1.0f, u1 = 1.0f - u0;  // TEXCOORD_0's u reversed
        size_t off = bin.add(std::vector<float>{u0, 1, u1, 1, u1, 0, u0, 0});
        attributes["TEXCOORD_1"] = addAccessor(d, addView(d, off, 32), kFloat, 4, "VEC2");
    }
    d["samplers"] = json::array({{{"magFilter", 9728}, {"minFilter", 9728}}});
    json material = {{"name", c.name}, {"doubleSided", true}};
    json pbr = {{"baseColorFactor", {c.baseFactor.r, c.baseFactor.g, c.baseFactor.b, 1.0}}};
    if (c.metallicFactor) pbr["metallicFactor"] = *c.metallicFactor;
    if (c.roughnessFactor) pbr["roughnessFactor"] = *c.roughnessFactor;
    auto texture = [&](const Map& m) {
        // A WebP image in a buffer view, as GLB files store it, or in a data URI.
        std::vector<uint8_t> bytes = imageBytes(m);
        if (m.webp && m.dataUri) {
            d["images"].push_back({{"uri", "data:image/webp;base64," + base64(bytes)}});
        } else if (m.webp) {
            size_t off = bin.add(bytes);
            d["images"].push_back({{"bufferView", addView(d, off, bytes.size())}, {"mimeType", "image/webp"}});
        } else {
            d["images"].push_back({{"uri", "data:image/png;base64," + base64(bytes)}});
        }
        int image = int(d["images"].size() - 1);
        if (m.webp) {
            d["textures"].push_back({{"sampler", 0}, {"extensions", {{"EXT_texture_webp", {{"source", image}}}}}});
            d["extensionsRequired"] = json::array({"EXT_texture_webp"});
        } else {
            d["textures"].push_back({{"source", image}, {"sampler", 0}});
        }
        json ref = {{"index", int(d["textures"].size() - 1)}};
        ref.update(m.extra);
        return ref;
    };
    if (c.base) pbr["baseColorTexture"] = texture(*c.base);
    if (c.metalRough) pbr["metallicRoughnessTexture"] = texture(*c.metalRough);
    material["pbrMetallicRoughness"] = pbr;
    if (c.occlusion) material["occlusionTexture"] = texture(*c.occlusion);
    if (c.normal) material["normalTexture"] = texture(*c.normal);
    d["materials"] = json::array({material});
    d["extensionsUsed"] = json::array({"KHR_texture_transform", "EXT_texture_webp"});
    return embedded(d, bin);
}

// The camera of these tests: on +z, 2 units from the quads' plane, 60 degrees.
void lookAtTheQuads(Scene& s) {
    s.camera.position = {0, 0, 2};
    s.camera.target = {0, 0, 0};
    s.camera.up = {0, 1, 0};
    s.camera.fovYDegrees = 60;
    s.camera.nearPlane = 0.1f;
    s.camera.farPlane = 10.0f;
}

Scene loadCase(const Case& c) {
    fs::path p = fs::temp_directory_path() / fmt::format("visbuf_pbr_{}_{}.gltf", ::getpid(), c.name);
    std::ofstream(p) << caseFile(c);
    Scene s = loadGltf(p.string());
    fs::remove(p);
    s.lights = c.lights;
    lookAtTheQuads(s);
    return s;
}

// What the glTF 2.0 spec makes of one pixel of the quad (row `py`, column
// `px`), through the paper's BRDF; `drop` names a map to leave out.
glm::dvec3 expected(const Case& c, uint32_t px, uint32_t py, const std::string& drop = "") {
    double tanHalf = std::tan(kPi / 6.0);
    glm::dvec3 p(2.0 * tanHalf * ((2.0 * (px + 0.5)) / kSize - 1.0), -2.0 * tanHalf * ((2.0 * (py + 0.5)) / kSize - 1.0), 0.0);
    double u = c.mirrored ? (1.0 - p.x) / 2.0 : (p.x + 1.0) / 2.0;
    auto lookup = [&](const std::optional<Map>& m, double uu) -> std::optional<Texel> {
        if (!m) return std::nullopt;
        double shifted = m->extra.value("texCoord", 0) == 1 ? 1.0 - uu : uu;
        if (m->extra.contains("extensions")) shifted += m->extra["extensions"]["KHR_texture_transform"]["offset"][0].get<double>();
        return (shifted - std::floor(shifted)) < 0.5 ? m->left : m->right;
    };
    glm::dvec3 base = c.baseFactor;
    if (auto t = lookup(c.base, u); t && drop != "base") base *= glm::dvec3(srgbToLinear((*t)[0]), srgbToLinear((*t)[1]), srgbToLinear((*t)[2]));
    double metallic = c.metallicFactor.value_or(1.0), roughness = c.roughnessFactor.value_or(1.0);
    if (auto t = lookup(c.metalRough, u); t && drop != "metalRough") metallic *= (*t)[2] / 255.0, roughness *= (*t)[1] / 255.0;
    double occlusion = 1.0;
    if (auto t = lookup(c.occlusion, u); t && drop != "occlusion") {
        double strength = c.occlusion->extra.value("strength", 1.0);
        occlusion = 1.0 + strength * ((*t)[0] / 255.0 - 1.0);
    }
    glm::dvec3 n(0, 0, 1);
    if (auto t = lookup(c.normal, u); t && drop != "normal") {
        double scale = c.normal->extra.value("scale", 1.0);
        glm::dvec3 tn = glm::dvec3((*t)[0], (*t)[1], (*t)[2]) / 255.0 * 2.0 - 1.0;
        // Tangent along +u (world +x, or -x when mirrored), bitangent along -v
        // (world +y); or the file's tangent t and bitangent cross(n, t) * w.
        glm::dvec3 tangent(c.mirrored ? -1 : 1, 0, 0), bitangent(0, 1, 0);
        if (c.tangent) {
            tangent = glm::normalize(glm::dvec3(c.tangent->x, c.tangent->y, 0.0));
            bitangent = glm::cross(glm::dvec3(0, 0, 1), tangent) * (c.tangent->w < 0.0 ? -1.0 : 1.0);
        }
        n = glm::normalize(tangent * (tn.x * scale) + bitangent * (tn.y * scale) + glm::dvec3(0, 0, 1) * tn.z);
    }
    glm::dvec3 diffuse = base * (1.0 - metallic), specular = 0.04 + (base - 0.04) * metallic;
    double r = std::max(roughness, 0.03);
    double e = std::clamp(2.0 / (r * r * r * r) - 2.0, 1.0, 1024.0);
    glm::dvec3 view = glm::normalize(glm::dvec3(0, 0, 2) - p);
    glm::dvec3 color = 0.03 * occlusion * diffuse;
    for (const Light& l : c.lights) {
        glm::dvec3 d = glm::dvec3(l.position) - p;
        double d2 = glm::dot(d, d), window = std::clamp(1.0 - d2 / (double(l.radius) * l.radius), 0.0, 1.0);
        glm::dvec3 L = d / std::sqrt(d2), h = glm::normalize(L + view);
        double ndl = std::max(glm::dot(n, L), 0.0);
        double spec = std::pow(std::max(glm::dot(n, h), 0.0), e) * (e + 8.0) / (8.0 * kPi);
        color += (diffuse / kPi + specular * spec) * glm::dvec3(l.color) * (window * window / (1.0 + d2)) * ndl;
    }
    return color;
}

glm::ivec3 srgb(glm::dvec3 linear) {
    return {linearToSrgb8(float(linear.r)), linearToSrgb8(float(linear.g)), linearToSrgb8(float(linear.b))};
}

// Columns inside each half of the quad, clear of its middle and its edges; row 32.
constexpr uint32_t kRow = 32;
const std::vector<uint32_t> kColumns = {10, 16, 22, 42, 48, 54};

void checkCase(const Case& c, const std::vector<std::string>& maps) {
    Scene scene = loadCase(c);
    ASSERT_EQ(scene.materials.size(), 1u);
    // Each map must matter at a checked pixel, or this case could not see it dropped.
    for (const std::string& m : maps) {
        int moved = 0;
        for (uint32_t x : kColumns) {
            glm::ivec3 d = glm::abs(srgb(expected(c, x, kRow)) - srgb(expected(c, x, kRow, m)));
            moved = std::max({moved, d.r, d.g, d.b});
        }
        EXPECT_GE(moved, 8) << c.name << ": dropping the " << m << " map would not show";
    }
    ref::Renderer reference(scene, 0.0f);
    for (uint32_t samples : {1u, 4u}) {
        if (!gpu().info().supportsSamples(samples)) continue;
        FrameSettings s = smallFrame(scene, samples, kSize, kSize);
        GpuScene gs(gpu(), scene);
        for (PipelineKind kind : {PipelineKind::Visibility, PipelineKind::GBuffer, PipelineKind::Forward}) {
            const std::string label = fmt::format("{} {}spp {}", c.name, samples, pipelineName(kind));
            Rgba8Image img = renderWith(kind, gs, s).image;
            for (uint32_t x : kColumns) {
                glm::ivec3 want = srgb(expected(c, x, kRow));
                const uint8_t* got = &img.pixels[(kRow * kSize + x) * 4];
                for (int ch = 0; ch < 3; ++ch)
                    EXPECT_NEAR(int(got[ch]), want[ch], 3) << label << " pixel " << x << " channel " << ch;
            }
            expectNearReference(reference, img, s, kind, label);
        }
        expectSamePictures(gs, s, fmt::format("{} {}spp", c.name, samples));
    }
}

// A light in front of the quad, reaching all of it.
Light frontLight(glm::vec3 p, float intensity = 6.0f) { return {p, 20.0f, glm::vec3(intensity)}; }

// Most real assets: a metallic-roughness map and no metallicFactor (so 1):
// the map's B = 0 makes the surface a dielectric whose base color texture shows.
TEST_F(GpuTest, MetallicRoughnessMapWithoutFactorShowsTheBaseColorTexture) {
    Case c;
    c.name = "mr-no-factor";
    c.base = Map{{230, 40, 30}, {40, 200, 60}};
    c.metalRough = Map{{0, 128, 0}, {0, 128, 0}};
    c.lights = {frontLight({0, 0.3f, 1.5f})};
    checkCase(c, {"metalRough", "base"});
}

// EXT_texture_webp (a required extension): the WebP base color texture's
// texels reach the image (from a buffer view), and the metallic-roughness
// map is WebP too (from a data URI).
TEST_F(GpuTest, WebpTexturesReachTheImage) {
    Case c;
    c.name = "webp";
    c.base = Map{{230, 40, 30}, {40, 200, 60}, json::object(), true};
    c.metalRough = Map{{0, 128, 0}, {0, 200, 255}, json::object(), true, true};  // in a data URI
    c.lights = {frontLight({0, 0.3f, 1.5f})};
    checkCase(c, {"metalRough", "base"});
}

// A metallic, smooth texel region reflects in the base color and has no
// diffuse term; a rough dielectric region has no highlight.
TEST_F(GpuTest, MetallicTexelsLookMetallicAndRoughTexelsHaveNoHighlight) {
    Case c;
    c.name = "metal-rough";
    c.baseFactor = {0.9, 0.55, 0.25};
    c.metalRough = Map{{0, 90, 255}, {0, 255, 0}};  // left: metal, roughness 0.35; right: dielectric, roughness 1
    c.metallicFactor = 1.0;
    // Mirror points at x = -0.5 (pixel 17) and x = +0.5 (pixel 46).
    c.lights = {frontLight({-1, 0, 2}, 1.0f), frontLight({1, 0, 2}, 1.0f)};
    checkCase(c, {"metalRough"});
    auto lum = [&](uint32_t x) { return glm::dot(expected(c, x, kRow), glm::dvec3(0.2126, 0.7152, 0.0722)); };
    EXPECT_GT(lum(17), 4.0 * lum(30)) << "no highlight on the smooth metal";
    EXPECT_LT(std::abs(lum(46) - lum(52)) / lum(46), 0.2) << "a highlight on the rough dielectric";
    glm::dvec3 highlight = expected(c, 17, kRow);
    EXPECT_GT(highlight.r, 2.5 * highlight.b) << "the metal's highlight is not tinted by its base color";
}

// The occlusion map darkens the ambient term only (its own texture
// transform shifts it by half the quad): unlit, the ambient term alone;
// lit, the direct light is unchanged.
TEST_F(GpuTest, OcclusionMapDarkensTheAmbientTermOnly) {
    for (bool lit : {false, true}) {
        Case c;
        c.name = lit ? "occlusion-lit" : "occlusion-unlit";
        c.baseFactor = {0.8, 0.7, 0.6};
        c.metallicFactor = 0.0;
        c.metalRough = Map{{0, 255, 0}, {0, 255, 0}};
        c.occlusion = Map{{255, 0, 0}, {40, 0, 0}};
        c.occlusion->extra = {{"strength", 0.9}, {"extensions", {{"KHR_texture_transform", {{"offset", {0.5, 0.0}}}}}}};
        if (lit) c.lights = {frontLight({0, 0, 1.5f}, 0.3f)};
        else c.lights = {{{100, 100, 100}, 1.0f, glm::vec3(1.0f)}};  // reaches nothing
        checkCase(c, {"occlusion"});
        if (!lit) {
            EXPECT_LT(expected(c, 16, kRow).r, 0.3 * expected(c, 48, kRow).r);  // the shifted map darkens the left
        }
    }
}

// A normal map tilting the normal towards +u (or -v) brightens the quad
// where it faces a light at its side, with uvs mirrored too: the tangent
// frame comes from the triangle's positions and texture coordinates.
TEST_F(GpuTest, NormalMapTiltsTheShadingNormalTheWayTheSpecSays) {
    for (bool mirrored : {false, true}) {
        Case c;
        c.name = mirrored ? "normal-x-mirrored" : "normal-x";
        c.baseFactor = {0.8, 0.8, 0.8};
        c.metallicFactor = 0.0;
        c.roughnessFactor = 1.0;
        c.mirrored = mirrored;
        c.normal = Map{{204, 128, 230}, {128, 128, 255}};  // left texel tilted to +x of tangent space, right flat
        c.lights = {frontLight({3, 0, 0.4f}, 8.0f)};
        checkCase(c, {"normal"});
        // The tilted texel faces the light (+x world) unless the uvs are mirrored, where +u is -x.
        uint32_t tilted = mirrored ? 48 : 16, flatTwin = mirrored ? 16 : 48;
        double gain = expected(c, tilted, kRow).r / expected(c, tilted, kRow, "normal").r;
        if (mirrored) EXPECT_LT(gain, 0.8) << c.name;
        else EXPECT_GT(gain, 1.25) << c.name;
        EXPECT_NEAR(expected(c, flatTwin, kRow).r, expected(c, flatTwin, kRow, "normal").r, 2e-3);
    }
    Case y;
    y.name = "normal-y-scaled";
    y.baseFactor = {0.8, 0.8, 0.8};
    y.metallicFactor = 0.0;
    y.normal = Map{{128, 230, 204}, {128, 26, 204}};  // +Y (towards -v, up) on the left, -Y on the right
    y.normal->extra = {{"scale", 0.7}};
    y.lights = {frontLight({0, 3, 0.4f}, 8.0f)};
    checkCase(y, {"normal"});
    EXPECT_GT(expected(y, 16, kRow).r, 1.5 * expected(y, 48, kRow).r) << "+Y does not face the light above";
}

// The file's TANGENT orients the normal map instead of the uv-derived frame:
// a tangent along world +y (the uvs' frame has +u along +x) turns a texel
// tilted to tangent-space +Y towards world -x, or +x with w = -1 (a
// mirrored bitangent); a light on the +x side shows which.
TEST_F(GpuTest, NormalMapUsesTheFilesTangents) {
    for (double w : {1.0, -1.0}) {
        Case c;
        c.name = w > 0 ? "tangent" : "tangent-w-negative";
        c.baseFactor = {0.8, 0.8, 0.8};
        c.metallicFactor = 0.0;
        c.roughnessFactor = 1.0;
        c.tangent = glm::dvec4(0, 1, 0, w);
        c.normal = Map{{128, 230, 204}, {128, 128, 255}};  // left texel tilted to +Y of tangent space, right flat
        c.lights = {frontLight({3, 0, 0.4f}, 8.0f)};
        checkCase(c, {"normal"});
        double gain = expected(c, 16, kRow).r / expected(c, 16, kRow, "normal").r;
        if (w > 0) {
            EXPECT_LT(gain, 0.8) << c.name << ": +Y should face away from the light (world -x)";
        } else {
            EXPECT_GT(gain, 1.25) << c.name << ": +Y should face the light (world +x)";
        }
        Case derived = c;
        derived.tangent.reset();  // the uv frame's +Y is world +y: no change towards the light at +x
        double derivedGain = expected(derived, 16, kRow).r / expected(derived, 16, kRow, "normal").r;
        EXPECT_GT(std::abs(gain - derivedGain), 0.2) << c.name << ": the file's tangent does not differ from the derived one";
    }
}

// TEXCOORD_1: the occlusion and metallic-roughness maps read the second
// coordinates (u reversed) while the base color reads the first, as real
// assets bake occlusion into a second uv set. Unlit, so the ambient term
// shows all three maps (the metal half has no diffuse, so it is black).
TEST_F(GpuTest, TexturesNamingTexCoord1ReadTheSecondCoordinates) {
    Case c;
    c.name = "texcoord1";
    c.uv1 = true;
    c.baseFactor = {0.8, 0.7, 0.6};
    c.base = Map{{230, 40, 30}, {40, 200, 60}};
    c.metalRough = Map{{0, 255, 0}, {0, 80, 255}};  // read through TEXCOORD_1: the metal shows on the left
    c.metalRough->extra = {{"texCoord", 1}};
    c.metallicFactor = 1.0;
    c.occlusion = Map{{128, 0, 0}, {255, 0, 0}};  // through TEXCOORD_1: the right (dielectric) half half occluded
    c.occlusion->extra = {{"texCoord", 1}, {"strength", 1.0}};
    c.lights = {{{100, 100, 100}, 1.0f, glm::vec3(1.0f)}};  // reaches nothing: the ambient term shows every map
    checkCase(c, {"occlusion", "metalRough", "base"});
    Case first = c;  // the same maps on TEXCOORD_0 would put the metal on the right
    first.metalRough->extra = json::object();
    first.occlusion->extra = {{"strength", 1.0}};
    int moved = 0;
    for (uint32_t x : kColumns) {
        glm::ivec3 d = glm::abs(srgb(expected(c, x, kRow)) - srgb(expected(first, x, kRow)));
        moved = std::max({moved, d.r, d.g, d.b});
    }
    EXPECT_GE(moved, 8) << "TEXCOORD_1 and TEXCOORD_0 would give the same picture";
}

// ---- vertex colors (glTF COLOR_0) ---------------------------------------------

constexpr uint32_t kColorW = 96, kColorH = 48;

// Three quads side by side at x = -1, 0, 1 (half size 0.45, facing +z), white
// base color, COLOR_0 as normalized UNSIGNED_BYTE RGBA: opaque, red at the
// bottom corners and green at the top; alpha-tested (cutoff 0.5), grey with
// alpha 0 at the left corners and 1 at the right; blended, blue with alpha
// 0.5. Without `colors` the same file has no COLOR_0.
Scene vertexColorScene(bool colors) {
    Bin bin;
    json d = doc();
    const float h = 0.45f;
    size_t pos = bin.add(std::vector<float>{-h, -h, 0, h, -h, 0, h, h, 0, -h, h, 0});
    size_t nrm = bin.add(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1});
    size_t idx = bin.add(std::vector<uint32_t>{0, 1, 2, 0, 2, 3});
    int pa = addAccessor(d, addView(d, pos, 48), kFloat, 4, "VEC3");
    d["accessors"][pa]["min"] = {-h, -h, 0};
    d["accessors"][pa]["max"] = {h, h, 0};
    int na = addAccessor(d, addView(d, nrm, 48), kFloat, 4, "VEC3");
    int ia = addAccessor(d, addView(d, idx, 24), kUInt, 6, "SCALAR");
    // Corners in order (-,-), (+,-), (+,+), (-,+).
    const std::vector<std::vector<uint8_t>> corners = {
        {255, 0, 0, 255, 255, 0, 0, 255, 0, 255, 0, 255, 0, 255, 0, 255},
        {200, 200, 200, 0, 200, 200, 200, 255, 200, 200, 200, 255, 200, 200, 200, 0},
        {0, 0, 255, 128, 0, 0, 255, 128, 0, 0, 255, 128, 0, 0, 255, 128}};
    json opaque = {{"name", "opaque"}, {"doubleSided", true},
                   {"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 1}}, {"metallicFactor", 0.0}}}};
    json masked = opaque, blended = opaque;
    masked["name"] = "masked", masked["alphaMode"] = "MASK", masked["alphaCutoff"] = 0.5;
    blended["name"] = "blended", blended["alphaMode"] = "BLEND";
    d["materials"] = json::array({opaque, masked, blended});
    for (int q = 0; q < 3; ++q) {
        json attributes = {{"POSITION", pa}, {"NORMAL", na}};
        if (colors)
            attributes["COLOR_0"] = addAccessor(d, addView(d, bin.add(corners[size_t(q)]), 16), kUByte, 4, "VEC4", 0, true);
        d["meshes"].push_back({{"primitives", json::array({{{"attributes", attributes}, {"indices", ia}, {"material", q}}})}});
        d["nodes"].push_back({{"mesh", q}, {"translation", {q - 1.0, 0, 0}}});
    }
    d["scenes"] = json::array({{{"nodes", {0, 1, 2}}}});
    d["scene"] = 0;
    fs::path p = fs::temp_directory_path() / fmt::format("visbuf_colors_{}_{}.gltf", ::getpid(), colors);
    std::ofstream(p) << embedded(d, bin);
    Scene s = loadGltf(p.string());
    fs::remove(p);
    s.lights = {frontLight({0, 0, 2}, 6.0f)};
    lookAtTheQuads(s);
    return s;
}

// The pixel over world point (x, y) at z = 0 (camera at z = 2, 60 degrees, 2:1).
glm::ivec3 pixelAt(const Rgba8Image& img, double x, double y) {
    const double halfH = 2.0 * std::tan(kPi / 6.0), halfW = halfH * kColorW / kColorH;
    uint32_t px = uint32_t((x / halfW + 1.0) * 0.5 * kColorW), py = uint32_t((1.0 - y / halfH) * 0.5 * kColorH);
    const uint8_t* p = &img.pixels[(py * kColorW + px) * 4];
    return {p[0], p[1], p[2]};
}

// COLOR_0 multiplies the base color and alpha alike in every pipeline, every
// shading strategy and the transparent passes, as the reference renderer
// computes it; and the colors show: the opaque quad is red at the bottom and
// green at the top (grey without COLOR_0), the masked quad's left half is cut
// away by its vertex alpha, the blended quad is blue.
TEST_F(GpuTest, VertexColorsMultiplyTheBaseColorInEveryPipeline) {
    Scene scene = vertexColorScene(true);
    ASSERT_EQ(scene.materials.size(), 3u);
    for (const Material& m : scene.materials) EXPECT_TRUE(m.vertexColors) << m.name;
    ref::Renderer reference(scene, 0.0f);
    Rgba8Image plain;
    {
        Scene without = vertexColorScene(false);
        for (const Material& m : without.materials) EXPECT_FALSE(m.vertexColors) << m.name;
        GpuScene gs(gpu(), without);
        plain = renderWith(PipelineKind::Visibility, gs, smallFrame(without, 1, kColorW, kColorH)).image;
    }
    const glm::ivec3 background = pixelAt(plain, -2.2, 1.1);
    auto expectColorsShow = [&](const Rgba8Image& img, const std::string& label) {
        glm::ivec3 bottom = pixelAt(img, -1.0, -0.3), top = pixelAt(img, -1.0, 0.3);
        // At y = -0.3 COLOR_0 is 83% red and 17% green (sRGB-encoded: about 141 and 68 here).
        EXPECT_GT(bottom.r, bottom.g + 50) << label << ": the opaque quad's bottom is not red";
        EXPECT_GT(bottom.r, bottom.b + 50) << label << ": the opaque quad's bottom is not red";
        EXPECT_GT(top.g, top.r + 50) << label << ": the opaque quad's top is not green";
        EXPECT_EQ(pixelAt(img, -0.3, 0.0), background) << label << ": the vertex alpha did not cut the masked quad";
        EXPECT_NE(pixelAt(img, 0.3, 0.0), background) << label << ": the masked quad's opaque half is missing";
        glm::ivec3 blue = pixelAt(img, 1.0, 0.0);
        EXPECT_GT(blue.b, blue.r + 20) << label << ": the blended quad is not blue";
        EXPECT_GT(blue.b, blue.g + 20) << label;
    };
    {  // without COLOR_0: grey, and the masked quad whole
        glm::ivec3 grey = pixelAt(plain, -1.0, -0.3);
        EXPECT_LE(std::abs(grey.r - grey.g), 2) << "the plain quad is not grey";
        EXPECT_NE(pixelAt(plain, -0.3, 0.0), background) << "the plain masked quad is cut";
    }
    for (uint32_t samples : {1u, 4u}) {
        if (!gpu().info().supportsSamples(samples)) continue;
        FrameSettings s = smallFrame(scene, samples, kColorW, kColorH);
        GpuScene gs(gpu(), scene);
        Rgba8Image paper;
        for (PipelineKind kind : {PipelineKind::Visibility, PipelineKind::GBuffer, PipelineKind::Forward}) {
            const std::vector<ShadingStrategy> strategies =
                kind == PipelineKind::Visibility ? allShadingStrategies() : std::vector<ShadingStrategy>{s.shading};
            for (ShadingStrategy strategy : strategies) {
                FrameSettings fset = s;
                fset.shading = strategy;
                const std::string label = fmt::format("colors {}spp {} {}", samples, pipelineName(kind),
                                                      shadingName(strategy));
                Rgba8Image img = renderWith(kind, gs, fset).image;
                expectColorsShow(img, label);
                expectNearReference(reference, img, fset, kind, label);
                if (kind == PipelineKind::Visibility && strategy == ShadingStrategy::Paper) paper = img;
                if (kind == PipelineKind::Visibility && strategy != ShadingStrategy::Paper) {
                    ImageDifference d = compareImages(img, paper, kChannelThreshold);
                    EXPECT_GE(d.psnr, kMinPsnr) << label << " vs paper";
                    EXPECT_LE(d.fractionOver, kMaxFractionOver) << label << " vs paper";
                }
            }
        }
        {  // order-independent transparency reads the vertex alpha in its own visibility pass
            FrameSettings fset = s;
            fset.transparency = TransparencyMethod::Oit;
            Rgba8Image img = renderWith(PipelineKind::Visibility, gs, fset).image;
            const std::string label = fmt::format("colors {}spp visibility oit", samples);
            expectColorsShow(img, label);
            ImageDifference d = compareImages(img, paper, kChannelThreshold);
            EXPECT_GE(d.psnr, kMinPsnr) << label << " vs sorted";
        }
        expectSamePictures(gs, s, fmt::format("colors {}spp", samples));
    }
}

}  // namespace
}  // namespace vb::test
