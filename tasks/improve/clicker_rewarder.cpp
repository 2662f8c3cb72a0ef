#include "tasks/improve/clicker_rewarder.h"

#include "tasks/core/error.h"

namespace gpm {

namespace {
constexpr ClickerRewarder kRewarders[] = {ClickerRewarder::CloserToBlock, ClickerRewarder::BlockToTarget};
}

const char* ClickerRewarderName(ClickerRewarder rewarder) {
    switch (rewarder) {
        case ClickerRewarder::CloserToBlock: return "closer-to-block";
        case ClickerRewarder::BlockToTarget: return "block-to-target";
    }
    return "closer-to-block";
}

std::vector<std::string> ClickerRewarderNames() {
    std::vector<std::string> names;
    for (const auto rewarder : kRewarders) names.emplace_back(ClickerRewarderName(rewarder));
    return names;
}

ClickerRewarder ParseClickerRewarder(std::string_view name) {
    for (const auto rewarder : kRewarders) {
        if (name == ClickerRewarderName(rewarder)) return rewarder;
    }
    std::string valid;
    for (const auto& n : ClickerRewarderNames()) valid += (valid.empty() ? "" : ", ") + n;
    throw InputError("rewarder: unknown '" + std::string(name) + "'; expected one of " + valid);
}

bool ClickerRewards(ClickerRewarder rewarder, const ClickerSceneConfig& config, const ClickerSceneState& before,
                    const ClickerSceneState& after) {
    switch (rewarder) {
        case ClickerRewarder::CloserToBlock:
            return EffectorToBlock(after) < EffectorToBlock(before) - kClickerRewardEpsilon;
        case ClickerRewarder::BlockToTarget:
            return BlockToTarget(config, after) < BlockToTarget(config, before) - kClickerRewardEpsilon;
    }
    return false;
}

}  // namespace gpm
