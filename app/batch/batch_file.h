#pragma once
// The OpenAI batch file format that the OpenAI Batch API, `vllm run-batch` and a
// LiteLLM proxy share: requests out, one JSON object a line
//   {"custom_id": "RUN:ITEM", "method": "POST", "url": "/v1/completions", "body": {...}}
// and results back, one a line, in either of two shapes:
//   {"id": ..., "custom_id": ..., "response": {"status_code": 200, "request_id": ..., "body": {...}}, "error": null}
//   {"id": ..., "custom_id": ..., "response": {"id": ..., "choices": [...]}}      (vLLM without status_code)
// or, for a request that failed or never ran (OpenAI's error file, vLLM's error lines),
//   {"custom_id": ..., "response": null, "error": {"code": "...", "message": "..."}}
//   {"custom_id": ..., "response": {"status_code": 400, "request_id": ..., "body": null}, "error": "..."}.
// Pure functions, no network and no store: every bad line can be tested byte by byte.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace gpm {

// The OpenAI Batch API's limits on one input file: 50,000 requests and 200 MB. A run
// with more lines is split into several files, each under both.
inline constexpr std::size_t kBatchMaxLines = 50000;
inline constexpr std::size_t kBatchMaxBytes = 200u * 1000u * 1000u;

// "RUN:ITEM" for an item sent as one request, "RUN:ITEM#K" for its K-th request where
// samples go one request each.
std::string BatchCustomId(const std::string& run_id, const std::string& item_key, std::size_t request, std::size_t requests);
// The run id a custom id starts with ("" when it has no ':').
std::string BatchRunOf(std::string_view custom_id);

// One request line, without the newline; `body` is JSON text (the live client's body).
std::string BatchRequestLine(const std::string& custom_id, const std::string& url, const std::string& body);

// A request line read back (the check at import that an answer was asked with the
// prompt the program writes now): its custom id and body as compact JSON, so that
// formatting cannot differ from a body made again.
struct BatchRequest {
    std::string custom_id;
    std::string body;
};
// Throws InputError naming the file and line when a line is not a request line.
std::vector<BatchRequest> ParseBatchRequests(std::string_view text, const std::string& file);
std::vector<BatchRequest> ReadBatchRequestFile(const std::string& path);

// Lines in files under the limits: "requests.jsonl" stays that name when one file
// is enough, else "requests-1.jsonl", "requests-2.jsonl", ...
struct BatchFileSplit {
    std::vector<std::string> paths;
    std::vector<std::size_t> first_line;  // per file, the index of its first line
};
BatchFileSplit SplitBatchLines(const std::string& out, const std::vector<std::string>& lines,
                               std::size_t max_lines = kBatchMaxLines, std::size_t max_bytes = kBatchMaxBytes);

struct BatchOutputLine {
    std::string file;
    int line = 0;          // 1-based
    std::string custom_id;
    long status_code = 0;  // the response's HTTP status (200 when the shape has none); with `error`, 0 or the status beside it
    std::string body;      // the response body, JSON text
    std::string error;     // the line's error ("code: message"), when it carries no response
};

struct BatchOutputFile {
    std::vector<BatchOutputLine> lines;
    // The last line stopped inside its JSON (a file still being written or cut off in a
    // download): left out and said here, the rest is imported.
    std::string truncated;
};

// Parses one results file read from `text`. Throws InputError naming the file, the
// line and the field ("out.jsonl: line 3: custom_id: expected a string").
BatchOutputFile ParseBatchOutput(std::string_view text, const std::string& file);
// The same from a file (at most 1 GB).
BatchOutputFile ReadBatchOutputFile(const std::string& path);

}  // namespace gpm
