// Clicker training context: the paper's listing byte for byte, negatives then
// positives in equal numbers, the token budget, and decoding a model's answer.
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>

#include "tasks/core/error.h"
#include "tasks/improve/clicker_context.h"
#include "tasks/prompt/tokenizer.h"

using namespace gpm;

namespace {

ClickerTuple Tuple(int reward, ClickerObservation observation, ClickerAction action) {
    ClickerTuple tuple;
    tuple.reward = reward;
    tuple.observation = observation;
    tuple.action = action;
    return tuple;
}

ClickerObservation Obs(int ex, int ey, int ez, int bx = 109, int by = 54, int bz = 133) {
    return {{ex, ey, ez}, {bx, by, bz}};
}

// The paper's listing, in the order the steps might have happened: rewards mixed.
std::vector<ClickerTuple> ListingTuples() {
    return {
        Tuple(1, Obs(88, 31, 154), {{45, 54, 43}}), Tuple(0, Obs(80, 49, 138), {{45, 44, 55}}),
        Tuple(0, Obs(82, 32, 155), {{48, 59, 48}}), Tuple(1, Obs(85, 36, 146), {{57, 54, 46}}),
        Tuple(0, Obs(82, 32, 155), {{48, 59, 48}}), Tuple(1, Obs(93, 40, 142), {{44, 52, 43}}),
    };
}

// Tuple i has observation effector (i, i, i) so the prompt shows which ones it holds.
std::vector<ClickerTuple> Numbered(const std::vector<int>& rewards) {
    std::vector<ClickerTuple> tuples;
    for (size_t i = 0; i < rewards.size(); ++i) {
        const int n = static_cast<int>(i);
        tuples.push_back(Tuple(rewards[i], Obs(n, n, n, 0, 0, 0), {{50, 50, 50}}));
    }
    return tuples;
}

}  // namespace

TEST_CASE("clicker context: a tuple and the query are written as in the paper's listing") {
    CHECK(FormatClickerTuple(0, Obs(80, 49, 138), {{45, 44, 55}}) == "0: 80,49,138,109,54,133; 45,44,55");
    CHECK(FormatClickerQuery(Obs(88, 31, 154)) == "1: 88,31,154,109,54,133; ");
    CHECK(FormatClickerAction(kNoMove) == "50,50,50");
}

TEST_CASE("clicker context: the context is the paper's listing byte for byte: negatives first, then positives, then the query") {
    const auto tuples = ListingTuples();
    const ClickerContext context = BuildClickerContext(tuples, Obs(90, 41, 140), {});
    CHECK(context.prompt ==
          "0: 80,49,138,109,54,133; 45,44,55\n"
          "0: 82,32,155,109,54,133; 48,59,48\n"
          "0: 82,32,155,109,54,133; 48,59,48\n"
          "1: 88,31,154,109,54,133; 45,54,43\n"
          "1: 85,36,146,109,54,133; 57,54,46\n"
          "1: 93,40,142,109,54,133; 44,52,43\n"
          "1: 90,41,140,109,54,133; ");
    CHECK(context.included == std::vector<size_t>{1, 2, 4, 0, 3, 5});
    CHECK(context.negatives == 3);
    CHECK(context.positives == 3);
    // Estimated: 22 tokens a tuple line, 16 for the query.
    CHECK(context.counted_by == ClickerTokenCount::Estimate);
    CHECK(context.tokens == 6 * 22 + 16);
    CHECK_FALSE(context.over_budget);
}

TEST_CASE("clicker context: equal numbers of each: the most recent of the larger group are kept") {
    // 5 negatives (0, 1, 3, 4, 6) and 2 positives (2, 5).
    const auto tuples = Numbered({0, 0, 1, 0, 0, 1, 0});
    const ClickerContext context = BuildClickerContext(tuples, Obs(9, 9, 9, 0, 0, 0), {});
    CHECK(context.prompt ==
          "0: 4,4,4,0,0,0; 50,50,50\n"
          "0: 6,6,6,0,0,0; 50,50,50\n"
          "1: 2,2,2,0,0,0; 50,50,50\n"
          "1: 5,5,5,0,0,0; 50,50,50\n"
          "1: 9,9,9,0,0,0; ");
    CHECK(context.negatives == 2);
    CHECK(context.positives == 2);
}

TEST_CASE("clicker context: with no positives yet the context holds the most recent negatives, at most negatives_without_positives") {
    const auto tuples = Numbered({0, 0, 0, 0, 0, 0});
    const ClickerContext four = BuildClickerContext(tuples, Obs(9, 9, 9, 0, 0, 0), {});
    CHECK(four.included == std::vector<size_t>{2, 3, 4, 5});
    CHECK(four.positives == 0);

    ClickerContextOptions none;
    none.negatives_without_positives = 0;
    CHECK(BuildClickerContext(tuples, Obs(9, 9, 9, 0, 0, 0), none).prompt == "1: 9,9,9,0,0,0; ");
    CHECK(BuildClickerContext({}, Obs(9, 9, 9, 0, 0, 0), {}).prompt == "1: 9,9,9,0,0,0; ");
}

TEST_CASE("clicker context: over the token budget the oldest pair goes first") {
    const auto tuples = ListingTuples();
    ClickerContextOptions options;
    options.token_budget = 16 + 4 * 22;  // the query and two pairs
    const ClickerContext two = BuildClickerContext(tuples, Obs(90, 41, 140), options);
    CHECK(two.prompt ==
          "0: 82,32,155,109,54,133; 48,59,48\n"
          "0: 82,32,155,109,54,133; 48,59,48\n"
          "1: 85,36,146,109,54,133; 57,54,46\n"
          "1: 93,40,142,109,54,133; 44,52,43\n"
          "1: 90,41,140,109,54,133; ");
    CHECK(two.tokens == 104);

    options.token_budget = 103;
    const ClickerContext one = BuildClickerContext(tuples, Obs(90, 41, 140), options);
    CHECK(one.included == std::vector<size_t>{4, 5});

    options.token_budget = 16;  // the query alone fits, nothing else
    CHECK(BuildClickerContext(tuples, Obs(90, 41, 140), options).prompt == "1: 90,41,140,109,54,133; ");
}

TEST_CASE("clicker context: a given token counter is used and reported") {
    ClickerContextOptions options;
    // One token a byte: the query is 25 bytes, a tuple line 34.
    options.count_tokens = [](std::string_view text) { return static_cast<int>(text.size()); };
    options.token_budget = 25 + 2 * 34;
    const ClickerContext context = BuildClickerContext(ListingTuples(), Obs(90, 41, 140), options);
    CHECK(context.counted_by == ClickerTokenCount::Counter);
    CHECK(context.included == std::vector<size_t>{4, 5});
    CHECK(context.tokens == 93);
    CHECK(std::string(ClickerTokenCountName(context.counted_by)) == "counter");
}

TEST_CASE("clicker context: the estimate equals cl100k_base's count for a clicker prompt (when the encoding is installed)") {
    const char* home = std::getenv("HOME");
    const auto file = std::filesystem::path(home ? home : "") / ".cache/gpm/npm/node_modules/tiktoken/encoders/cl100k_base.json";
    if (!std::filesystem::is_regular_file(file)) {
        MESSAGE("cl100k_base.json not installed (run scripts/setup): skipped");
        return;
    }
    const Tokenizer cl100k = Tokenizer::LoadFile(file);
    const ClickerContext context = BuildClickerContext(ListingTuples(), Obs(90, 41, 140), {});
    CHECK(static_cast<int>(cl100k.Count(context.prompt)) == context.tokens);
    ClickerContextOptions options;
    options.count_tokens = TokenizerCounter(cl100k);
    CHECK(BuildClickerContext(ListingTuples(), Obs(90, 41, 140), options).tokens == 148);
}

TEST_CASE("clicker context: context options out of range are rejected naming the field") {
    ClickerContextOptions options;
    options.token_budget = 8;
    CHECK_THROWS_WITH_AS(ValidateClickerContextOptions(options), "context.token_budget: 8 is outside 16..1000000",
                         InputError);
    options.token_budget = 1024;
    options.negatives_without_positives = -1;
    CHECK_THROWS_WITH_AS(ValidateClickerContextOptions(options),
                         "context.negatives_without_positives: -1 is outside 0..1000", InputError);
}

TEST_CASE("clicker context: an answer of three numbers 0..100 decodes to an action") {
    CHECK(DecodeClickerAction("45,54,43").action == ClickerAction{{45, 54, 43}});
    CHECK(DecodeClickerAction(" 45, 54 ,43\n").action == ClickerAction{{45, 54, 43}});
    // A model that goes on writing tuples is read up to its first line.
    CHECK(DecodeClickerAction("0,100,50\n1: 88,31,154,109,54,133; 45,54,43").action == ClickerAction{{0, 100, 50}});
}

TEST_CASE("clicker context: invalid answers are reported with a reason") {
    CHECK(DecodeClickerAction("").error == "empty answer");
    CHECK(DecodeClickerAction("  \n").error == "empty answer");
    CHECK(DecodeClickerAction("45,54").error == "expected 3 numbers separated by commas, got 2");
    CHECK(DecodeClickerAction("45,54,43,50").error == "expected 3 numbers separated by commas, got 4");
    CHECK(DecodeClickerAction("45,154,43").error == "154 is outside 0..100");
    CHECK(DecodeClickerAction("45,-1,43").error == "-1 is outside 0..100");
    CHECK(DecodeClickerAction("move left").error == "expected 3 numbers separated by commas, got 1");
    CHECK(DecodeClickerAction("45,fifty,43").error == "'fifty' is not a whole number");
    CHECK(DecodeClickerAction("45,,43").error == "a number is missing between commas");
    CHECK(DecodeClickerAction("45,5.5,43").error == "'5.5' is not a whole number");
    CHECK_FALSE(DecodeClickerAction("45,54").action);
}

TEST_CASE("clicker context: a prompt reads back into its tuples and query") {
    const ClickerContext context = BuildClickerContext(ListingTuples(), Obs(90, 41, 140), {});
    const ParsedClickerPrompt parsed = ParseClickerPrompt(context.prompt);
    REQUIRE(parsed.examples.size() == 6);
    CHECK(parsed.examples[0].reward == 0);
    CHECK(parsed.examples[0].observation == Obs(80, 49, 138));
    CHECK(parsed.examples[3].reward == 1);
    CHECK(parsed.examples[3].action == ClickerAction{{45, 54, 43}});
    REQUIRE(parsed.query);
    CHECK(*parsed.query == Obs(90, 41, 140));
    CHECK_FALSE(ParseClickerPrompt("input:\n1 2 3\noutput:\n").query);
}
