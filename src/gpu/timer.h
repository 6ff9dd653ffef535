// GPU timestamps around passes: begin/end pairs in one query pool per frame.
#pragma once

#include <string>
#include <vector>

#include "gpu/context.h"

namespace vb {

struct PassTime {
    std::string name;
    double ms = 0;
};

class GpuTimer {
public:
    GpuTimer(const Context& ctx, uint32_t maxScopes);
    ~GpuTimer();
    GpuTimer(const GpuTimer&) = delete;
    GpuTimer& operator=(const GpuTimer&) = delete;

    void reset(VkCommandBuffer cmd);  // at the start of each frame's command buffer
    uint32_t begin(VkCommandBuffer cmd, std::string name);
    void end(VkCommandBuffer cmd, uint32_t scope);
    // Blocks until results are available (after the frame's fence).
    std::vector<PassTime> results() const;

private:
    const Context& ctx_;
    VkQueryPool pool_ = VK_NULL_HANDLE;
    uint32_t max_;
    std::vector<std::string> names_;
};

}  // namespace vb
