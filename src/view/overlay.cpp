#include "view/overlay.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_vulkan.h>

namespace vb::view {

namespace {

void checkVk(VkResult r) {
    if (r != VK_SUCCESS) vkFail("ImGui Vulkan backend", r, __FILE__, __LINE__);
}

float srgbToLinear(float v) { return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); }

std::string bytesText(uint64_t b) {
    if (b >= (uint64_t(1) << 30)) return fmt::format("{:.2f} GiB", double(b) / double(uint64_t(1) << 30));
    if (b >= (uint64_t(1) << 20)) return fmt::format("{:.1f} MiB", double(b) / double(1 << 20));
    return fmt::format("{:.1f} KiB", double(b) / 1024.0);
}

// ImGui::Combo over a list of strings; true when the choice changed.
bool combo(const char* label, size_t& index, const std::vector<std::string>& items) {
    bool changed = false;
    if (ImGui::BeginCombo(label, items[index].c_str())) {
        for (size_t i = 0; i < items.size(); ++i) {
            if (ImGui::Selectable(items[i].c_str(), i == index)) {
                changed = i != index;
                index = i;
            }
        }
        ImGui::EndCombo();
    }
    return changed;
}

}  // namespace

const std::vector<PipelineKind>& viewPipelines() {
    static const std::vector<PipelineKind> kinds = {PipelineKind::Visibility, PipelineKind::GBuffer, PipelineKind::Forward};
    return kinds;
}

const std::vector<std::string>& debugViewNames() {
    static const std::vector<std::string> names = {"shaded", "ids", "instances", "materials", "tiles", "samples", "lights"};
    return names;
}

const std::vector<float>& resolutionScales() {
    static const std::vector<float> scales = {0.25f, 0.5f, 0.75f, 1.0f, 1.5f, 2.0f};
    return scales;
}

void TimeHistory::add(const FrameResult& frame, double cpuMs) {
    last_ = frame.passes;
    last_.push_back({"cpu frame", cpuMs});
    for (auto& p : last_) {
        auto& q = ms_[p.name];
        q.push_back(float(p.ms));
        if (q.size() > kFrames) q.pop_front();
    }
}

const std::deque<float>& TimeHistory::of(const std::string& pass) const {
    static const std::deque<float> none;
    auto it = ms_.find(pass);
    return it == ms_.end() ? none : it->second;
}

double TimeHistory::average(const std::string& pass, size_t frames) const {
    const auto& q = of(pass);
    size_t n = std::min(frames, q.size());
    double sum = 0;
    for (size_t i = q.size() - n; i < q.size(); ++i) sum += q[i];
    return n ? sum / double(n) : 0.0;
}

void TimeHistory::clear() {
    ms_.clear();
    last_.clear();
}

Overlay::Overlay(const Context& ctx, Window& window, const Swapchain& swapchain) : ctx_(ctx) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini next to the user's files
    ImGui::StyleColorsDark();
    // ImGui's colors are sRGB values; an sRGB swapchain would encode them
    // again (a washed-out overlay), so hand it their linear equivalents.
    if (swapchain.srgb())
        for (ImVec4& c : ImGui::GetStyle().Colors) c = ImVec4(srgbToLinear(c.x), srgbToLinear(c.y), srgbToLinear(c.z), c.w);
    // Chains to the Window's callbacks installed before it.
    ImGui_ImplGlfw_InitForVulkan(window.handle(), true);

    VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 4};
    VkDescriptorPoolCreateInfo dp{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dp.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
    dp.maxSets = 4;
    dp.poolSizeCount = 1;
    dp.pPoolSizes = &size;
    VK_CHECK(vkCreateDescriptorPool(ctx.device(), &dp, nullptr, &pool_));

    ImGui_ImplVulkan_InitInfo info{};
    info.Instance = ctx.instance();
    info.PhysicalDevice = ctx.physical();
    info.Device = ctx.device();
    info.QueueFamily = ctx.queueFamily();
    info.Queue = ctx.queue();
    info.DescriptorPool = pool_;
    info.MinImageCount = swapchain.minImageCount();
    info.ImageCount = std::max(swapchain.imageCount(), swapchain.minImageCount());
    info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    info.CheckVkResultFn = checkVk;
    ImGui_ImplVulkan_Init(&info, swapchain.renderPass());
    // 1.86 uploads its font atlas through a command buffer the caller submits.
    ctx.submitAndWait([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
    ImGui_ImplVulkan_DestroyFontUploadObjects();
}

Overlay::~Overlay() {
    vkDeviceWaitIdle(ctx_.device());
    ImGui_ImplVulkan_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    vkDestroyDescriptorPool(ctx_.device(), pool_, nullptr);
}

void Overlay::swapchainRebuilt(const Swapchain& swapchain) { ImGui_ImplVulkan_SetMinImageCount(swapchain.minImageCount()); }

bool Overlay::wantsMouse() const { return shown_ && ImGui::GetIO().WantCaptureMouse; }

bool Overlay::build(ViewSettings& s, const ViewStatus& st, const ScriptedMouse& mouse) {
    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    if (mouse.active) {  // a script clicks widgets as a user would
        ImGuiIO& io = ImGui::GetIO();
        io.MousePos = ImVec2(float(mouse.x), float(mouse.y));
        for (int i = 0; i < 3; ++i) io.MouseDown[i] = mouse.down[i];
    }
    ImGui::NewFrame();
    shown_ = s.overlay;
    bool reload = false;
    if (shown_) {
        ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowSize(ImVec2(400, float(std::max(st.windowHeight, 200u)) - 16), ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowBgAlpha(0.8f);
        ImGui::Begin("visbuf view");
        ImGui::TextUnformatted(st.device.c_str());
        ImGui::Text("window %ux%u, render %ux%u, %s, %s", st.windowWidth, st.windowHeight, st.renderWidth,
                    st.renderHeight, st.presentMode.c_str(), st.swapFormat.c_str());
        if (!st.busy.empty()) ImGui::TextColored(ImVec4(1, 0.85f, 0.2f, 1), "%s", st.busy.c_str());
        if (st.validationErrors) ImGui::TextColored(ImVec4(1, 0.3f, 0.3f, 1), "%u validation errors", st.validationErrors);

        // Settings: fixed-width widgets leave room for their labels.
        ImGui::PushItemWidth(170);
        std::vector<std::string> pipes, samples, scales;
        for (PipelineKind k : viewPipelines()) pipes.push_back(pipelineName(k));
        size_t sampleIndex = 0;
        for (size_t i = 0; i < st.supportedSamples.size(); ++i) {
            samples.push_back(fmt::format("{} spp", st.supportedSamples[i]));
            if (st.supportedSamples[i] == s.samples) sampleIndex = i;
        }
        for (float f : resolutionScales()) scales.push_back(fmt::format("{:.0f}%", 100 * f));
        combo("pipeline (F2)", s.pipeline, pipes);
        if (combo("samples (F3)", sampleIndex, samples)) s.samples = st.supportedSamples[sampleIndex];
        combo("shading strategy", s.shading, shadingNames());
        combo("transparency", s.transparency, transparencyNames());
        combo("resolution scale (F5)", s.scale, scales);
        combo("debug view (F4)", s.debugView, debugViewNames());
        size_t mode = s.cameraMode == CameraMode::Fly ? 0 : 1;
        if (combo("camera (O)", mode, {"fly", "orbit"})) s.cameraMode = mode == 0 ? CameraMode::Fly : CameraMode::Orbit;
        ImGui::Checkbox("vsync", &s.vsync);
        ImGui::SameLine();
        if (ImGui::Button("reload shaders (R)")) reload = true;
        if (!st.reloadError.empty()) {
            ImGui::TextColored(ImVec4(1, 0.3f, 0.3f, 1), "shader reload failed; the last good pipelines are kept:");
            ImGui::BeginChild("reload error", ImVec2(0, 120), true, ImGuiWindowFlags_HorizontalScrollbar);
            ImGui::TextUnformatted(st.reloadError.c_str());
            ImGui::EndChild();
        }

        ImGui::PopItemWidth();

        // Timings: numbers (last and 30-frame mean) and a rolling graph per pass.
        if (st.times && ImGui::CollapsingHeader("GPU times", ImGuiTreeNodeFlags_DefaultOpen)) {
            const TimeHistory& t = *st.times;
            const auto& gpu = t.of("frame");
            if (!gpu.empty()) {
                std::vector<float> v(gpu.begin(), gpu.end());
                std::string label = fmt::format("GPU frame {:.2f} ms", t.average("frame"));
                ImGui::PlotLines("##frame", v.data(), int(v.size()), 0, label.c_str(), 0.0f, FLT_MAX, ImVec2(0, 50));
            }
            ImGui::Text("CPU frame %.2f ms (%.1f fps)", t.average("cpu frame"),
                        t.average("cpu frame") > 0 ? 1000.0 / t.average("cpu frame") : 0.0);
            if (ImGui::BeginTable("passes", 3)) {
                ImGui::TableSetupColumn("pass", ImGuiTableColumnFlags_WidthStretch);
                ImGui::TableSetupColumn("ms", ImGuiTableColumnFlags_WidthFixed, 90);
                ImGui::TableSetupColumn("graph", ImGuiTableColumnFlags_WidthFixed, 110);
                for (auto& p : t.last()) {
                    if (p.name == "frame" || p.name == "cpu frame") continue;
                    ImGui::TableNextRow();
                    ImGui::TableNextColumn();
                    ImGui::TextUnformatted(p.name.c_str());
                    ImGui::TableNextColumn();
                    ImGui::Text("%8.3f ms", t.average(p.name));
                    ImGui::TableNextColumn();
                    const auto& q = t.of(p.name);
                    std::vector<float> v(q.begin(), q.end());
                    ImGui::PlotLines(("##" + p.name).c_str(), v.data(), int(v.size()), 0, nullptr, 0.0f, FLT_MAX,
                                     ImVec2(100, 16));
                }
                ImGui::EndTable();
            }
        }
        if (ImGui::CollapsingHeader("Memory", ImGuiTreeNodeFlags_DefaultOpen)) {
            uint64_t total = 0;
            if (ImGui::BeginTable("memory", 2, ImGuiTableFlags_SizingStretchProp)) {
                for (auto& r : st.targets) {
                    total += r.bytes;
                    ImGui::TableNextRow();
                    ImGui::TableNextColumn();
                    ImGui::TextUnformatted(r.name.c_str());
                    ImGui::TableNextColumn();
                    ImGui::TextUnformatted(bytesText(r.bytes).c_str());
                }
                ImGui::EndTable();
            }
            ImGui::Text("pipeline total %s, scene %s", bytesText(total).c_str(), bytesText(st.sceneBytes).c_str());
        }
        if (ImGui::CollapsingHeader("Scene")) {
            const SceneStats& c = st.stats;
            ImGui::Text("%s", st.sceneName.c_str());
            ImGui::Text("vertices %llu, triangles %llu (rasterized %llu)", (unsigned long long)c.uniqueVertices,
                        (unsigned long long)c.uniqueTriangles, (unsigned long long)c.rasterizedTriangles);
            ImGui::Text("instances %llu, materials %llu, textures %llu, lights %llu", (unsigned long long)c.instances,
                        (unsigned long long)c.materials, (unsigned long long)c.textures, (unsigned long long)c.lights);
            const Camera& cam = st.camera;
            ImGui::Text("camera (%.2f, %.2f, %.2f) -> (%.2f, %.2f, %.2f)", cam.position.x, cam.position.y,
                        cam.position.z, cam.target.x, cam.target.y, cam.target.z);
            ImGui::Text("fly speed %.2f units/s (scroll)", st.cameraSpeed);
        }
        if (ImGui::CollapsingHeader("Log", ImGuiTreeNodeFlags_DefaultOpen))
            for (auto& line : st.log) ImGui::TextWrapped("%s", line.c_str());
        ImGui::TextDisabled("F1 overlay, F12 screenshot, shift+F12 window capture, C save camera, O orbit, Esc quit");
        ImGui::End();
    }
    ImGui::Render();
    return reload;
}

void Overlay::record(VkCommandBuffer cmd) {
    ImDrawData* data = ImGui::GetDrawData();
    if (shown_ && data && data->CmdListsCount > 0) ImGui_ImplVulkan_RenderDrawData(data, cmd);
}

}  // namespace vb::view
