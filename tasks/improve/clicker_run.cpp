#include "tasks/improve/clicker_run.h"

#include "tasks/core/error.h"
#include "tasks/core/rng.h"

namespace gpm {

namespace {

// One move of the driver: answer the model, or advance to the next step. A new
// action is judged at once, as if the person clicked right after seeing it.
void DriveOnce(ClickerLoop& loop, const ClickerDriver& driver) {
    const std::uint64_t before = loop.StepsTaken();
    if (loop.WaitingForModel()) {
        if (!driver.model) throw InputError("model: the loop asks for a model's answer but the driver has no model");
        AnswerWithModel(loop, *driver.model, driver.params);
    } else {
        loop.Advance(loop.TimeLeftInStep());
    }
    if (loop.StepsTaken() > before && driver.rewarder &&
        ClickerRewards(*driver.rewarder, loop.Scene().Config(), loop.BeforeLastMove(), loop.Scene().State())) {
        loop.Press();
    }
}

}  // namespace

ClickerAnswerResult AnswerWithModel(ClickerLoop& loop, Model& model, const CompletionRequest* params) {
    auto pending = loop.PendingRequest();
    if (!pending) return {};
    if (params) {
        ApplySamplingParams(pending->request, *params);
        // One seed for the whole run would make every step draw the same numbers.
        pending->request.seed = Rng::Derive(params->seed, pending->step).Next();
    }
    return loop.ApplyCompletion(pending->step, FirstCompletion(model, pending->request));
}

void RunClickerSteps(ClickerLoop& loop, const ClickerDriver& driver, std::uint64_t steps) {
    const std::uint64_t target = loop.StepsTaken() + steps;
    while (loop.StepsTaken() < target) DriveOnce(loop, driver);
}

void RunClickerEpisodes(ClickerLoop& loop, const ClickerDriver& driver, int episodes) {
    while (static_cast<int>(loop.EpisodeEndDistances().size()) < episodes) DriveOnce(loop, driver);
}

}  // namespace gpm
