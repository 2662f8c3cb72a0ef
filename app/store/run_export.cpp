#include "app/store/run_export.h"

#include <cstdio>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace gpm {
namespace {

using nlohmann::ordered_json;

std::string CsvField(const std::string& value) {
    if (value.find_first_of(",\"\r\n") == std::string::npos) return value;
    std::string quoted = "\"";
    for (const char c : value) {
        if (c == '"') quoted += '"';
        quoted += c;
    }
    return quoted + "\"";
}

// The export's columns, in order (also the JSONL keys).
constexpr const char* kColumns[] = {"run", "item", "split", "task", "test", "model", "server",
                                    "prompt_hash", "seed", "correct", "score", "answer", "completion",
                                    "finish_reason", "latency_ms", "prompt_tokens", "completion_tokens",
                                    "cached", "error", "error_kind", "decode_error", "truncated", "tokens",
                                    "finished_at"};

ordered_json ResultJson(const RunRecord& run, const ResultRecord& r) {
    ordered_json line;
    line["run"] = r.run_id;
    line["item"] = r.item_key;
    line["split"] = r.split;
    line["task"] = r.task_id;
    line["test"] = r.test_index;
    line["model"] = run.model;
    line["server"] = run.server;
    line["prompt_hash"] = r.prompt_hash;
    line["seed"] = r.seed;
    line["correct"] = r.correct ? ordered_json(*r.correct) : ordered_json(nullptr);
    line["score"] = r.score ? ordered_json(*r.score) : ordered_json(nullptr);
    line["answer"] = ordered_json::parse(r.answer, nullptr, false);
    if (line["answer"].is_discarded()) line["answer"] = nullptr;
    line["completion"] = r.completion;
    line["finish_reason"] = r.finish_reason;
    line["latency_ms"] = r.latency_ms;
    line["prompt_tokens"] = r.prompt_tokens >= 0 ? ordered_json(r.prompt_tokens) : ordered_json(nullptr);
    line["completion_tokens"] = r.completion_tokens >= 0 ? ordered_json(r.completion_tokens) : ordered_json(nullptr);
    line["cached"] = r.cached;
    line["error"] = r.error;
    line["error_kind"] = r.error_kind;
    line["decode_error"] = r.decode_error;
    // The server cut the prompt: an answer to another question, not a wrong one.
    line["truncated"] = r.truncated;
    // [[token, logprob, [[alternative, logprob], ...]], ...] as stored; null when none.
    line["tokens"] = r.tokens.empty() ? ordered_json(nullptr) : ordered_json::parse(r.tokens, nullptr, false);
    if (line["tokens"].is_discarded()) line["tokens"] = nullptr;
    line["finished_at"] = r.finished_at;
    return line;
}

std::string CsvValue(const ordered_json& value) {
    if (value.is_null()) return "";
    if (value.is_string()) return value.get<std::string>();
    if (value.is_number_float()) {
        char buffer[32];
        std::snprintf(buffer, sizeof buffer, "%.6g", value.get<double>());
        return buffer;
    }
    return value.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
}

std::string Dump(const ordered_json& j) { return j.dump(-1, ' ', false, ordered_json::error_handler_t::replace); }

}  // namespace

std::string FormatRunResults(const RunRecord& run, const std::vector<ResultRecord>& results, const std::string& format) {
    if (format != "jsonl" && format != "csv") throw std::invalid_argument("expected jsonl or csv, got \"" + format + "\"");
    std::string text;
    if (format == "csv") {
        for (const char* column : kColumns) text += std::string(text.empty() ? "" : ",") + column;
        text += "\r\n";
    }
    for (const auto& r : results) {
        const ordered_json line = ResultJson(run, r);
        if (format == "jsonl") {
            text += Dump(line);
            text += '\n';
            continue;
        }
        bool first = true;
        for (const char* column : kColumns) {
            if (!first) text += ',';
            first = false;
            text += CsvField(CsvValue(line.at(column)));
        }
        text += "\r\n";
    }
    return text;
}

}  // namespace gpm
