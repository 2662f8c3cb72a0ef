#pragma once
// Reads a sequence-improvement prompt back from its text (improve_format.h), for
// the built-in baselines that must learn from the prompt alone, so they answer the
// same whether the prompt came from the loop, a cache or a file.
//
// Every line but the last is a context trajectory, the last the query. A line is an
// optional "N: " label, then items joined by ","; an item of one number is an
// action, an item of several numbers a state. A query ending with "," asks for an
// action (CartPole, Grid); otherwise it asks for the rest of the states (Marker).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tasks/improve/trajectory.h"

namespace gpm {

struct ListingLine {
    std::optional<int> label;
    Trajectory trajectory;
};

struct ParsedListing {
    std::vector<ListingLine> context;
    ListingLine query;
    bool asks_action = false;
};

// nullopt with `why` ("line 3: item 4 \"4x\" is not numbers") when the text is not
// such a listing (an empty query, states of different sizes).
std::optional<ParsedListing> ParseImproveListing(std::string_view prompt, std::string* why = nullptr);

}  // namespace gpm
