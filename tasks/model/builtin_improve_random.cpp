#include "tasks/model/builtin_improve_random.h"

#include <set>

#include "tasks/core/rng.h"
#include "tasks/improve/listing_parse.h"
#include "tasks/model/builtin_common.h"

namespace gpm {

std::vector<Completion> ImproveRandomModel::Complete(const CompletionRequest& request) {
    return CompleteEachSample(request, [&](int sample, Completion& completion) {
        std::vector<std::string> choices;
        if (request.constraint) choices = request.constraint->choices;
        if (choices.empty()) {
            std::string why;
            const auto listing = ParseImproveListing(request.prompt, &why);
            if (!listing) {
                completion = ErrorCompletion(std::string(kName) + " needs a sequence-improvement listing: " + why);
                return;
            }
            if (!listing->asks_action) {
                completion = ErrorCompletion(std::string(kName) + " answers actions; this prompt asks for states");
                return;
            }
            std::set<int> seen;
            for (const auto& line : listing->context) seen.insert(line.trajectory.actions.begin(), line.trajectory.actions.end());
            seen.insert(listing->query.trajectory.actions.begin(), listing->query.trajectory.actions.end());
            for (const int a : seen) choices.push_back(std::to_string(a));
        }
        if (choices.empty()) {
            completion = ErrorCompletion(std::string(kName) + " found no action to choose from");
            return;
        }
        Rng rng = Rng::Derive(request.seed, static_cast<std::uint64_t>(sample));
        completion.text = choices[rng.Below(choices.size())];
        FinishBuiltinAnswer(completion, request);
    });
}

}  // namespace gpm
