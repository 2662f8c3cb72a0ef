#pragma once
// The prompt of clicker training, in the format of the paper's listing:
//
//   0: 80,49,138,109,54,133; 45,44,55
//   0: 82,32,155,109,54,133; 48,59,48
//   1: 88,31,154,109,54,133; 45,54,43
//   1: 85,36,146,109,54,133; 57,54,46
//   1: 93,40,142,109,54,133; 
//
// One tuple a line: the reward, ": ", the observation (end-effector x,y,z then block
// x,y,z), "; ", the action (x,y,z). The last line is the query: reward 1 and the
// current observation, ending in "; ", so the model writes the action of a rewarded
// step.
//
// Which tuples (BuildClickerContext):
//   - Balanced: n negatives (reward 0) then n positives (reward 1), n = the smaller
//     of the two counts; each group holds its n most recent tuples, in the order they
//     happened (so the newest positive sits just above the query).
//   - No positives yet: the most recent negatives only, at most
//     negatives_without_positives of them (default 4), so the model sees the format
//     and what did not earn a click; 0 gives a prompt of the query alone.
//   - Token budget: the whole prompt, query included, must count at most
//     token_budget tokens; the oldest pair (oldest negative and oldest positive) goes
//     first, so the most recent tuples are kept. A query alone over the budget is
//     still sent, with over_budget set.
//   - Counting: options.count_tokens when set (e.g. TokenizerCounter(tokenizer) for
//     the model's own BPE), else an estimate: one token per piece of SplitPieces (a
//     run of digits or letters, one punctuation byte, a whitespace run). For these
//     lines of numbers below 1000 that equals cl100k_base's count (22 tokens for the
//     line above: "0" ":" " " "80" "," ... "55" "\n"). The result says which was used.
#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tasks/improve/clicker_tuple.h"

namespace gpm {

class Tokenizer;

using ClickerTokenCounter = std::function<int(std::string_view)>;
// Counts with the tokenizer, which must outlive the counter.
ClickerTokenCounter TokenizerCounter(const Tokenizer& tokenizer);
// The documented estimate (pieces of SplitPieces).
int EstimateClickerTokens(std::string_view text);

struct ClickerContextOptions {
    int token_budget = 1024;  // the paper's context limit for CartPole; 16..1000000
    int negatives_without_positives = 4;  // 0..1000
    ClickerTokenCounter count_tokens;            // empty: the estimate
};
// Throws InputError naming `where`.field.
void ValidateClickerContextOptions(const ClickerContextOptions& options, const char* where = "context");

enum class ClickerTokenCount { Counter, Estimate };
const char* ClickerTokenCountName(ClickerTokenCount count);  // "counter", "estimate"

struct ClickerContext {
    std::string prompt;
    std::vector<std::size_t> included;  // indices into the tuples, in prompt order
    int negatives = 0;
    int positives = 0;
    int tokens = 0;  // of the whole prompt, as counted
    ClickerTokenCount counted_by = ClickerTokenCount::Estimate;
    bool over_budget = false;  // the query alone is over the budget
};

// "0: 80,49,138,109,54,133; 45,44,55" (no newline).
std::string FormatClickerTuple(int reward, const ClickerObservation& observation, const ClickerAction& action);
// "1: 88,31,154,109,54,133; " (no newline): the line the model completes.
std::string FormatClickerQuery(const ClickerObservation& observation);
// "45,54,43".
std::string FormatClickerAction(const ClickerAction& action);

ClickerContext BuildClickerContext(std::span<const ClickerTuple> tuples, const ClickerObservation& query,
                                   const ClickerContextOptions& options);

// A model's answer: three whole numbers 0..100 separated by commas ("45,54,43";
// spaces around the numbers are allowed, and only the first line is read, so a model
// that goes on writing tuples is still understood).
struct ClickerDecodeResult {
    std::optional<ClickerAction> action;
    std::string error;  // why the answer is invalid, when action is empty
};
ClickerDecodeResult DecodeClickerAction(std::string_view text);

// A prompt read back (for builtin:clicker-nearest): the tuple lines, and the query
// observation when the last line is a query. Lines that are neither are skipped.
struct ParsedClickerPrompt {
    struct Example {
        int reward = 0;
        ClickerObservation observation;
        ClickerAction action;
    };
    std::vector<Example> examples;
    std::optional<ClickerObservation> query;
};
ParsedClickerPrompt ParseClickerPrompt(std::string_view prompt);

}  // namespace gpm
