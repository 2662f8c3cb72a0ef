#pragma once
// Synchronous drivers of a ClickerLoop for the CLI and tests: the model is called on
// the caller's thread, and a scripted rewarder stands in for the person. (The app
// runs the model on a worker instead, through PendingRequest / ApplyAnswer.)
#include <cstdint>
#include <functional>
#include <optional>

#include "tasks/improve/clicker_loop.h"
#include "tasks/improve/clicker_rewarder.h"
#include "tasks/model/model.h"

namespace gpm {

struct ClickerDriver {
    Model* model = nullptr;                   // needed once the exploration episodes end
    std::optional<ClickerRewarder> rewarder;  // judges each action right after it is taken
    const CompletionRequest* params = nullptr;  // sampling parameters copied onto requests
    // Asked after each model answer and before each step (may be empty): once true, the
    // answer just back (cancelled in flight) is dropped, not replaced by a fallback
    // action, and no step is taken; the loop still waits for that step's answer.
    std::function<bool()> cancelled = {};
};

// Answers the waiting step with the model (FirstCompletion: an exception becomes an
// invalid answer). With params, their sampling settings are copied onto the request
// and its seed is derived from params->seed and the step. Not waiting: nothing happens (accepted false).
ClickerAnswerResult AnswerWithModel(ClickerLoop& loop, Model& model, const CompletionRequest* params = nullptr);

// Takes `steps` more actions, moving the clock straight to each step's time, fewer
// once the driver is cancelled. Throws InputError ("model: ...") when the loop needs a
// model and the driver has none.
void RunClickerSteps(ClickerLoop& loop, const ClickerDriver& driver, std::uint64_t steps);

// Runs until `episodes` episodes have ended (EpisodeEndDistances().size() >=
// episodes); the clock then stands at the next episode's start, its first step begun
// (taken when exploring, else waiting for the model).
void RunClickerEpisodes(ClickerLoop& loop, const ClickerDriver& driver, int episodes);

}  // namespace gpm
