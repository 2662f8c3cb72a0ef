// OpenAiModel. Sections:
//   1. construction, names, keys
//   2. one call: attempts, retries, backoff
//   3. error texts a user can act on
//   4. Complete(): samples, parsing, stop strings
//   5. helpers: models, health, tokenize, constraints
#include "app/models/llm/openai_model.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstdio>

#include "app/models/llm/http_pool.h"
#include "app/version.h"
#include "tasks/core/rng.h"

namespace gpm {

using llm::Clock;
using llm::HttpResponse;
using llm::TransferStatus;
using nlohmann::json;

// ---- 1. construction, names, keys --------------------------------------------------

namespace {

std::string WithoutTrailingSlash(std::string url) {
    while (!url.empty() && url.back() == '/') url.pop_back();
    return url;
}

std::string Seconds(double s) {
    char text[32];
    std::snprintf(text, sizeof text, s < 10 ? "%.1f s" : "%.0f s", s);
    return text;
}

}  // namespace

OpenAiModel::OpenAiModel(OpenAiConfig config) : m_config(std::move(config)) {
    m_base = WithoutTrailingSlash(m_config.base_url.empty() ? PresetBaseUrl(m_config.server) : m_config.base_url);
    m_root = m_base;
    if (m_root.ends_with("/v1")) m_root.resize(m_root.size() - 3);
    m_config.concurrency = std::max(1, m_config.concurrency);
    m_config.max_retries = std::max(0, m_config.max_retries);
    // Bounded so that deadlines stay far from the clock's limits.
    m_config.request_timeout_s = std::clamp(m_config.request_timeout_s, 0.001, 1e6);
    m_config.total_timeout_s = std::clamp(m_config.total_timeout_s, 0.001, 1e6);
    llm::HttpPoolOptions options;
    options.concurrency = m_config.concurrency;
    options.requests_per_minute = m_config.requests_per_minute;
    options.max_body_bytes = m_config.max_body_bytes;
    options.user_agent = std::string("gpm/") + ProgramVersion();
    m_pool = std::make_unique<llm::HttpPool>(std::move(options));
}

OpenAiModel::~OpenAiModel() = default;

std::string OpenAiModel::Name() const { return "openai:" + m_config.model; }

void OpenAiModel::Cancel() { m_pool->Cancel(); }
void OpenAiModel::Resume() { m_pool->Resume(); }

std::string OpenAiModel::ApiKey() const {
    if (m_config.api_key_env.empty()) return "";
    const char* value = std::getenv(m_config.api_key_env.c_str());
    return value ? value : "";
}

OpenAiModel::Deadline OpenAiModel::DeadlineIn(double seconds) const {
    return Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

// ---- 2. one call -------------------------------------------------------------------

namespace {

// Only what may go better on its own is retried: a request error gives the same
// answer every time, and each attempt may cost the server a whole generation.
bool IsRetryable(const HttpResponse& r) {
    switch (r.status) {
        case TransferStatus::Answered:
            if (r.http_status == 429) return r.body.find("insufficient_quota") == std::string::npos;
            if (r.http_status == 500) return llm::FindRequestProblem(r.body) == llm::RequestProblem::None;
            return r.http_status == 502 || r.http_status == 503 || r.http_status == 504;
        case TransferStatus::ConnectFailed:
        case TransferStatus::TimedOut:
        case TransferStatus::ConnectionLost:
        case TransferStatus::Truncated: return true;
        case TransferStatus::TooLarge:
        case TransferStatus::Cancelled:
        case TransferStatus::Failed: return false;
    }
    return false;
}

ErrorKind KindOfFailure(const HttpResponse& r, bool cancelled) {
    if (cancelled) return ErrorKind::Cancelled;
    switch (r.status) {
        case TransferStatus::Cancelled: return ErrorKind::Cancelled;
        case TransferStatus::ConnectFailed:
        case TransferStatus::ConnectionLost:
        case TransferStatus::Truncated: return ErrorKind::Connection;
        case TransferStatus::TimedOut: return ErrorKind::Timeout;
        case TransferStatus::TooLarge: return ErrorKind::Answer;
        case TransferStatus::Failed: return ErrorKind::Other;
        case TransferStatus::Answered: return llm::KindOfHttpError(r.http_status, r.body);
    }
    return ErrorKind::Other;
}

}  // namespace

double RetryBackoffSeconds(const OpenAiConfig& config, int attempt, Rng& rng) {
    const double step = std::min(config.backoff_max_s, config.backoff_initial_s * std::ldexp(1.0, attempt));
    return step * (0.5 + 0.5 * rng.Unit());  // "equal jitter": never less than half the step
}

OpenAiModel::CallResult OpenAiModel::Call(bool post, const std::string& url, const std::string& body,
                                          const std::string& key, int max_retries, std::uint64_t generation,
                                          Deadline deadline, std::uint64_t jitter_seed) {
    CallResult result;
    Rng rng = Rng::Derive(jitter_seed, 0x6261636B6F6666ull);
    for (int attempt = 0;; ++attempt) {
        const double remaining = std::chrono::duration<double>(deadline - Clock::now()).count();
        if (remaining <= 0) {
            result.out_of_time = true;
            return result;
        }
        llm::HttpRequest request;
        request.post = post;
        request.url = url;
        request.body = body;
        request.bearer_token = key;
        request.timeout_s = std::min(m_config.request_timeout_s, remaining);
        result.timeout_s = request.timeout_s;
        HttpResponse previous = std::move(result.response);
        result.response = m_pool->Exchange(request, generation, deadline);
        result.attempts = attempt + 1;
        HttpResponse& r = result.response;
        if (r.status == TransferStatus::Cancelled) {
            result.cancelled = true;
            return result;
        }
        if (r.status == TransferStatus::Answered && r.http_status >= 200 && r.http_status < 300) {
            result.ok = true;
            return result;
        }
        result.retryable = IsRetryable(r);
        if (r.status == TransferStatus::TimedOut && request.timeout_s < m_config.request_timeout_s) {
            // Cut short by the total timeout: the failure before it says more.
            result.out_of_time = true;
            if (attempt > 0) r = std::move(previous);
        }
        if (!result.retryable || attempt >= max_retries || result.out_of_time) return result;

        double wait = RetryBackoffSeconds(m_config, attempt, rng);
        const bool asked = r.status == TransferStatus::Answered && r.http_status == 429 && r.retry_after_s >= 0;
        if (asked) wait = std::max(wait, r.retry_after_s);
        const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wait));
        if (until >= deadline) {
            result.out_of_time = true;
            return result;
        }
        // The server's Retry-After is about the whole client, not this thread.
        if (asked) m_pool->PauseUntil(until);
        if (!m_pool->SleepUntil(until, generation)) {
            result.cancelled = true;
            return result;
        }
    }
}

// ---- 3. error texts ----------------------------------------------------------------

std::string OpenAiModel::Describe(const CallResult& result, const std::string& url, const std::string& key,
                                  std::uint64_t generation) {
    if (result.cancelled) return "cancelled";
    const HttpResponse& r = result.response;
    const std::string tries = result.attempts > 1 ? " (" + std::to_string(result.attempts) + " attempts)" : "";
    const std::string out_of_time =
        result.out_of_time && result.retryable ? "; gave up at the total timeout of " + Seconds(m_config.total_timeout_s) : "";
    const std::string detail = llm::Printable(r.detail, 200);
    std::string text;
    switch (r.status) {
        case TransferStatus::Cancelled: return "cancelled";
        case TransferStatus::ConnectFailed:
            text = "cannot connect to " + url + ": " +
                   (r.os_errno == ECONNREFUSED ? std::string("connection refused") : detail) +
                   "; is the server running?" + tries;
            break;
        case TransferStatus::TimedOut:
            if (r.detail.starts_with("waited"))  // for a slot or the rate limit, not for the server
                text = "no free connection to " + url + " within the total timeout of " +
                       Seconds(m_config.total_timeout_s) + ": lower the load or raise the timeout";
            else
                text = "no answer from " + url + " within " + Seconds(result.timeout_s) + tries;
            break;
        case TransferStatus::ConnectionLost:
            text = "the connection to " + url + " closed before an answer arrived: " + detail + tries;
            break;
        case TransferStatus::Truncated:
            text = "the server's answer is not valid JSON: it was cut off after " + std::to_string(r.body.size()) +
                   (r.content_length >= 0 ? " of " + std::to_string(r.content_length) : std::string()) +
                   " bytes (the connection closed early)" + tries;
            break;
        case TransferStatus::TooLarge:
            text = "the server's answer is larger than the " + std::to_string(m_config.max_body_bytes >> 20) +
                   " MB limit and was cut off";
            break;
        case TransferStatus::Failed:
            text = "the request to " + url + " failed: " + detail;
            break;
        case TransferStatus::Answered: {
            const long status = r.http_status;
            const std::string message = llm::ServerMessage(r.body);
            if (status == 401) {
                text = key.empty() ? "no API key: set " + KeyVariable() + " (the server at " + m_base + " asks for one)"
                                   : "the server refused the key: check " + KeyVariable() + " (server: " + message + ")";
            } else if (status == 403) {
                text = "the server at " + m_base + " refused access (HTTP 403): " + message + "; check " + KeyVariable();
            } else if (auto overflow = llm::FindContextOverflow(r.body)) {
                text = "the prompt does not fit the model's context";
                if (overflow->requested >= 0 && overflow->limit >= 0)
                    text += ": it needs " + std::to_string(overflow->requested) + " tokens, the context holds " +
                            std::to_string(overflow->limit);
                else if (overflow->limit >= 0)
                    text += ", which holds " + std::to_string(overflow->limit) + " tokens";
                else if (overflow->requested >= 0)
                    text += ": it needs " + std::to_string(overflow->requested) + " tokens";
                text += "; shorten the prompt or lower max tokens, or let gpm skip prompts that do not fit with "
                        "--context server (server: " + message + ")";
            } else if (status == 404) {
                // Either the model or the path is wrong: the model list tells which.
                const std::string models_url = m_base + "/models";
                const CallResult listed = Call(false, models_url, "", key, 0, generation,
                                               DeadlineIn(std::min(10.0, m_config.request_timeout_s)), 0);
                if (listed.cancelled) return "cancelled";
                std::string problem;
                const auto answer = listed.ok ? llm::ParseJson(listed.response.body, &problem) : std::nullopt;
                const auto ids = answer ? llm::ParseModelList(*answer) : std::vector<std::string>{};
                if (!answer) {
                    text = "HTTP 404 from " + url + ": " + message + " (the model list at " + models_url +
                           " could not be read either)";
                } else if (std::find(ids.begin(), ids.end(), m_config.model) == ids.end()) {
                    std::string names;
                    for (std::size_t i = 0; i < ids.size() && i < 50; ++i) names += (i ? ", " : "") + ids[i];
                    if (ids.size() > 50) names += ", ...";
                    text = "model \"" + m_config.model + "\" not found on the server at " + m_base +
                           (ids.empty() ? std::string("; it lists no models") : "; it has: " + names);
                } else {
                    text = "HTTP 404 from " + url + ": the server has model \"" + m_config.model +
                           "\" but not this endpoint; check the base URL (it usually ends in /v1) and the endpoint kind";
                if (!m_base.ends_with("/v1")) text += "; the base URL " + m_base + " has no /v1: try " + m_base + "/v1";
                }
            } else if (status == 429) {
                text = "rate limited by the server (HTTP 429)" + tries +
                       ": lower the concurrency or the requests per minute (server: " + message + ")";
                if (r.retry_after_s >= 0 && result.out_of_time)
                    text += "; it asked to wait " + Seconds(r.retry_after_s) + ", past the total timeout";
            } else if (const llm::RequestProblem problem = llm::FindRequestProblem(r.body);
                       problem != llm::RequestProblem::None) {
                text = "the server refused the request (HTTP " + std::to_string(status) + "): " + message;
                if (problem == llm::RequestProblem::Samples)
                    text += "; it takes one sample per request: give --server llamacpp (or --server auto), which "
                            "sends each sample as its own request";
                else if (problem == llm::RequestProblem::Unsupported)
                    text += std::string("; gpm shaped the request for a ") + ServerKindTitle(Kind()) +
                            " server: check --server";
                else if (problem == llm::RequestProblem::Context)
                    text += "; the prompt does not fit the server's context: let gpm skip such prompts with "
                            "--context server, or give the server a larger context";
                else if (problem == llm::RequestProblem::Malformed)
                    text += "; the server could not read the request body";
            } else if (status >= 500) {
                text = "the server at " + url + " failed (HTTP " + std::to_string(status) + ")" + tries + ": " + message;
            } else {
                text = "the server rejected the request (HTTP " + std::to_string(status) + "): " + message;
            }
            break;
        }
    }
    return llm::Redact(text + out_of_time, key);
}

// ---- 4. Complete() -----------------------------------------------------------------

namespace {

Completion Failure(const std::string& error, ErrorKind kind) {
    Completion c;
    c.error = error;
    c.error_kind = kind;
    c.finish_reason = "error";
    return c;
}

}  // namespace

std::string OpenAiModel::RequestBody(const CompletionRequest& request) const {
    llm::WireOptions wire;
    wire.server = Kind();
    wire.endpoint = m_config.endpoint;
    wire.model = m_config.model;
    wire.logit_bias = m_config.logit_bias;
    wire.vllm_constraints = m_config.vllm_constraints;
    wire.vllm_prompt_logprobs = m_config.vllm_prompt_logprobs;
    const int samples = AcceptsSamplesPerRequest(wire.server) ? std::max(1, request.samples) : 1;
    return llm::BuildRequestBody(request, wire, samples, request.seed)
        .dump(-1, ' ', false, json::error_handler_t::replace);  // a prompt with invalid UTF-8 gets U+FFFD
}

CompletionRequest OpenAiModel::SampleRequest(const CompletionRequest& request, std::size_t done) {
    CompletionRequest one = request;
    one.seed = request.seed + done;
    one.samples = done == 0 ? std::max(1, request.samples) : 1;
    return one;
}

std::vector<CompletionRequest> OpenAiModel::PlannedRequests(const CompletionRequest& request) const {
    const std::size_t samples = static_cast<std::size_t>(std::max(1, request.samples));
    std::vector<CompletionRequest> planned;
    // The first request asks for every sample where the server takes n.
    for (std::size_t done = 0; done < samples; done += AcceptsSamplesPerRequest(Kind()) && done == 0 ? samples : 1)
        planned.push_back(SampleRequest(request, done));
    return planned;
}

llm::ParsedAnswer OpenAiModel::ReadAnswer(std::string_view body, const CompletionRequest& request) const {
    llm::ParsedAnswer answer = llm::ParseAnswer(body, m_config.endpoint);
    answer.error = llm::Redact(answer.error, ApiKey());
    if (!answer.error.empty() && (answer.native_llamacpp || !m_base.ends_with("/v1")))
        answer.error += "; the base URL " + m_base + " has no /v1, so the server's own endpoint answered: use " +
                        m_base + "/v1";
    // Servers may take fewer stop strings than asked (OpenAI: 4).
    for (Completion& c : answer.choices)
        if (ApplyStopStrings(c.text, request.stop)) c.finish_reason = "stop";
    return answer;
}

std::vector<Completion> OpenAiModel::Complete(const CompletionRequest& request) {
    const std::uint64_t generation = m_pool->Generation();
    const std::string key = ApiKey();
    const std::size_t samples = static_cast<std::size_t>(std::max(1, request.samples));
    const std::string url = m_base + (m_config.endpoint == EndpointKind::Chat ? "/chat/completions" : "/completions");
    const std::uint64_t jitter_seed = request.seed != 0 ? request.seed : m_config.retry_seed;

    std::vector<Completion> out;
    out.reserve(samples);
    // One request for every sample where the server takes n; then (or else) one request
    // per missing sample, sample k with seed + k so that samples differ reproducibly.
    while (out.size() < samples) {
        const CompletionRequest one = SampleRequest(request, out.size());
        std::string body = RequestBody(one);
        // Each request has its own deadline: samples sent one by one each get the whole of it.
        const CallResult call = Call(true, url, body, key, m_config.max_retries, generation,
                                     DeadlineIn(m_config.total_timeout_s), jitter_seed + out.size());
        std::string error;
        ErrorKind kind = ErrorKind::None;
        llm::ParsedAnswer answer;
        if (!call.ok) {
            error = Describe(call, url, key, generation);
            kind = KindOfFailure(call.response, call.cancelled);
        } else {
            answer = ReadAnswer(call.response.body, request);
            error = answer.error;
            kind = ErrorKind::Answer;
        }
        if (!error.empty()) {
            while (out.size() < samples) out.push_back(Failure(error, kind));
            break;
        }
        for (Completion& c : answer.choices) {
            if (out.size() == samples) break;
            c.latency_ms = call.response.elapsed_ms;
            out.push_back(std::move(c));
        }
    }
    return out;
}

// ---- 5. helpers --------------------------------------------------------------------

std::string OpenAiModel::ConstraintSupport() const {
    switch (Kind()) {
        case ServerKind::Vllm:
            return m_config.vllm_constraints == VllmConstraintSpelling::Guided
                       ? "choices and regex, as vLLM guided_choice / guided_regex"
                       : "choices and regex, as vLLM structured_outputs";
        case ServerKind::LlamaCpp: return "choices and ARC grids, as llama.cpp GBNF grammars; other regex constraints not supported";
        case ServerKind::OpenAi:
        case ServerKind::Ollama: break;
    }
    return std::string("constraint not supported by this server (") + ServerKindName(Kind()) +
           "): answers are not restricted";
}

std::string OpenAiModel::ConstraintProblem(const OutputConstraint& constraint) const {
    return llm::ConstraintProblem(Kind(), constraint);
}

ModelListResult OpenAiModel::ListModels() {
    ModelListResult result;
    const std::string key = ApiKey();
    const std::string url = m_base + "/models";
    const std::uint64_t generation = m_pool->Generation();
    const CallResult call = Call(false, url, "", key, m_config.max_retries, generation,
                                 DeadlineIn(std::min(m_config.total_timeout_s, m_config.request_timeout_s * 2)),
                                 m_config.retry_seed);
    if (!call.ok) {
        result.error = Describe(call, url, key, generation);
        return result;
    }
    std::string problem;
    const auto answer = llm::ParseJson(call.response.body, &problem);
    if (!answer) result.error = "the server's answer is not valid JSON: " + problem;
    else if (!answer->is_object() || !answer->contains("data"))
        result.error = llm::Redact("the server's model list has no data: " + llm::Printable(call.response.body, 200), key);
    else result.models = llm::ParseModelList(*answer);
    return result;
}

HealthResult OpenAiModel::Health() {
    HealthResult health;
    if (Kind() != ServerKind::LlamaCpp) {
        const ModelListResult list = ListModels();
        health.ok = list.ok();
        health.error = list.error;
        if (health.ok) health.status = "ok (" + std::to_string(list.models.size()) + " models)";
        return health;
    }
    // llama.cpp: 200 {"status": "ok"} when ready, 503 while the model loads.
    const std::string key = ApiKey();
    const std::string url = m_root + "/health";
    const std::uint64_t generation = m_pool->Generation();
    const CallResult call =
        Call(false, url, "", key, 0, generation, DeadlineIn(std::min(10.0, m_config.request_timeout_s)), 0);
    std::string problem;
    const auto answer = call.response.status == TransferStatus::Answered ? llm::ParseJson(call.response.body, &problem)
                                                                         : std::nullopt;
    if (answer && answer->is_object() && answer->contains("status") && (*answer)["status"].is_string())
        health.status = llm::Printable((*answer)["status"].get<std::string>(), 100);
    if (call.ok) {
        health.ok = true;
        if (health.status.empty()) health.status = "ok";
    } else if (call.response.status == TransferStatus::Answered && call.response.http_status == 503) {
        if (health.status.empty()) health.status = "loading model";
        health.error = "the server at " + m_root + " is not ready: " + health.status;
    } else {
        health.error = Describe(call, url, key, generation);
    }
    return health;
}

ContextLengthResult OpenAiModel::ContextLength() {
    ContextLengthResult result;
    const std::string key = ApiKey();
    const auto get = [&](const std::string& url) -> std::optional<json> {
        const std::uint64_t generation = m_pool->Generation();
        const CallResult call = Call(false, url, "", key, 0, generation, DeadlineIn(std::min(10.0, m_config.request_timeout_s)), 0);
        if (!call.ok) {
            if (result.error.empty()) result.error = Describe(call, url, key, generation);
            return std::nullopt;
        }
        std::string problem;
        return llm::ParseJson(call.response.body, &problem);
    };
    if (Kind() == ServerKind::LlamaCpp)
        if (const auto props = get(m_root + "/props"))
            if (const auto n = llm::ParsePropsContextLength(*props)) {
                result.tokens = *n;
                result.source = "llama.cpp /props default_generation_settings.n_ctx (per slot)";
                return result;
            }
    if (const auto models = get(m_base + "/models")) {
        if (const auto n = llm::ParseModelContextLength(*models, m_config.model)) {
            result.tokens = *n;
            result.source = "/v1/models max_model_len";
            result.error.clear();
            return result;
        }
        result.error = "the server does not say the context length of \"" + m_config.model + "\": enter it by hand";
    }
    return result;
}

TokenizeResult OpenAiModel::Tokenize(const std::string& text) {
    TokenizeResult result;
    json body;
    if (Kind() == ServerKind::LlamaCpp) {
        body = {{"content", text}};
    } else if (Kind() == ServerKind::Vllm) {
        body = {{"model", m_config.model}, {"prompt", text}};
    } else {
        result.error = std::string("tokenize needs a llama.cpp or vLLM server; this one is ") +
                       ServerKindName(Kind());
        return result;
    }
    const std::string key = ApiKey();
    const std::string url = m_root + "/tokenize";  // the server root, not /v1
    const std::uint64_t generation = m_pool->Generation();
    const CallResult call = Call(true, url, body.dump(-1, ' ', false, json::error_handler_t::replace), key,
                                 m_config.max_retries, generation,
                                 DeadlineIn(std::min(m_config.total_timeout_s, m_config.request_timeout_s * 2)),
                                 m_config.retry_seed);
    if (!call.ok) {
        result.error = Describe(call, url, key, generation);
        return result;
    }
    std::string problem;
    const auto answer = llm::ParseJson(call.response.body, &problem);
    if (!answer) {
        result.error = "the server's answer is not valid JSON: " + problem;
        return result;
    }
    if (auto ids = llm::ParseTokenIds(*answer)) result.tokens = std::move(*ids);
    else result.error = llm::Redact("the server's answer has no token ids: " + llm::Printable(call.response.body, 200), key);
    return result;
}

}  // namespace gpm
