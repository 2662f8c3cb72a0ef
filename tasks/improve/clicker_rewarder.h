#pragma once
// Scripted stand-ins for the person with the clicker, for the CLI, tests and
// unattended runs. Each judges one transition (the scene before and after the most
// recent action) on the true positions, as a person watching the table would:
//
//   closer-to-block  the move brought the end-effector closer to the block's centre
//                    (3-D distance)
//   block-to-target  the block got closer to the target's centre (x-y distance)
//
// "Closer" means by more than kClickerRewardEpsilon units, so rounding noise and a
// move that leaves the distance as it was earn no click.
#include <string>
#include <string_view>
#include <vector>

#include "tasks/improve/clicker_scene.h"

namespace gpm {

inline constexpr double kClickerRewardEpsilon = 1e-6;

enum class ClickerRewarder { CloserToBlock, BlockToTarget };

const char* ClickerRewarderName(ClickerRewarder rewarder);  // "closer-to-block", "block-to-target"
std::vector<std::string> ClickerRewarderNames();
// Throws InputError: "rewarder: unknown 'x'; expected one of closer-to-block, block-to-target".
ClickerRewarder ParseClickerRewarder(std::string_view name);

bool ClickerRewards(ClickerRewarder rewarder, const ClickerSceneConfig& config, const ClickerSceneState& before,
                    const ClickerSceneState& after);

}  // namespace gpm
