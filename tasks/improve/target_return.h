#pragma once
// The return a prompt asks for (return-conditioned prompting: the query line starts
// with a target higher than what the buffer holds).
//
//   Grid      the best return in the buffer plus a random offset in [0, 20] (the
//             paper's "plus a randomly selected offset of up to 20"), capped at 100,
//             the most a Grid episode can score
//   Marker    100 (the paper: "100: start state")
//   CartPole  a fixed target when one is set, else the best seen plus a margin
//             (default +10), capped at the horizon, 200
// An empty buffer counts as best 0.
#include <optional>

#include "tasks/core/rng.h"

namespace gpm {

struct CartPoleTargetSettings {
    std::optional<int> fixed;  // e.g. 200: always ask for a perfect episode
    int margin = 10;
    bool operator==(const CartPoleTargetSettings&) const = default;
};

int GridTargetReturn(std::optional<int> best_return, Rng& rng);
inline int MarkerTargetReturn() { return 100; }
int CartPoleTargetReturn(std::optional<int> best_return, const CartPoleTargetSettings& settings);

}  // namespace gpm
