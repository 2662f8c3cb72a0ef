#include "tasks/improve/clicker_run.h"

#include "tasks/core/error.h"
#include "tasks/core/rng.h"

namespace gpm {

namespace {

// One move of the driver: answer the model, or advance to the next step. A new
// action is judged at once, as if the person clicked right after seeing it.
bool Cancelled(const ClickerDriver& driver) { return driver.cancelled && driver.cancelled(); }

// The waiting step's request, with the caller's sampling parameters.
std::optional<ClickerModelRequest> RequestOf(const ClickerLoop& loop, const CompletionRequest* params) {
    auto pending = loop.PendingRequest();
    if (pending && params) {
        ApplySamplingParams(pending->request, *params);
        // One seed for the whole run would make every step draw the same numbers.
        pending->request.seed = Rng::Derive(params->seed, pending->step).Next();
    }
    return pending;
}

void DriveOnce(ClickerLoop& loop, const ClickerDriver& driver) {
    const std::uint64_t before = loop.StepsTaken();
    if (loop.WaitingForModel()) {
        if (!driver.model) throw InputError("model: the loop asks for a model's answer but the driver has no model");
        const auto pending = RequestOf(loop, driver.params);
        if (!pending) return;
        const Completion completion = FirstCompletion(*driver.model, pending->request);
        // Cancelled while the request was in flight: its error is no answer of the
        // model's, so no fallback action stands in for it.
        if (Cancelled(driver)) return;
        loop.ApplyCompletion(pending->step, completion);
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
    const auto pending = RequestOf(loop, params);
    if (!pending) return {};
    return loop.ApplyCompletion(pending->step, FirstCompletion(model, pending->request));
}

void RunClickerSteps(ClickerLoop& loop, const ClickerDriver& driver, std::uint64_t steps) {
    const std::uint64_t target = loop.StepsTaken() + steps;
    while (loop.StepsTaken() < target && !Cancelled(driver)) DriveOnce(loop, driver);
}

void RunClickerEpisodes(ClickerLoop& loop, const ClickerDriver& driver, int episodes) {
    while (static_cast<int>(loop.EpisodeEndDistances().size()) < episodes && !Cancelled(driver)) DriveOnce(loop, driver);
}

}  // namespace gpm
