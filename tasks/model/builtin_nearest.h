#pragma once
// builtin:nearest, an in-context baseline of sequence improvement that learns from
// the prompt text alone (ParseImproveListing), so a cached or stored prompt gets the
// same answer:
//
//   the best trajectories   the context lines with the highest "N: " label; without
//                           labels the last context line (the ascending ordering
//                           puts the best next to the query)
//   an action query         the action taken in the state nearest (squared
//                           Euclidean) to the query's current state, over the best
//                           lines; ties go to the first in prompt order
//   a Marker query          the states that follow the state nearest to the query's
//                           last one in the best line, written ", x y z, x y z"
//
// Nothing to copy (no context, or the nearest state is a line's last): the first
// constraint choice (else "1"), or the current state once for Marker, with
// finish_reason "fallback". A prompt that is not such a listing gets an error.
#include <string>
#include <vector>

#include "tasks/model/model.h"

namespace gpm {

class NearestModel : public Model {
public:
    static constexpr const char* kName = "builtin:nearest";

    std::string Name() const override { return kName; }
    bool IsBaseline() const override { return true; }
    std::vector<Completion> Complete(const CompletionRequest& request) override;
};

}  // namespace gpm
