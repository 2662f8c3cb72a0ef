#pragma once
// builtin:improve-random, the chance baseline of sequence improvement: a uniformly
// random action among the request's constraint choices, else among the action
// numbers the prompt's listing holds (ParseImproveListing). Deterministic for a
// seed; sample i draws from Rng::Derive(seed, i). A prompt that asks for states
// (Marker in Cup) or offers no action gets an error.
#include <string>
#include <vector>

#include "tasks/model/model.h"

namespace gpm {

class ImproveRandomModel : public Model {
public:
    static constexpr const char* kName = "builtin:improve-random";

    std::string Name() const override { return kName; }
    bool IsBaseline() const override { return true; }
    std::vector<Completion> Complete(const CompletionRequest& request) override;
};

}  // namespace gpm
