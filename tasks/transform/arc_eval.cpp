// Running a model on ARC tasks.
//
// Stop strings: the listing puts "\n---\n" after every example and starts the next
// one with "input:", so a model that has finished the answer grid goes on with
// "\n---" (or, if it skips the separator, "\ninput:"). Both are stop strings. A stop
// string that could occur inside a valid answer (an alphabet with a token "-" in the
// dense format writes a row "---") is left out: the decoder ends the grid at the same
// places anyway, the model only writes more text.
#include "tasks/transform/arc_eval.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "tasks/core/error.h"

namespace gpm {

namespace {

std::string_view Trim(std::string_view s) {
    const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
    while (!s.empty() && space(s.front())) s.remove_prefix(1);
    while (!s.empty() && space(s.back())) s.remove_suffix(1);
    return s;
}

const GridFormat& RequireFormat(const std::string& name) {
    const GridFormat* format = FindGridFormat(name);
    if (!format) throw InputError("unknown format \"" + name + "\", expected one of: " + GridFormatNames());
    return *format;
}

void CheckTestIndex(const ArcTask& task, int test_index) {
    if (test_index < 0 || test_index >= static_cast<int>(task.test.size())) {
        throw InputError(task.id + ": test index " + std::to_string(test_index) + " out of range, the task has " +
                         std::to_string(task.test.size()) + " test inputs");
    }
}

// True if `text` (what follows a newline) can be the beginning of an answer row,
// i.e. a prefix of prefix+token+(separator+prefix+token)*.
class RowStartChecker {
public:
    RowStartChecker(const GridFormat& format, const Alphabet& alphabet) : m_format(format), m_alphabet(alphabet) {}

    bool CanStartRow(std::string_view text) const { return Cell(text); }

private:
    // Either text ends inside `piece` (so text is a prefix of a row) or it continues.
    static int Step(std::string_view text, std::string_view piece) {
        if (piece.starts_with(text)) return 1;   // text ends within the piece
        if (text.starts_with(piece)) return 0;   // piece consumed, go on
        return -1;                                // mismatch
    }

    bool Cell(std::string_view text) const {
        if (text.empty()) return true;
        const int prefix = Step(text, m_format.cell_prefix);
        if (prefix != 0) return prefix == 1;
        text.remove_prefix(m_format.cell_prefix.size());
        if (text.empty()) return true;
        for (const auto& token : m_alphabet.Tokens()) {
            if (token.empty()) continue;
            const int step = Step(text, token);
            if (step == 1) return true;
            if (step == 0 && Separator(text.substr(token.size()))) return true;
        }
        return false;
    }

    bool Separator(std::string_view text) const {
        if (text.empty()) return true;
        const int step = Step(text, m_format.cell_separator);
        if (step != 0) return step == 1;
        return Cell(text.substr(m_format.cell_separator.size()));
    }

    const GridFormat& m_format;
    const Alphabet& m_alphabet;
};

std::vector<std::string> ArcStopStrings(const GridFormat& format, const Alphabet& alphabet) {
    // Newlines inside cells, or anywhere but at the end of the row separator, would
    // let an answer line start in the middle of a row: keep no stop strings then.
    const auto has_newline = [](std::string_view s) { return s.find('\n') != std::string_view::npos; };
    const std::string_view row_separator = format.row_separator;
    if (has_newline(format.cell_prefix) || has_newline(format.cell_separator) ||
        row_separator.find('\n') < row_separator.size() - 1) {
        return {};
    }
    for (const auto& token : alphabet.Tokens()) {
        if (has_newline(token)) return {};
    }
    const RowStartChecker checker(format, alphabet);
    std::vector<std::string> stop;
    for (const std::string_view marker : {Trim(format.example_separator), Trim(format.input_label)}) {
        if (marker.empty() || checker.CanStartRow(marker)) continue;
        stop.push_back("\n" + std::string(marker));
    }
    return stop;
}

}  // namespace

int ArcMaxAnswerTokens(const ArcPromptSettings& settings) {
    const GridFormat& format = RequireFormat(settings.format);
    size_t longest = 1;
    for (const auto& token : settings.alphabet.Tokens()) longest = std::max(longest, token.size());
    const size_t side = kArcMaxSide;
    const size_t row_bytes = side * (format.cell_prefix.size() + longest) + (side - 1) * format.cell_separator.size();
    const size_t grid_bytes = side * row_bytes + (side - 1) * format.row_separator.size() + 1;
    // Room for the stop string a server generates (and may count) before stopping.
    constexpr size_t kMargin = 16;
    return static_cast<int>(grid_bytes + kMargin);
}

std::vector<int> ResolveTrainOrder(const ArcTask& task, const ArcPromptSettings& settings) {
    const int count = static_cast<int>(task.train.size());
    std::vector<int> order;
    if (settings.train_order.empty()) {
        order.resize(static_cast<size_t>(count));
        for (int i = 0; i < count; ++i) order[static_cast<size_t>(i)] = i;
    } else {
        std::vector<bool> used(static_cast<size_t>(count), false);
        for (const int index : settings.train_order) {
            if (index < 0 || index >= count) {
                throw InputError(task.id + ": train pair " + std::to_string(index) + " out of range, the task has " +
                                 std::to_string(count) + " train pairs");
            }
            if (used[static_cast<size_t>(index)]) {
                throw InputError(task.id + ": train pair " + std::to_string(index) + " selected twice");
            }
            used[static_cast<size_t>(index)] = true;
            order.push_back(index);
        }
    }
    if (order.empty()) throw InputError(task.id + ": no train pairs selected");
    return order;
}

std::string BuildArcPrompt(const ArcTask& task, int test_index, const ArcPromptSettings& settings) {
    const GridFormat& format = RequireFormat(settings.format);
    CheckTestIndex(task, test_index);
    std::vector<GridPair> examples;
    for (const int index : ResolveTrainOrder(task, settings)) {
        const ArcPair& pair = task.train[static_cast<size_t>(index)];
        if (!pair.output) throw InputError(task.id + ": train[" + std::to_string(index) + "] has no output");
        examples.push_back({pair.input, *pair.output});
    }
    return EncodeTransformPrompt(examples, task.test[static_cast<size_t>(test_index)].input, format,
                                 settings.alphabet);
}

CompletionRequest BuildArcRequest(const ArcTask& task, int test_index, const ArcPromptSettings& settings) {
    const GridFormat& format = RequireFormat(settings.format);
    CompletionRequest request;
    request.prompt = BuildArcPrompt(task, test_index, settings);

    StructuredPrompt structured;
    for (const int index : ResolveTrainOrder(task, settings)) {
        const ArcPair& pair = task.train[static_cast<size_t>(index)];
        structured.examples.push_back({pair.input, *pair.output});
    }
    structured.query = task.test[static_cast<size_t>(test_index)].input;
    structured.alphabet_size = settings.alphabet.Size();
    // The answer ends with the newline a model writes before "---".
    structured.encode_answer = [format, alphabet = settings.alphabet](const Grid& grid) {
        return EncodeGrid(grid, format, alphabet) + "\n";
    };
    structured.decode_answer = [format, alphabet = settings.alphabet](const std::string& text) {
        return DecodeGrid(text, format, alphabet).grid;
    };
    request.structured = std::move(structured);
    request.stop = ArcStopStrings(format, settings.alphabet);
    request.max_tokens = ArcMaxAnswerTokens(settings);
    return request;
}

bool ArcTaskResult::Solved() const {
    return !tests.empty() && std::all_of(tests.begin(), tests.end(), [](const ArcTestResult& t) {
        return t.correct.value_or(false);
    });
}

bool ArcTaskResult::Scored() const {
    return !tests.empty() && std::all_of(tests.begin(), tests.end(), [](const ArcTestResult& t) {
        return t.correct.has_value();
    });
}

ArcTaskResult RunArcTask(const ArcTask& task, const ArcPromptSettings& settings, Model& model,
                         const CompletionRequest& params) {
    const GridFormat& format = RequireFormat(settings.format);
    ArcTaskResult result;
    result.task_id = task.id;
    result.split = task.split;
    result.tests.reserve(task.test.size());
    for (int t = 0; t < static_cast<int>(task.test.size()); ++t) {
        CompletionRequest request = BuildArcRequest(task, t, settings);
        ApplySamplingParams(request, params);

        ArcTestResult test;
        test.test_index = t;
        test.completion = FirstCompletion(model, request);
        test.prompt = std::move(request.prompt);
        if (test.completion.error.empty() && test.completion.finish_reason == kFinishAbstain) {
            test.decode_error = "the model abstained: it found no rule and no output size that fits the examples";
        } else if (test.completion.error.empty()) {
            DecodeResult decoded = DecodeGrid(test.completion.text, format, settings.alphabet);
            test.prediction = std::move(decoded.grid);
            test.decode_error = std::move(decoded.error);
        }
        const auto& expected = task.test[static_cast<size_t>(t)].output;
        if (expected) test.correct = test.prediction.has_value() && *test.prediction == *expected;
        result.tests.push_back(std::move(test));
    }
    return result;
}

void ArcSummary::Add(const ArcTaskResult& result) {
    ++tasks;
    if (result.Scored()) ++tasks_scored;
    if (result.Solved()) ++tasks_solved;
    for (const auto& test : result.tests) {
        ++tests;
        if (test.correct) ++tests_scored;
        if (test.correct.value_or(false)) ++tests_solved;
        if (!test.decode_error.empty()) ++decode_errors;
        if (!test.completion.error.empty()) ++model_errors;
        if (test.completion.server_truncated) ++truncated;
    }
}

std::string ArcResultToJsonLine(const ArcTaskResult& result) {
    using nlohmann::ordered_json;
    ordered_json line;
    line["id"] = result.task_id;
    line["split"] = result.split;
    line["solved"] = result.Scored() ? ordered_json(result.Solved()) : ordered_json(nullptr);
    ordered_json tests = ordered_json::array();
    for (const auto& test : result.tests) {
        ordered_json item;
        item["index"] = test.test_index;
        item["correct"] = test.correct ? ordered_json(*test.correct) : ordered_json(nullptr);
        item["prediction"] = test.prediction ? ordered_json(GridToRows(*test.prediction)) : ordered_json(nullptr);
        item["decode_error"] = test.decode_error;
        item["completion"] = test.completion.text;
        item["latency_ms"] = test.completion.latency_ms;
        item["error"] = test.completion.error;
        item["truncated_by_server"] = test.completion.server_truncated;
        if (!test.completion.tokens.empty()) {
            ordered_json tokens = ordered_json::array();
            for (const TokenLogprob& t : test.completion.tokens) {
                ordered_json token = {{"token", t.token}, {"logprob", t.logprob}};
                if (!t.top.empty()) {
                    ordered_json top = ordered_json::array();
                    for (const auto& [text, logprob] : t.top) top.push_back({{"token", text}, {"logprob", logprob}});
                    token["top"] = std::move(top);
                }
                tokens.push_back(std::move(token));
            }
            item["tokens"] = std::move(tokens);
        }
        if (!test.cell_confidence.empty()) item["cell_confidence"] = test.cell_confidence;
        tests.push_back(std::move(item));
    }
    line["tests"] = std::move(tests);
    // A server may send text that is not valid UTF-8; replace it rather than throw.
    return line.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
}

}  // namespace gpm
