#pragma once
// A Model answered by an OpenAI-compatible server (OpenAI, vLLM, llama.cpp's server,
// Ollama) over libcurl. Complete() blocks and may be called from many threads at once:
// the client keeps at most `concurrency` requests in flight and shares one
// requests-per-minute budget between them. Failed requests are retried with
// exponential backoff and jitter (seeded: the same request waits the same way);
// errors say what to do about them. The API key is read from the environment at
// request time and never appears in any text this client produces.
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "app/models/llm/openai_protocol.h"
#include "tasks/core/rng.h"
#include "tasks/model/model.h"

namespace gpm {

namespace llm {
class HttpPool;
}

struct OpenAiConfig {
    ServerKind server = ServerKind::OpenAi;  // decides the extras a request carries
    std::string base_url;                    // empty: the preset's (PresetBaseUrl)
    std::string model;
    EndpointKind endpoint = EndpointKind::Completions;
    std::string api_key_env = "OPENAI_API_KEY";  // the variable's name; the key is never stored
    int concurrency = 8;
    double requests_per_minute = 0;  // 0 = no limit
    double request_timeout_s = 120;  // one HTTP attempt
    double total_timeout_s = 600;    // one Complete() call: waits, attempts and backoff
    int max_retries = 4;             // attempts = 1 + max_retries
    double backoff_initial_s = 0.5;  // doubles per retry, up to backoff_max_s, with jitter
    double backoff_max_s = 30;
    std::uint64_t retry_seed = 0x67706D2D72657472ull;  // jitter seed when request.seed is 0
    std::size_t max_body_bytes = std::size_t{16} << 20;
    std::map<std::string, double> logit_bias;  // token id -> bias, sent with every request
    VllmConstraintSpelling vllm_constraints = VllmConstraintSpelling::StructuredOutputs;
    int vllm_prompt_logprobs = 0;  // vLLM prompt_logprobs, 0 = not asked
};

// The wait before the retry that follows attempt `attempt` (0 for the first):
// backoff_initial_s doubled per attempt, capped at backoff_max_s, times an "equal
// jitter" factor in [0.5, 1) drawn from rng, so waits never collapse to zero.
double RetryBackoffSeconds(const OpenAiConfig& config, int attempt, Rng& rng);

struct ModelListResult {
    std::vector<std::string> models;
    std::string error;
    bool ok() const { return error.empty(); }
};

struct HealthResult {
    bool ok = false;
    std::string status;  // "ok", "loading model", "ok (3 models)"
    std::string error;
};

struct ContextLengthResult {
    int tokens = 0;      // > 0 when known
    std::string source;  // where it came from, e.g. "/props n_ctx"
    std::string error;
    bool ok() const { return tokens > 0; }
};

struct TokenizeResult {
    std::vector<long long> tokens;
    std::string error;
    bool ok() const { return error.empty(); }
};

class OpenAiModel : public Model {
public:
    explicit OpenAiModel(OpenAiConfig config);
    ~OpenAiModel() override;

    std::string Name() const override;  // "openai:MODEL"
    bool IsBaseline() const override { return false; }
    std::vector<Completion> Complete(const CompletionRequest& request) override;

    // Ends every request in flight and every wait of this model within milliseconds;
    // they return Completions with error "cancelled", and so do later requests, at
    // once, until Resume().
    void Cancel() override;
    void Resume();

    // What constraints this server honours, for the UI, e.g. "constraint not supported
    // by this server (openai): answers are not restricted".
    std::string ConstraintSupport() const;
    // Empty when `constraint` is honoured, else why not. Unsupported constraints are
    // left out of the request, not failed.
    std::string ConstraintProblem(const OutputConstraint& constraint) const;

    ModelListResult ListModels();       // GET {base}/models
    HealthResult Health();              // llama.cpp: GET {root}/health; others: GET {base}/models
    TokenizeResult Tokenize(const std::string& text);  // llama.cpp and vLLM: POST {root}/tokenize
    // The model's context length: llama.cpp GET {root}/props, then GET {base}/models.
    ContextLengthResult ContextLength();

    const OpenAiConfig& Config() const { return m_config; }
    const std::string& BaseUrl() const { return m_base; }
    // The server root: the base URL without its /v1.
    const std::string& RootUrl() const { return m_root; }
    // The body Complete() sends for `request` (first request, all samples if the server takes n).
    std::string RequestBody(const CompletionRequest& request) const;

private:
    struct CallResult;
    using Deadline = std::chrono::steady_clock::time_point;
    CallResult Call(bool post, const std::string& url, const std::string& body, const std::string& key, int max_retries,
                    std::uint64_t generation, Deadline deadline, std::uint64_t jitter_seed);
    // The user-facing error text of a failed call, with the key redacted.
    std::string Describe(const CallResult& result, const std::string& url, const std::string& key,
                         std::uint64_t generation);
    Deadline DeadlineIn(double seconds) const;
    std::string ApiKey() const;
    std::string KeyVariable() const { return "$" + m_config.api_key_env; }

    OpenAiConfig m_config;
    std::string m_base;
    std::string m_root;
    std::unique_ptr<llm::HttpPool> m_pool;
};

}  // namespace gpm
