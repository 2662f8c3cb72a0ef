#pragma once
// The OpenAI-compatible wire format that OpenAI, vLLM, llama.cpp's server and Ollama
// share, and each server's extras: request bodies in, answers and error texts out.
// Pure functions, no network, so every bad answer can be tested byte by byte.
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "tasks/model/gbnf.h"
#include "tasks/model/model.h"

namespace gpm {

// Which server is on the other end decides the extras a request may carry.
enum class ServerKind { OpenAi, Vllm, LlamaCpp, Ollama };
enum class EndpointKind { Completions, Chat };
// vLLM took choice/regex constraints as top-level guided_choice / guided_regex until
// v0.12 removed them for structured_outputs: {choice | regex}. Newer servers are the default.
enum class VllmConstraintSpelling { StructuredOutputs, Guided };

const char* ServerKindName(ServerKind kind);  // "openai", "vllm", "llamacpp", "ollama"
std::optional<ServerKind> ParseServerKind(std::string_view name);
// The preset's base URL: https://api.openai.com/v1, http://localhost:8000/v1, ...
std::string PresetBaseUrl(ServerKind kind);
// "llama.cpp", "vLLM", "Ollama", "OpenAI-compatible": for messages.
const char* ServerKindTitle(ServerKind kind);
// llama.cpp's server refuses n != 1 and Ollama ignores n: they get one request per sample.
bool AcceptsSamplesPerRequest(ServerKind kind);

}  // namespace gpm

namespace gpm::llm {

struct WireOptions {
    ServerKind server = ServerKind::OpenAi;
    EndpointKind endpoint = EndpointKind::Completions;
    std::string model;
    std::map<std::string, double> logit_bias;  // token id -> bias
    VllmConstraintSpelling vllm_constraints = VllmConstraintSpelling::StructuredOutputs;
    int vllm_prompt_logprobs = 0;              // 0 = not asked
};

// The JSON body of one request for `samples` answers with `seed`.
nlohmann::json BuildRequestBody(const CompletionRequest& request, const WireOptions& options, int samples,
                                std::uint64_t seed);
// Servers take seeds of 32 (llama.cpp) or 63 bits (vLLM, OpenAI); larger seeds are folded
// into 31 bits, small ones are sent as they are.
std::uint64_t WireSeed(std::uint64_t seed);
// llama.cpp reuses the KV cache of an earlier prompt unless told not to; the logits then
// depend on batch sizes, so reproducible requests (a seed, or temperature 0) turn it off.
bool LlamaCppCachePrompt(const CompletionRequest& request);

// Empty when the server honours the constraint, else why not (shown in the UI, printed
// by the CLI and stored with the run).
std::string ConstraintProblem(ServerKind server, const OutputConstraint& constraint);

// The choices of an answer, in index order, or `error` saying what is wrong with it.
// `truncated` is llama.cpp's flag that the prompt was cut to fit the context.
struct ParsedAnswer {
    std::vector<Completion> choices;
    std::string error;
    bool native_llamacpp = false;  // {"content": ...}: llama.cpp's own /completion answered
};
ParsedAnswer ParseAnswer(std::string_view body, EndpointKind endpoint);

// Parses JSON; on failure *problem says where: "invalid UTF-8 at byte 12 of 40",
// "it ends after 41 bytes, in the middle of a value", "syntax error at byte 3 of 40".
std::optional<nlohmann::json> ParseJson(std::string_view body, std::string* problem);
// The server's own words from an error answer (error.message, message, detail, or the
// start of the body), printable and at most ~300 bytes.
std::string ServerMessage(std::string_view body);

struct ContextOverflow {
    long long requested = -1;  // tokens the request needs, -1 when the server did not say
    long long limit = -1;      // tokens the context holds
};
// Set when an error answer says the prompt does not fit the model's context.
std::optional<ContextOverflow> FindContextOverflow(std::string_view body);

// A request the server refused for what it asked, whatever the HTTP status: sending it
// again gives the same answer. llama.cpp says most of these with HTTP 500 and
// "type": "server_error", so the status alone cannot tell them from a crash.
enum class RequestProblem {
    None,         // not a known request error (a 500 of this kind is worth a retry)
    Context,      // the prompt does not fit (or llama.cpp's "context shift is disabled")
    Samples,      // n > 1 refused ("Only one completion choice is allowed")
    Unsupported,  // a parameter the server does not take ("Unsupported param: echo")
    Malformed,    // the server could not read the body (a JSON parse error)
    Invalid,      // error.type "invalid_request_error" with none of the above
};
RequestProblem FindRequestProblem(std::string_view body);
// The kind of failure an answer with a non-2xx HTTP status is: rate limited (429), a
// server failure (5xx that is not a known request error), else a request error.
ErrorKind KindOfHttpError(long http_status, std::string_view body);

// data[].id of GET /models.
std::vector<std::string> ParseModelList(const nlohmann::json& answer);
// tokens: [1, 2] or [{id: 1, piece: "a"}, ...] (llama.cpp with_pieces).
std::optional<std::vector<long long>> ParseTokenIds(const nlohmann::json& answer);
// The context length a server reports: llama.cpp's /props
// (default_generation_settings.n_ctx, or n_ctx at the top), or the model's entry in
// /v1/models (vLLM max_model_len; context_length, context_window; llama.cpp
// meta.n_ctx_train). Empty when absent or not a positive integer.
std::optional<int> ParsePropsContextLength(const nlohmann::json& props);
std::optional<int> ParseModelContextLength(const nlohmann::json& models, const std::string& model);

bool IsValidUtf8(std::string_view text, std::size_t* bad_at = nullptr);
// Text safe to show and store: valid UTF-8 is kept, control characters and invalid
// bytes are escaped (\n, \x8F), and it is cut after max_bytes with "...".
std::string Printable(std::string_view text, std::size_t max_bytes);
// Replaces every occurrence of secret (when at least 4 bytes long) with "[redacted]".
std::string Redact(std::string text, const std::string& secret);

}  // namespace gpm::llm
