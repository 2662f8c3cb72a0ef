#include "tasks/improve/clicker_context.h"

#include <algorithm>
#include <charconv>
#include <numeric>

#include "tasks/core/error.h"
#include "tasks/model/builtin_common.h"
#include "tasks/prompt/tokenizer.h"

namespace gpm {

namespace {

void AppendNumbers(std::string& out, const int* values, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i) {
        if (i > 0) out += ',';
        out += std::to_string(values[i]);
    }
}

void AppendObservation(std::string& out, const ClickerObservation& observation) {
    AppendNumbers(out, observation.effector.data(), 3);
    out += ',';
    AppendNumbers(out, observation.block.data(), 3);
}

std::string_view Trim(std::string_view text) {
    const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
    while (!text.empty() && space(text.front())) text.remove_prefix(1);
    while (!text.empty() && space(text.back())) text.remove_suffix(1);
    return text;
}

// Comma-separated whole numbers in lo..hi, exactly `count` of them; an error names
// what is wrong.
std::optional<std::vector<int>> ParseNumbers(std::string_view text, std::size_t count, int lo, int hi,
                                             std::string* error) {
    std::vector<int> values;
    std::vector<std::string_view> parts;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = text.find(',', start);
        parts.push_back(Trim(text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
        if (comma == std::string_view::npos) break;
        start = comma + 1;
    }
    if (parts.size() != count) {
        *error = "expected " + std::to_string(count) + " numbers separated by commas, got " +
                 std::to_string(parts.size());
        return std::nullopt;
    }
    for (const auto part : parts) {
        int value = 0;
        const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
        if (part.empty() || ec != std::errc() || end != part.data() + part.size()) {
            *error = part.empty() ? "a number is missing between commas"
                                  : "'" + std::string(part) + "' is not a whole number";
            return std::nullopt;
        }
        if (value < lo || value > hi) {
            *error = std::to_string(value) + " is outside " + std::to_string(lo) + ".." + std::to_string(hi);
            return std::nullopt;
        }
        values.push_back(value);
    }
    return values;
}

std::optional<ClickerObservation> ParseObservation(std::string_view text) {
    std::string ignored;
    const auto values = ParseNumbers(text, 6, 0, kObservationMax, &ignored);
    if (!values) return std::nullopt;
    ClickerObservation observation;
    std::copy_n(values->begin(), 3, observation.effector.begin());
    std::copy_n(values->begin() + 3, 3, observation.block.begin());
    return observation;
}

}  // namespace

ClickerTokenCounter TokenizerCounter(const Tokenizer& tokenizer) {
    return [&tokenizer](std::string_view text) { return static_cast<int>(tokenizer.Count(text)); };
}

int EstimateClickerTokens(std::string_view text) { return static_cast<int>(SplitPieces(text).size()); }

void ValidateClickerContextOptions(const ClickerContextOptions& options, const char* where) {
    if (options.token_budget < 16 || options.token_budget > 1000000) {
        throw InputError(std::string(where) + ".token_budget: " + std::to_string(options.token_budget) +
                         " is outside 16..1000000");
    }
    if (options.negatives_without_positives < 0 || options.negatives_without_positives > 1000) {
        throw InputError(std::string(where) + ".negatives_without_positives: " +
                         std::to_string(options.negatives_without_positives) + " is outside 0..1000");
    }
}

const char* ClickerTokenCountName(ClickerTokenCount count) {
    return count == ClickerTokenCount::Counter ? "counter" : "estimate";
}

std::string FormatClickerTuple(int reward, const ClickerObservation& observation, const ClickerAction& action) {
    std::string line = std::to_string(reward) + ": ";
    AppendObservation(line, observation);
    line += "; ";
    line += FormatClickerAction(action);
    return line;
}

std::string FormatClickerQuery(const ClickerObservation& observation) {
    std::string line = "1: ";
    AppendObservation(line, observation);
    line += "; ";
    return line;
}

std::string FormatClickerAction(const ClickerAction& action) {
    std::string text;
    AppendNumbers(text, action.move.data(), 3);
    return text;
}

ClickerContext BuildClickerContext(std::span<const ClickerTuple> tuples, const ClickerObservation& query,
                                   const ClickerContextOptions& options) {
    ValidateClickerContextOptions(options);
    ClickerContext context;
    context.counted_by = options.count_tokens ? ClickerTokenCount::Counter : ClickerTokenCount::Estimate;
    const auto count = [&](std::string_view text) {
        return options.count_tokens ? options.count_tokens(text) : EstimateClickerTokens(text);
    };

    std::vector<std::size_t> negatives, positives;
    for (std::size_t i = 0; i < tuples.size(); ++i) (tuples[i].reward == 0 ? negatives : positives).push_back(i);
    // Keep the most recent of each group: drop from the front.
    const std::size_t keep_negatives =
        positives.empty() ? std::min(negatives.size(), static_cast<std::size_t>(options.negatives_without_positives))
                          : std::min(negatives.size(), positives.size());
    const std::size_t keep_positives = std::min(positives.size(), keep_negatives);
    negatives.erase(negatives.begin(), negatives.end() - static_cast<std::ptrdiff_t>(keep_negatives));
    positives.erase(positives.begin(), positives.end() - static_cast<std::ptrdiff_t>(keep_positives));

    const auto line_of = [&](std::size_t i) {
        return FormatClickerTuple(tuples[i].reward, tuples[i].observation, tuples[i].action) + "\n";
    };
    const std::string query_line = FormatClickerQuery(query);
    const auto assemble = [&] {
        std::string prompt;
        for (const auto i : negatives) prompt += line_of(i);
        for (const auto i : positives) prompt += line_of(i);
        prompt += query_line;
        return prompt;
    };
    // One drop removes the oldest pair, or the oldest negative while there are no
    // positives.
    const auto drop_oldest = [&] {
        if (!negatives.empty()) negatives.erase(negatives.begin());
        if (!positives.empty()) positives.erase(positives.begin());
    };

    // Lines are counted one by one first (cheap to trim), then the whole prompt is
    // checked, since a counter need not be additive over lines.
    std::vector<int> negative_tokens, positive_tokens;
    for (const auto i : negatives) negative_tokens.push_back(count(line_of(i)));
    for (const auto i : positives) positive_tokens.push_back(count(line_of(i)));
    int total = count(query_line) + std::accumulate(negative_tokens.begin(), negative_tokens.end(), 0) +
                std::accumulate(positive_tokens.begin(), positive_tokens.end(), 0);
    std::size_t dropped = 0;
    while (total > options.token_budget && dropped < negative_tokens.size()) {
        total -= negative_tokens[dropped];
        if (dropped < positive_tokens.size()) total -= positive_tokens[dropped];
        drop_oldest();
        ++dropped;
    }
    context.prompt = assemble();
    context.tokens = count(context.prompt);
    while (context.tokens > options.token_budget && !negatives.empty()) {
        drop_oldest();
        context.prompt = assemble();
        context.tokens = count(context.prompt);
    }
    context.over_budget = context.tokens > options.token_budget;
    context.negatives = static_cast<int>(negatives.size());
    context.positives = static_cast<int>(positives.size());
    context.included = negatives;
    context.included.insert(context.included.end(), positives.begin(), positives.end());
    return context;
}

ClickerDecodeResult DecodeClickerAction(std::string_view text) {
    ClickerDecodeResult result;
    const std::size_t newline = Trim(text).find('\n');
    const std::string_view line = Trim(Trim(text).substr(0, newline));
    if (line.empty()) {
        result.error = "empty answer";
        return result;
    }
    const auto values = ParseNumbers(line, 3, 0, kActionMax, &result.error);
    if (!values) return result;
    ClickerAction action;
    std::copy(values->begin(), values->end(), action.move.begin());
    result.action = action;
    return result;
}

ParsedClickerPrompt ParseClickerPrompt(std::string_view prompt) {
    ParsedClickerPrompt parsed;
    std::size_t start = 0;
    while (start <= prompt.size()) {
        const std::size_t end = std::min(prompt.find('\n', start), prompt.size());
        const std::string_view line = prompt.substr(start, end - start);
        const bool last = end == prompt.size();
        start = end + 1;
        const std::size_t colon = line.find(':');
        const std::size_t semicolon = line.find(';');
        if (colon == std::string_view::npos || semicolon == std::string_view::npos || semicolon < colon) continue;
        const std::string_view reward_text = Trim(line.substr(0, colon));
        int reward = 0;
        const auto [ptr, ec] = std::from_chars(reward_text.data(), reward_text.data() + reward_text.size(), reward);
        if (reward_text.empty() || ec != std::errc() || ptr != reward_text.data() + reward_text.size()) continue;
        const auto observation = ParseObservation(line.substr(colon + 1, semicolon - colon - 1));
        if (!observation) continue;
        const std::string_view action_text = Trim(line.substr(semicolon + 1));
        if (action_text.empty()) {
            if (last) parsed.query = observation;
            continue;
        }
        const ClickerDecodeResult action = DecodeClickerAction(action_text);
        if (!action.action) continue;
        parsed.examples.push_back({reward, *observation, *action.action});
    }
    return parsed;
}

}  // namespace gpm
