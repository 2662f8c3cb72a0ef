#pragma once
// builtin:clicker-nearest, the clicker baseline that learns only from the prompt: it
// reads the tuple lines of a clicker context (clicker_context.h) and answers with
// the action of the rewarded tuple whose observation is nearest the query's
// (squared Euclidean distance over the six numbers; a tie goes to the later line,
// the more recent tuple), each axis moved by a seeded jitter of up to kJitter
// (Rng::Derive(seed, sample)): like a model sampling at a temperature, so a run
// whose reset and rewards repeat does not replay one episode forever. With no rewarded tuple in the prompt it answers a seeded
// random action (Rng::Derive(seed, sample), each axis uniform 0..100): a no-move
// answer would leave the robot where it is, step after step, with nothing new to
// click. A prompt whose last line is not a clicker query is an error completion.
#include <string>
#include <vector>

#include "tasks/model/model.h"

namespace gpm {

class ClickerNearestModel : public Model {
public:
    static constexpr const char* kName = "builtin:clicker-nearest";
    static constexpr int kJitter = 8;  // action units per axis

    std::string Name() const override { return kName; }
    bool IsBaseline() const override { return true; }
    std::vector<Completion> Complete(const CompletionRequest& request) override;
};

}  // namespace gpm
