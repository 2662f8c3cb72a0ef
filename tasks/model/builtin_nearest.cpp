#include "tasks/model/builtin_nearest.h"

#include <limits>
#include <optional>

#include "tasks/improve/listing_parse.h"
#include "tasks/model/builtin_common.h"

namespace gpm {

namespace {

long long SquaredDistance(std::span<const int> a, std::span<const int> b) {
    long long sum = 0;
    for (size_t i = 0; i < a.size() && i < b.size(); ++i) {
        const long long d = a[i] - b[i];
        sum += d * d;
    }
    return sum;
}

std::vector<const ListingLine*> BestLines(const ParsedListing& listing) {
    std::vector<const ListingLine*> best;
    std::optional<int> top;
    for (const auto& line : listing.context) {
        if (line.label && (!top || *line.label > *top)) top = line.label;
    }
    if (!top) {
        if (!listing.context.empty()) best.push_back(&listing.context.back());
        return best;
    }
    for (const auto& line : listing.context) {
        if (line.label == top) best.push_back(&line);
    }
    return best;
}

std::optional<std::string> NearestAction(const ParsedListing& listing) {
    const auto current = listing.query.trajectory.LastState();
    long long nearest = std::numeric_limits<long long>::max();
    std::optional<int> action;
    for (const ListingLine* line : BestLines(listing)) {
        const Trajectory& t = line->trajectory;
        const int pairs = std::min(t.StateCount(), static_cast<int>(t.actions.size()));
        for (int i = 0; i < pairs; ++i) {
            const long long d = SquaredDistance(t.State(i), current);
            if (d < nearest) {
                nearest = d;
                action = t.actions[static_cast<size_t>(i)];
            }
        }
    }
    if (!action) return std::nullopt;
    return std::to_string(*action);
}

void AppendState(std::string& out, std::span<const int> state) {
    for (size_t d = 0; d < state.size(); ++d) {
        out += d == 0 ? ", " : " ";
        out += std::to_string(state[d]);
    }
}

std::optional<std::string> NearestContinuation(const ParsedListing& listing) {
    const auto current = listing.query.trajectory.LastState();
    const auto best = BestLines(listing);
    if (best.empty()) return std::nullopt;
    const Trajectory& t = best.front()->trajectory;
    long long nearest = std::numeric_limits<long long>::max();
    int at = -1;
    for (int i = 0; i < t.StateCount(); ++i) {
        const long long d = SquaredDistance(t.State(i), current);
        if (d < nearest) {
            nearest = d;
            at = i;
        }
    }
    if (at < 0 || at + 1 >= t.StateCount()) return std::nullopt;
    std::string text;
    for (int i = at + 1; i < t.StateCount(); ++i) AppendState(text, t.State(i));
    return text;
}

}  // namespace

std::vector<Completion> NearestModel::Complete(const CompletionRequest& request) {
    return CompleteEachSample(request, [&](int, Completion& completion) {
        std::string why;
        const auto listing = ParseImproveListing(request.prompt, &why);
        if (!listing) {
            completion = ErrorCompletion(std::string(kName) + " needs a sequence-improvement listing: " + why);
            return;
        }
        std::optional<std::string> answer =
            listing->asks_action ? NearestAction(*listing) : NearestContinuation(*listing);
        const bool fallback = !answer;
        if (fallback) {
            if (listing->asks_action) {
                const bool constrained = request.constraint && !request.constraint->choices.empty();
                answer = constrained ? request.constraint->choices.front() : "1";
            } else {
                answer.emplace();
                AppendState(*answer, listing->query.trajectory.LastState());
            }
        }
        completion.text = std::move(*answer);
        FinishBuiltinAnswer(completion, request);
        if (fallback) completion.finish_reason = "fallback";
    });
}

}  // namespace gpm
