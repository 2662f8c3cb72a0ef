#pragma once
// A run's results as text, in the two forms `gpm runs export` and the window's
// File > Export run results write: one JSON object a line (jsonl), or CSV with a
// header row. The columns (and JSONL keys), in order: run, item, split, task, test,
// model, server, prompt_hash, seed, correct, score, answer, completion,
// finish_reason, latency_ms, prompt_tokens, completion_tokens, cached, error,
// error_kind, decode_error, truncated, tokens, finished_at.
#include <string>
#include <vector>

#include "app/store/experiment_store.h"

namespace gpm {

// `format` is "jsonl" or "csv" (anything else throws std::invalid_argument).
std::string FormatRunResults(const RunRecord& run, const std::vector<ResultRecord>& results, const std::string& format);

}  // namespace gpm
