#pragma once
// A Model answered by an OpenAI-compatible server (OpenAI, vLLM, llama.cpp's server,
// Ollama) over libcurl. Complete() blocks and may be called from many threads at once:
// the client keeps at most `concurrency` requests in flight and shares one
// requests-per-minute budget between them. Only transient failures are retried
// (refused or broken connections, timeouts, 429, 502/503/504, and 500s that are not a
// known request error), with exponential backoff and jitter (seeded: the same request
// waits the same way); a request the server refused for what it asked is reported at
// once with the server's words and what to change (ErrorKind::Request). The API key is read from the environment at
// request time and never appears in any text this client produces.
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "app/models/llm/http_pool.h"
#include "app/models/llm/openai_protocol.h"
#include "tasks/core/rng.h"
#include "tasks/model/model.h"

namespace gpm {


struct OpenAiConfig {
    ServerKind server = ServerKind::OpenAi;  // decides the extras a request carries
    // Ask the server what it is (Probe) before the first request and use that instead of
    // `server` (--server auto).
    bool probe_server = false;
    std::string base_url;                    // empty: the preset's (PresetBaseUrl)
    std::string model;
    EndpointKind endpoint = EndpointKind::Completions;
    std::string api_key_env = "OPENAI_API_KEY";  // the variable's name; the key is never stored
    int concurrency = 8;
    double requests_per_minute = 0;  // 0 = no limit
    double request_timeout_s = 60;   // one HTTP attempt (--timeout)
    double total_timeout_s = 300;    // one request of Complete(): waits, attempts and backoff
    int max_retries = 3;             // attempts = 1 + max_retries (--retries)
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

// What a server said it is: llama.cpp answers GET /props, vLLM lists its models as
// owned_by "vllm", Ollama answers GET /api/version; anything else is spoken to as
// plain OpenAI.
struct ServerProbe {
    ServerKind kind = ServerKind::OpenAi;
    std::string found;  // how it was told, e.g. "llama.cpp (GET /props answered, 1 slot of 4096 tokens)"
    std::string error;  // set when the server could not be reached at all
    bool ok() const { return error.empty(); }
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

    // The kind requests are shaped for: config.server, or what Probe() found when
    // config.probe_server (asked once, on first use).
    ServerKind Kind() const;
    // Asks the server what it is (GET /props, GET /v1/models, GET /api/version).
    ServerProbe Probe();

    ModelListResult ListModels();       // GET {base}/models
    HealthResult Health();              // llama.cpp: GET {root}/health; others: GET {base}/models
    TokenizeResult Tokenize(const std::string& text);  // llama.cpp and vLLM: POST {root}/tokenize
    // The context one request may use: llama.cpp's per-slot n_ctx from GET {root}/props
    // (default_generation_settings.n_ctx), vLLM's max_model_len from GET {base}/models
    // (the model's entry, or the only one when the id differs, as llama.cpp's path ids do).
    ContextLengthResult ContextLength();

    const OpenAiConfig& Config() const { return m_config; }
    const std::string& BaseUrl() const { return m_base; }
    // The server root: the base URL without its /v1.
    const std::string& RootUrl() const { return m_root; }
    // The body Complete() sends for `request` (first request, all samples if the server takes n).
    std::string RequestBody(const CompletionRequest& request) const;
    // The request Complete() sends when `done` of request.samples answers are in: sample
    // `done` on with seed + done, all the rest where the server takes n, else one.
    static CompletionRequest SampleRequest(const CompletionRequest& request, std::size_t done);
    // The requests Complete() sends when every answer holds all the choices it asked
    // for: one where the server takes n, else one per sample (a batch file's lines).
    std::vector<CompletionRequest> PlannedRequests(const CompletionRequest& request) const;
    // A 2xx answer to `request` as Complete() reads it: the choices in index order with
    // the stop strings applied, or the error (key redacted, the /v1 hint) in `error`.
    llm::ParsedAnswer ReadAnswer(std::string_view body, const CompletionRequest& request) const;

private:
    struct CallResult {
        llm::HttpResponse response;
        int attempts = 0;
        bool ok = false;
        bool cancelled = false;
        bool out_of_time = false;  // stopped because the total timeout would pass
        bool retryable = false;    // the last failure was worth another attempt
        double timeout_s = 0;      // of the last attempt
    };
    using Deadline = std::chrono::steady_clock::time_point;
    CallResult Call(bool post, const std::string& url, const std::string& body, const std::string& key, int max_retries,
                    std::uint64_t generation, Deadline deadline, std::uint64_t jitter_seed);
    // The user-facing error text of a failed call, with the key redacted.
    std::string Describe(const CallResult& result, const std::string& url, const std::string& key,
                         std::uint64_t generation);
    // A GET with one attempt and a short deadline, for probes.
    CallResult Peek(const std::string& url, const std::string& key);
    Deadline DeadlineIn(double seconds) const;
    std::string ApiKey() const;
    std::string KeyVariable() const { return "$" + m_config.api_key_env; }

    OpenAiConfig m_config;
    mutable std::once_flag m_probed;
    mutable ServerKind m_kind = ServerKind::OpenAi;
    std::string m_base;
    std::string m_root;
    std::unique_ptr<llm::HttpPool> m_pool;
};

}  // namespace gpm
