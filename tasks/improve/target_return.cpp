#include "tasks/improve/target_return.h"

#include <algorithm>

#include "tasks/improve/cartpole.h"

namespace gpm {

int GridTargetReturn(std::optional<int> best_return, Rng& rng) {
    return std::min(100, best_return.value_or(0) + rng.Between(0, 20));
}

int CartPoleTargetReturn(std::optional<int> best_return, const CartPoleTargetSettings& settings) {
    if (settings.fixed) return *settings.fixed;
    return std::min(CartPole::kHorizon, best_return.value_or(0) + settings.margin);
}

}  // namespace gpm
