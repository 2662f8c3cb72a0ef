#include "tasks/improve/clicker_nearest_model.h"

#include <algorithm>
#include <limits>

#include "tasks/core/rng.h"
#include "tasks/improve/clicker_context.h"
#include "tasks/model/builtin_common.h"

namespace gpm {

namespace {

long SquaredDistance(const ClickerObservation& a, const ClickerObservation& b) {
    long sum = 0;
    for (int i = 0; i < 3; ++i) {
        const long de = a.effector[i] - b.effector[i];
        const long db = a.block[i] - b.block[i];
        sum += de * de + db * db;
    }
    return sum;
}

}  // namespace

std::vector<Completion> ClickerNearestModel::Complete(const CompletionRequest& request) {
    const ParsedClickerPrompt parsed = ParseClickerPrompt(request.prompt);
    return CompleteEachSample(request, [&](int sample, Completion& completion) {
        if (!parsed.query) {
            completion = ErrorCompletion(std::string(kName) +
                                         " needs a clicker prompt ending in a query line like \"1: 88,31,154,109,54,133; \"");
            return;
        }
        const ParsedClickerPrompt::Example* nearest = nullptr;
        long best = std::numeric_limits<long>::max();
        for (const auto& example : parsed.examples) {
            if (example.reward != 1) continue;
            const long distance = SquaredDistance(example.observation, *parsed.query);
            if (distance <= best) {
                best = distance;
                nearest = &example;
            }
        }
        ClickerAction action;
        Rng rng = Rng::Derive(request.seed, static_cast<std::uint64_t>(sample));
        if (nearest) {
            action = nearest->action;
            for (auto& value : action.move) value = std::clamp(value + rng.Between(-kJitter, kJitter), 0, kActionMax);
        } else {
            for (auto& value : action.move) value = rng.Between(0, kActionMax);
        }
        completion.text = FormatClickerAction(action);
        FinishBuiltinAnswer(completion, request);
    });
}

}  // namespace gpm
