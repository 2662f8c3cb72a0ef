// The sequence-improvement listings byte for byte against the paper's, the answer
// decoders (what counts as an action), the token estimate and the listing parser
// the built-in baselines read prompts with.
#include <doctest/doctest.h>

#include "tasks/improve/improve_format.h"
#include "tasks/improve/listing_parse.h"
#include "tasks/improve/token_counter.h"

using namespace gpm;

namespace {

Trajectory Pairs(std::vector<int> states, std::vector<int> actions) {
    Trajectory t;
    t.dims = 2;
    t.states = std::move(states);
    t.actions = std::move(actions);
    return t;
}

}  // namespace

TEST_CASE("improve: CartPole lines and the query are the paper's listing") {
    const Trajectory past = Pairs({40, 50, 40, 54, 41, 49, 41, 54}, {1, 2, 1});
    CHECK(TrajectoryLine(past, 52) == "52: 40 50, 1, 40 54, 2, 41 49, 1, 41 54");
    const Trajectory current = Pairs({44, 50, 44, 55, 45, 50}, {1, 2});
    CHECK(QueryLine(current, 98, true) == "98: 44 50, 1, 44 55, 2, 45 50, ");
    // Without labels: the same text without "NN: ".
    CHECK(TrajectoryLine(past, std::nullopt) == "40 50, 1, 40 54, 2, 41 49, 1, 41 54");
    CHECK(QueryLine(current, std::nullopt, true) == "44 50, 1, 44 55, 2, 45 50, ");
    // The first step of an episode asks for the action of the start state.
    CHECK(QueryLine(Pairs({52, 50}, {}), 60, true) == "60: 52 50, ");
}

TEST_CASE("improve: Grid lines are x y positions and actions 1-5") {
    const Trajectory t = Pairs({4, 4, 5, 4, 5, 5}, {1, 2});
    CHECK(TrajectoryLine(t, 78) == "78: 4 4, 1, 5 4, 2, 5 5");
    CHECK(QueryLine(Pairs({4, 4}, {}), 90, true) == "90: 4 4, ");
}

TEST_CASE("improve: Marker lines are x y z states and the query is the start state") {
    Trajectory t;
    t.dims = 3;
    t.states = {104, 83, 123, 104, 83, 123, 105, 83, 123};
    CHECK(TrajectoryLine(t, 71) == "71: 104 83 123, 104 83 123, 105 83 123");
    Trajectory start;
    start.dims = 3;
    start.states = {104, 83, 123};
    CHECK(QueryLine(start, 100, false) == "100: 104 83 123");
    CHECK(QueryLine(start, std::nullopt, false) == "104 83 123");
}

TEST_CASE("improve: an action is the first token, a number 1..N followed by a separator") {
    CHECK(DecodeAction("1", 2).action == 1);
    CHECK(DecodeAction(" 2", 2).action == 2);
    CHECK(DecodeAction("1, 45 50", 2).action == 1);
    CHECK(DecodeAction("2\n", 2).action == 2);
    CHECK(DecodeAction("5", 5).action == 5);

    const ActionAnswer empty = DecodeAction("", 2);
    CHECK_FALSE(empty.action);
    CHECK(empty.reason == "empty answer");
    const ActionAnswer three = DecodeAction("3", 2);
    CHECK_FALSE(three.action);
    CHECK(three.reason == "\"3\" is not an action (expected an action 1..2)");
    const ActionAnswer left = DecodeAction("left", 2);
    CHECK_FALSE(left.action);
    CHECK(left.reason == "\"left\" is not an action number (expected an action 1..2)");
    const ActionAnswer glued = DecodeAction("1abc", 2);
    CHECK_FALSE(glued.action);
    CHECK(glued.reason == "\"1abc\": the number is followed by 'a' (expected an action 1..2)");
    CHECK_FALSE(DecodeAction("01", 2).action);
    CHECK_FALSE(DecodeAction("0", 2).action);
    CHECK_FALSE(DecodeAction("6", 5).action);
    CHECK(DecodeAction("  ", 2).reason == "blank answer");
}

TEST_CASE("improve: a Marker continuation decodes to states, stopping at the first bad one") {
    const MarkerAnswer good = DecodeMarkerContinuation(", 105 83 123, 106 83 122\n71: 1 2 3", 49);
    CHECK(good.reason.empty());
    CHECK(good.states == std::vector<int>{105, 83, 123, 106, 83, 122});
    const MarkerAnswer bad = DecodeMarkerContinuation(", 105 83 123, 106 83, 107 83 121", 49);
    CHECK(bad.StateCount() == 1);
    CHECK(bad.reason == "state 2 \" 106 83\" is not three numbers");
    CHECK(DecodeMarkerContinuation(", 105 83 201", 49).reason == "state 1 \" 105 83 201\" has a number outside 0..200");
    const MarkerAnswer extra = DecodeMarkerContinuation(", 1 1 1, 2 2 2, 3 3 3,", 2);
    CHECK(extra.StateCount() == 2);
    CHECK(extra.extra_states == 1);
    CHECK(extra.reason.empty());
}

TEST_CASE("improve: the token estimate counts numbers and punctuation") {
    CHECK(EstimateListingTokens("52: 40 50, 1, 40 54") == 9);
    CHECK(EstimateListingTokens("98: 44 50, ") == 6);  // the trailing space is a token
    CHECK(EstimateListingTokens("1\n2") == 3);
    CHECK(EstimateListingTokens("1234567") == 3);  // digits in threes
    CHECK(EstimateListingTokens("left right") == 2);
    const TokenCounter counter;
    CHECK(counter.Kind() == TokenCounterKind::Estimate);
    CHECK(counter.Label() == "estimate (numbers + punctuation)");
    const TokenCounter bytes = TokenCounter::FromFunction([](std::string_view t) { return static_cast<int>(t.size()); }, "bytes");
    CHECK(bytes.Count("52: 4") == 5);
    CHECK(bytes.Label() == "bytes");
}

TEST_CASE("improve: a prompt parses back into its trajectories and query") {
    const std::string prompt = "52: 40 50, 1, 40 54, 2, 41 49\n60: 45 50, 2, 45 45\n98: 44 50, 1, 44 55, ";
    std::string why;
    const auto listing = ParseImproveListing(prompt, &why);
    REQUIRE_MESSAGE(listing, why);
    REQUIRE(listing->context.size() == 2);
    CHECK(listing->context[0].label == 52);
    CHECK(listing->context[0].trajectory == Pairs({40, 50, 40, 54, 41, 49}, {1, 2}));
    CHECK(listing->context[1].label == 60);
    CHECK(listing->query.label == 98);
    CHECK(listing->query.trajectory == Pairs({44, 50, 44, 55}, {1}));
    CHECK(listing->asks_action);

    const auto marker = ParseImproveListing("71: 104 83 123, 105 83 123\n100: 104 83 123");
    REQUIRE(marker);
    CHECK_FALSE(marker->asks_action);
    CHECK(marker->query.trajectory.dims == 3);

    CHECK_FALSE(ParseImproveListing("input:\n1 2\noutput:\n", &why));
    CHECK(why == "line 4: the query is empty");
    CHECK_FALSE(ParseImproveListing("52: 40 5x, 1\n98: 44 50, ", &why));
    CHECK(why == "line 1: item 1 \" 40 5x\" is not numbers");
}
