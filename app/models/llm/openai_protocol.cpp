// The OpenAI-compatible wire format. Sections:
//   1. server kinds and presets
//   2. request bodies and server extras
//   3. constraints (GBNF for llama.cpp)
//   4. text checks: UTF-8, printable excerpts, redaction
//   5. JSON parsing with positions, server messages, context overflow
//   6. answers: choices, logprobs, usage; model lists; token ids
#include "app/models/llm/openai_protocol.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>

#include "tasks/core/json_read.h"

namespace gpm {

// ---- 1. server kinds and presets ---------------------------------------------------

const char* ServerKindName(ServerKind kind) {
    switch (kind) {
        case ServerKind::OpenAi: return "openai";
        case ServerKind::Vllm: return "vllm";
        case ServerKind::LlamaCpp: return "llamacpp";
        case ServerKind::Ollama: return "ollama";
    }
    return "openai";
}

std::optional<ServerKind> ParseServerKind(std::string_view name) {
    for (ServerKind kind : {ServerKind::OpenAi, ServerKind::Vllm, ServerKind::LlamaCpp, ServerKind::Ollama})
        if (name == ServerKindName(kind)) return kind;
    if (name == "llama.cpp") return ServerKind::LlamaCpp;
    return std::nullopt;
}

std::string PresetBaseUrl(ServerKind kind) {
    switch (kind) {
        case ServerKind::OpenAi: return "https://api.openai.com/v1";
        case ServerKind::Vllm: return "http://localhost:8000/v1";
        case ServerKind::LlamaCpp: return "http://localhost:8080/v1";
        case ServerKind::Ollama: return "http://localhost:11434/v1";
    }
    return "";
}

const char* ServerKindTitle(ServerKind kind) {
    switch (kind) {
        case ServerKind::OpenAi: return "OpenAI-compatible";
        case ServerKind::Vllm: return "vLLM";
        case ServerKind::LlamaCpp: return "llama.cpp";
        case ServerKind::Ollama: return "Ollama";
    }
    return "OpenAI-compatible";
}

bool AcceptsSamplesPerRequest(ServerKind kind) { return kind == ServerKind::OpenAi || kind == ServerKind::Vllm; }

}  // namespace gpm

namespace gpm::llm {

using nlohmann::json;

// ---- 2. request bodies and server extras -------------------------------------------

std::uint64_t WireSeed(std::uint64_t seed) {
    if (seed <= 0x7FFFFFFFull) return seed;
    return (seed ^ (seed >> 31) ^ (seed >> 62)) & 0x7FFFFFFFull;
}

bool LlamaCppCachePrompt(const CompletionRequest& request) { return request.seed == 0 && request.temperature > 0.0; }

namespace {

bool HasConstraint(const std::optional<OutputConstraint>& c) {
    return c && (!c->choices.empty() || !c->regex.empty());
}

}  // namespace

json BuildRequestBody(const CompletionRequest& request, const WireOptions& options, int samples, std::uint64_t seed) {
    json body = json::object();
    body["model"] = options.model;
    if (options.endpoint == EndpointKind::Chat)
        body["messages"] = json::array({json{{"role", "user"}, {"content", request.prompt}}});
    else
        body["prompt"] = request.prompt;
    if (request.max_tokens > 0) body["max_tokens"] = request.max_tokens;
    body["temperature"] = request.temperature;
    body["top_p"] = request.top_p;
    if (AcceptsSamplesPerRequest(options.server)) body["n"] = std::max(1, samples);
    body["seed"] = WireSeed(seed);
    if (!request.stop.empty()) {
        json stop = json::array();
        for (const auto& s : request.stop) {
            if (s.empty()) continue;
            // OpenAI takes at most 4; the rest are applied to the text on arrival.
            if (options.server == ServerKind::OpenAi && stop.size() == 4) break;
            stop.push_back(s);
        }
        if (!stop.empty()) body["stop"] = stop;
    }
    if (request.logprobs > 0) {
        if (options.endpoint == EndpointKind::Chat) {
            body["logprobs"] = true;
            body["top_logprobs"] = request.logprobs;
        } else {
            body["logprobs"] = request.logprobs;
        }
    }
    if (!options.logit_bias.empty()) {
        if (options.server == ServerKind::LlamaCpp) {
            // llama.cpp (b4748) ignores the object form; it honours [[id, bias], ...],
            // where a token may also be given as its text.
            json bias = json::array();
            for (const auto& [token, value] : options.logit_bias) {
                const bool numeric = !token.empty() && token.find_first_not_of("0123456789") == std::string::npos &&
                                     token.size() < 10;
                bias.push_back(json::array({numeric ? json(std::stoll(token)) : json(token), value}));
            }
            body["logit_bias"] = bias;
        } else {
            json bias = json::object();
            for (const auto& [token, value] : options.logit_bias) bias[token] = value;
            body["logit_bias"] = bias;
        }
    }

    const auto& constraint = request.constraint;
    switch (options.server) {
        case ServerKind::LlamaCpp:
            body["cache_prompt"] = LlamaCppCachePrompt(request);
            if (request.logprobs > 0) body["n_probs"] = request.logprobs;
            if (constraint && !constraint->grammar.empty()) body["grammar"] = constraint->grammar;
            else if (constraint && !constraint->choices.empty()) body["grammar"] = GbnfForChoices(constraint->choices);
            break;
        case ServerKind::Vllm:
            if (HasConstraint(constraint)) {
                const bool choice = !constraint->choices.empty();
                if (options.vllm_constraints == VllmConstraintSpelling::Guided) {
                    if (choice) body["guided_choice"] = constraint->choices;
                    else body["guided_regex"] = constraint->regex;
                } else {
                    body["structured_outputs"] =
                        choice ? json{{"choice", constraint->choices}} : json{{"regex", constraint->regex}};
                }
            }
            if (options.vllm_prompt_logprobs > 0) body["prompt_logprobs"] = options.vllm_prompt_logprobs;
            break;
        case ServerKind::OpenAi:
        case ServerKind::Ollama:
            break;
    }
    return body;
}

// ---- 3. constraints ----------------------------------------------------------------

std::string ConstraintProblem(ServerKind server, const OutputConstraint& constraint) {
    if (constraint.choices.empty() && constraint.regex.empty() && constraint.grammar.empty()) return "";
    switch (server) {
        case ServerKind::Vllm:
            if (!constraint.choices.empty() || !constraint.regex.empty()) return "";
            break;
        case ServerKind::LlamaCpp:
            if (!constraint.choices.empty() || !constraint.grammar.empty()) return "";
            return "regex constraint not supported by this server (llama.cpp takes grammars, and none was given): "
                   "answers are not restricted";
        case ServerKind::OpenAi:
        case ServerKind::Ollama: break;  // Ollama's format is JSON only, OpenAI has none
    }
    return std::string("constraint not supported by this server (") + ServerKindName(server) +
           "): answers are not restricted";
}

// ---- 4. text checks ----------------------------------------------------------------

namespace {

// Length of the valid UTF-8 sequence starting at text[i], 0 if invalid.
std::size_t Utf8SequenceLength(std::string_view text, std::size_t i) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char c = byte(i);
    if (c < 0x80) return 1;
    std::size_t n;
    unsigned char lo = 0x80, hi = 0xBF;  // allowed range of the second byte
    if (c >= 0xC2 && c <= 0xDF) n = 2;
    else if (c >= 0xE0 && c <= 0xEF) {
        n = 3;
        if (c == 0xE0) lo = 0xA0;        // overlong
        else if (c == 0xED) hi = 0x9F;   // surrogates
    } else if (c >= 0xF0 && c <= 0xF4) {
        n = 4;
        if (c == 0xF0) lo = 0x90;        // overlong
        else if (c == 0xF4) hi = 0x8F;   // above U+10FFFF
    } else {
        return 0;
    }
    if (i + n > text.size()) return 0;
    if (byte(i + 1) < lo || byte(i + 1) > hi) return 0;
    for (std::size_t k = 2; k < n; ++k)
        if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
    return n;
}

}  // namespace

bool IsValidUtf8(std::string_view text, std::size_t* bad_at) {
    for (std::size_t i = 0; i < text.size();) {
        const std::size_t n = Utf8SequenceLength(text, i);
        if (n == 0) {
            if (bad_at) *bad_at = i;
            return false;
        }
        i += n;
    }
    return true;
}

std::string Printable(std::string_view text, std::size_t max_bytes) {
    std::string out;
    std::size_t i = 0;
    while (i < text.size()) {
        if (out.size() >= max_bytes) {
            out += "...";
            break;
        }
        const unsigned char c = static_cast<unsigned char>(text[i]);
        const std::size_t n = Utf8SequenceLength(text, i);
        if (n > 1) {
            out.append(text.substr(i, n));
            i += n;
            continue;
        }
        if (c == '\n') out += "\\n";
        else if (c == '\r') out += "\\r";
        else if (c == '\t') out += "\\t";
        else if (n == 1 && c >= 0x20 && c != 0x7F) out += static_cast<char>(c);
        else {
            char hex[8];
            std::snprintf(hex, sizeof hex, "\\x%02X", c);
            out += hex;
        }
        ++i;
    }
    return out;
}

std::string Redact(std::string text, const std::string& secret) {
    if (secret.size() < 4) return text;
    for (std::size_t at = text.find(secret); at != std::string::npos; at = text.find(secret, at)) {
        text.replace(at, secret.size(), "[redacted]");
        at += 10;
    }
    return text;
}

// ---- 5. JSON parsing, server messages, context overflow ----------------------------

std::optional<json> ParseJson(std::string_view body, std::string* problem) {
    const auto fail = [&](std::string why) -> std::optional<json> {
        if (problem) *problem = std::move(why);
        return std::nullopt;
    };
    if (body.find_first_not_of(" \t\r\n") == std::string_view::npos) return fail("the answer is empty");
    std::size_t bad = 0;
    if (!IsValidUtf8(body, &bad))
        return fail("invalid UTF-8 at byte " + std::to_string(bad) + " of " + std::to_string(body.size()));
    try {
        // The size is the HTTP client's to limit (max_body_bytes); the depth is ours.
        return ReadJson(body, "answer", {.max_bytes = std::numeric_limits<std::size_t>::max()});
    } catch (const JsonSyntaxError& e) {
        if (e.at_end)
            return fail("it ends after " + std::to_string(body.size()) + " bytes, in the middle of a value (truncated?)");
        return fail("syntax error at byte " + std::to_string(e.byte) + " of " + std::to_string(body.size()));
    } catch (const InputError& e) {
        return fail(std::string(e.what()).substr(8));  // without "answer: "
    }
}

std::string ServerMessage(std::string_view body) {
    constexpr std::size_t kMax = 300;
    std::string ignored;
    if (auto j = ParseJson(body, &ignored); j && j->is_object()) {
        const json* error = j->contains("error") ? &(*j)["error"] : nullptr;
        if (error && error->is_object() && error->contains("message") && (*error)["message"].is_string())
            return Printable((*error)["message"].get<std::string>(), kMax);
        if (error && error->is_string()) return Printable(error->get<std::string>(), kMax);
        if (j->contains("message") && (*j)["message"].is_string()) return Printable((*j)["message"].get<std::string>(), kMax);
        if (j->contains("detail")) {
            const json& d = (*j)["detail"];
            return Printable(d.is_string() ? d.get<std::string>() : d.dump(-1, ' ', false, json::error_handler_t::replace), kMax);
        }
    }
    return Printable(body, kMax);
}

namespace {

std::string StringOr(const json& object, const char* key, std::string fallback = "") {
    if (!object.is_object() || !object.contains(key) || !object[key].is_string()) return fallback;
    return object[key].get<std::string>();
}

long long NumberField(const json& object, const char* key) {
    if (!object.is_object() || !object.contains(key)) return -1;
    const json& v = object[key];
    return v.is_number_integer() ? v.get<long long>() : -1;
}

std::string Lower(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
}

// The number in "<lead>1234<tail>", the first such in text; -1 if none.
long long CountAfter(const std::string& text, std::string_view lead, std::string_view tail) {
    for (std::size_t at = text.find(lead); at != std::string::npos; at = text.find(lead, at + 1)) {
        std::size_t end = at + lead.size();
        long long value = 0;
        while (end < text.size() && std::isdigit(static_cast<unsigned char>(text[end])) && value < (1LL << 50))
            value = value * 10 + (text[end++] - '0');
        if (end == at + lead.size()) continue;
        if (std::string_view(text).substr(end).starts_with(tail)) return value;
    }
    return -1;
}

}  // namespace

std::optional<ContextOverflow> FindContextOverflow(std::string_view body) {
    ContextOverflow overflow;
    bool found = false;
    std::string ignored;
    if (auto j = ParseJson(body, &ignored); j && j->is_object() && j->contains("error")) {
        const json& e = (*j)["error"];
        if (e.is_object()) {
            if (StringOr(e, "type") == "exceed_context_size_error" || StringOr(e, "code") == "context_length_exceeded")
                found = true;
            overflow.requested = NumberField(e, "n_prompt_tokens");  // llama.cpp
            overflow.limit = NumberField(e, "n_ctx");
        }
    }
    const std::string message = Lower(ServerMessage(body));
    if (message.find("context") != std::string::npos &&
        (message.find("maximum") != std::string::npos || message.find("exceed") != std::string::npos ||
         message.find("too long") != std::string::npos || message.find("longer than") != std::string::npos))
        found = true;
    if (!found) return std::nullopt;

    // OpenAI and vLLM: "This model's maximum context length is 4096 tokens. However, you
    // requested 5000 tokens (...)" / "your messages resulted in 5000 tokens" /
    // "your request has 5000 input tokens".
    if (overflow.limit < 0) overflow.limit = CountAfter(message, "maximum context length is ", "");
    for (const char* lead : {"resulted in ", "requested ", "has ", "contains "}) {
        if (overflow.requested >= 0) break;
        overflow.requested = CountAfter(message, lead, " tokens");
        if (overflow.requested < 0) overflow.requested = CountAfter(message, lead, " input tokens");
    }
    return overflow;
}

ErrorKind KindOfHttpError(long http_status, std::string_view body) {
    if (http_status == 429) return ErrorKind::RateLimited;
    if (http_status >= 500 && FindRequestProblem(body) == RequestProblem::None) return ErrorKind::Server;
    return ErrorKind::Request;
}

RequestProblem FindRequestProblem(std::string_view body) {
    if (FindContextOverflow(body)) return RequestProblem::Context;
    const std::string message = Lower(ServerMessage(body));
    const auto has = [&](const char* words) { return message.find(words) != std::string::npos; };
    if (has("context shift is disabled")) return RequestProblem::Context;
    if (has("only one completion choice")) return RequestProblem::Samples;
    if (has("unsupported param")) return RequestProblem::Unsupported;
    if (has("json.exception") || has("parse error") || has("invalid json")) return RequestProblem::Malformed;
    std::string ignored;
    if (auto j = ParseJson(body, &ignored); j && j->is_object() && j->contains("error"))
        if (StringOr((*j)["error"], "type") == "invalid_request_error") return RequestProblem::Invalid;
    return RequestProblem::None;
}

// ---- 6. answers --------------------------------------------------------------------

namespace {

double LogprobOf(const json& entry) {
    return entry.is_object() && entry.contains("logprob") && entry["logprob"].is_number()
               ? entry["logprob"].get<double>() : std::numeric_limits<double>::quiet_NaN();
}

void ParseLogprobs(const json& logprobs, Completion& out) {
    if (!logprobs.is_object()) return;
    // Chat (and llama.cpp's completions): content[j] = {token, logprob, top_logprobs: [{token, logprob}]}.
    if (logprobs.contains("content") && logprobs["content"].is_array()) {
        for (const json& entry : logprobs["content"]) {
            TokenLogprob t;
            t.token = StringOr(entry, "token");
            t.logprob = LogprobOf(entry);
            if (entry.is_object() && entry.contains("top_logprobs") && entry["top_logprobs"].is_array())
                for (const json& alt : entry["top_logprobs"])
                    if (alt.is_object()) t.top.emplace_back(StringOr(alt, "token"), LogprobOf(alt));
            out.tokens.push_back(std::move(t));
        }
        return;
    }
    // Completions: tokens[j] with token_logprobs[j] (null for a first echoed token) and
    // top_logprobs[j] = {token: logprob, ...}.
    if (logprobs.contains("tokens") && logprobs["tokens"].is_array()) {
        const json& tokens = logprobs["tokens"];
        const json empty = json::array();
        const json& values = logprobs.contains("token_logprobs") && logprobs["token_logprobs"].is_array()
                                 ? logprobs["token_logprobs"] : empty;
        const json& tops = logprobs.contains("top_logprobs") && logprobs["top_logprobs"].is_array()
                               ? logprobs["top_logprobs"] : empty;
        for (std::size_t j = 0; j < tokens.size(); ++j) {
            TokenLogprob t;
            t.token = tokens[j].is_string() ? tokens[j].get<std::string>() : "";
            t.logprob = j < values.size() && values[j].is_number() ? values[j].get<double>()
                                                                     : std::numeric_limits<double>::quiet_NaN();
            if (j < tops.size() && tops[j].is_object())
                for (const auto& [token, value] : tops[j].items())
                    if (value.is_number()) t.top.emplace_back(token, value.get<double>());
            std::stable_sort(t.top.begin(), t.top.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
            out.tokens.push_back(std::move(t));
        }
    }
}

}  // namespace

ParsedAnswer ParseAnswer(std::string_view body, EndpointKind endpoint) {
    ParsedAnswer answer;
    std::string problem;
    const auto j = ParseJson(body, &problem);
    if (!j) {
        answer.error = "the server's answer is not valid JSON: " + problem + "; it begins: " + Printable(body, 80);
        return answer;
    }
    if (!j->is_object() || !j->contains("choices") || !(*j)["choices"].is_array() || (*j)["choices"].empty()) {
        if (j->is_object() && j->contains("error"))
            answer.error = "the server answered with an error: " + ServerMessage(body);
        else
            answer.error = "the server's answer has no choices: " + Printable(body, 200);
        answer.native_llamacpp = j->is_object() && j->contains("content") && j->contains("tokens_predicted");
        return answer;
    }
    int prompt_tokens = -1, completion_tokens = -1;
    // llama.cpp's native answers say "truncated": true when the prompt was cut to fit.
    const bool truncated = j->contains("truncated") && (*j)["truncated"].is_boolean() && (*j)["truncated"].get<bool>();
    if (j->contains("usage") && (*j)["usage"].is_object()) {
        const json& usage = (*j)["usage"];
        prompt_tokens = static_cast<int>(NumberField(usage, "prompt_tokens"));
        completion_tokens = static_cast<int>(NumberField(usage, "completion_tokens"));
    }
    std::vector<std::pair<long long, Completion>> indexed;
    const json& choices = (*j)["choices"];
    for (std::size_t i = 0; i < choices.size(); ++i) {
        const json& choice = choices[i];
        if (!choice.is_object()) {
            answer.error = "the server's answer has a choice that is not an object: " + Printable(body, 200);
            return answer;
        }
        Completion c;
        const bool has_text = choice.contains("text") && choice["text"].is_string();
        const bool has_message = choice.contains("message") && choice["message"].is_object();
        if (endpoint == EndpointKind::Completions && has_text) c.text = choice["text"].get<std::string>();
        else if (has_message) c.text = StringOr(choice["message"], "content");  // content: null is an empty answer
        else if (has_text) c.text = choice["text"].get<std::string>();
        else {
            answer.error = "the server's answer has a choice without text: " + Printable(body, 200);
            return answer;
        }
        c.finish_reason = StringOr(choice, "finish_reason");
        if (choice.contains("logprobs")) ParseLogprobs(choice["logprobs"], c);
        c.prompt_tokens = prompt_tokens;
        c.server_truncated = truncated || (choice.contains("truncated") && choice["truncated"].is_boolean() &&
                                           choice["truncated"].get<bool>());
        const long long index = NumberField(choice, "index");
        indexed.emplace_back(index >= 0 ? index : static_cast<long long>(i), std::move(c));
    }
    std::stable_sort(indexed.begin(), indexed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (auto& [index, c] : indexed) {
        // usage counts every choice together: per choice it is known only for one choice,
        // or from its token list.
        if (indexed.size() == 1) c.completion_tokens = completion_tokens;
        else if (!c.tokens.empty()) c.completion_tokens = static_cast<int>(c.tokens.size());
        answer.choices.push_back(std::move(c));
    }
    return answer;
}

std::vector<std::string> ParseModelList(const json& answer) {
    std::vector<std::string> ids;
    const json* data = nullptr;
    if (answer.is_object() && answer.contains("data") && answer["data"].is_array()) data = &answer["data"];
    else if (answer.is_object() && answer.contains("models") && answer["models"].is_array()) data = &answer["models"];
    if (!data) return ids;
    for (const json& m : *data) {
        std::string id = StringOr(m, "id");
        if (id.empty()) id = StringOr(m, "name");
        if (!id.empty()) ids.push_back(std::move(id));
    }
    return ids;
}

namespace {
std::optional<int> PositiveInt(const json& object, const char* field) {
    if (!object.is_object() || !object.contains(field) || !object[field].is_number_integer()) return std::nullopt;
    const long long v = object[field].get<long long>();
    if (v <= 0 || v > (1ll << 31) - 1) return std::nullopt;
    return static_cast<int>(v);
}
}  // namespace

std::optional<int> ParsePropsContextLength(const json& props) {
    if (props.is_object() && props.contains("default_generation_settings"))
        if (auto n = PositiveInt(props["default_generation_settings"], "n_ctx")) return n;
    return PositiveInt(props, "n_ctx");
}

std::optional<int> ParseModelContextLength(const json& models, const std::string& model) {
    if (!models.is_object() || !models.contains("data") || !models["data"].is_array()) return std::nullopt;
    const json& data = models["data"];
    const auto length = [](const json& m) -> std::optional<int> {
        for (const char* field : {"max_model_len", "context_length", "context_window"})
            if (auto n = PositiveInt(m, field)) return n;
        if (m.contains("meta")) return PositiveInt(m["meta"], "n_ctx_train");
        return std::nullopt;
    };
    for (const json& m : data)
        if (m.is_object() && StringOr(m, "id") == model) return length(m);
    // A server with one model answers whatever name it is asked for; llama.cpp lists the
    // model file's path as its id unless started with --alias.
    if (data.size() == 1 && data[0].is_object()) return length(data[0]);
    return std::nullopt;
}

std::optional<std::vector<long long>> ParseTokenIds(const json& answer) {
    if (!answer.is_object() || !answer.contains("tokens") || !answer["tokens"].is_array()) return std::nullopt;
    std::vector<long long> ids;
    for (const json& t : answer["tokens"]) {
        if (t.is_number_integer()) ids.push_back(t.get<long long>());
        else if (t.is_object() && t.contains("id") && t["id"].is_number_integer()) ids.push_back(t["id"].get<long long>());
        else return std::nullopt;
    }
    return ids;
}

}  // namespace gpm::llm
