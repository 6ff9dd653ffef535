#include "gpu/timer.h"

namespace vb {

GpuTimer::GpuTimer(const Context& ctx, uint32_t maxScopes) : ctx_(ctx), max_(maxScopes) {
    VkQueryPoolCreateInfo ci{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    ci.queryType = VK_QUERY_TYPE_TIMESTAMP;
    ci.queryCount = 2 * maxScopes;
    VK_CHECK(vkCreateQueryPool(ctx.device(), &ci, nullptr, &pool_));
}

GpuTimer::~GpuTimer() { vkDestroyQueryPool(ctx_.device(), pool_, nullptr); }

void GpuTimer::reset(VkCommandBuffer cmd) {
    vkCmdResetQueryPool(cmd, pool_, 0, 2 * max_);
    names_.clear();
}

uint32_t GpuTimer::begin(VkCommandBuffer cmd, std::string name) {
    if (names_.size() >= max_) throw Error("GpuTimer: too many scopes", 1);
    uint32_t scope = uint32_t(names_.size());
    names_.push_back(std::move(name));
    vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool_, 2 * scope);
    return scope;
}

void GpuTimer::end(VkCommandBuffer cmd, uint32_t scope) {
    vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool_, 2 * scope + 1);
}

std::vector<PassTime> GpuTimer::results() const {
    std::vector<PassTime> out;
    if (names_.empty()) return out;
    std::vector<uint64_t> ticks(2 * names_.size());
    VK_CHECK(vkGetQueryPoolResults(ctx_.device(), pool_, 0, uint32_t(ticks.size()), ticks.size() * 8, ticks.data(), 8,
                                   VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    double nsPerTick = ctx_.info().timestampPeriodNs;
    // Counters may wrap at timestampValidBits.
    uint32_t bits = ctx_.info().timestampValidBits;
    uint64_t mask = bits >= 64 ? ~0ull : (1ull << bits) - 1;
    for (size_t i = 0; i < names_.size(); ++i)
        out.push_back({names_[i], double((ticks[2 * i + 1] - ticks[2 * i]) & mask) * nsPerTick * 1e-6});
    return out;
}

}  // namespace vb
