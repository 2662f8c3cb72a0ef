#include "app/models/model_factory.h"

#include "app/models/llm/openai_model.h"
#include "tasks/model/builtin_models.h"

namespace gpm {

std::vector<std::string> KnownModelNames() { return BuiltinModelNames(); }

const char* ServerKindChoices() { return "openai, vllm, llamacpp, ollama or auto"; }

bool IsServerKindChoice(const std::string& name) {
    return name == "auto" || name == "openai" || name == "vllm" || name == "llamacpp" || name == "ollama";
}

namespace {

constexpr std::string_view kOpenAiPrefix = "openai:";

std::unique_ptr<Model> CreateOpenAiModel(const ModelSpec& spec, std::string* error) {
    const auto fail = [&](std::string why) -> std::unique_ptr<Model> {
        if (error) *error = std::move(why);
        return nullptr;
    };
    const std::string model = spec.name.substr(kOpenAiPrefix.size());
    if (model.empty()) return fail("openai:MODEL needs a model name after \"openai:\", e.g. openai:gpt-4o-mini");
    if (spec.base_url.empty())
        return fail("openai:" + model + " needs --base-url URL (e.g. http://127.0.0.1:8080/v1 for llama.cpp, "
                    "http://127.0.0.1:8000/v1 for vLLM, http://127.0.0.1:11434/v1 for Ollama, https://api.openai.com/v1)");
    if (!spec.base_url.starts_with("http://") && !spec.base_url.starts_with("https://"))
        return fail("openai:" + model + ": --base-url must start with http:// or https://, got \"" + spec.base_url + "\"");
    OpenAiConfig config;
    if (spec.endpoint == "completions") config.endpoint = EndpointKind::Completions;
    else if (spec.endpoint == "chat") config.endpoint = EndpointKind::Chat;
    else return fail("openai:" + model + ": endpoint must be \"completions\" or \"chat\", got \"" + spec.endpoint + "\"");
    if (spec.concurrency < 1) return fail("openai:" + model + ": concurrency must be at least 1");
    if (!(spec.request_timeout_s > 0) || spec.request_timeout_s > kMaxRequestTimeoutS)
        return fail("openai:" + model + ": the request timeout must be above 0 and at most 3600 s");
    if (spec.retries < 0 || spec.retries > kMaxRetries)
        return fail("openai:" + model + ": retries must be 0.." + std::to_string(kMaxRetries));
    if (!IsServerKindChoice(spec.server))
        return fail("openai:" + model + ": server must be " + ServerKindChoices() + ", got \"" + spec.server + "\"");
    config.model = model;
    config.base_url = spec.base_url;
    config.probe_server = spec.server == "auto";
    config.server = ParseServerKind(spec.server).value_or(ServerKind::OpenAi);
    config.api_key_env = spec.api_key_env;
    config.concurrency = spec.concurrency;
    config.requests_per_minute = spec.requests_per_minute > 0 ? spec.requests_per_minute : 0;
    config.request_timeout_s = spec.request_timeout_s;
    config.max_retries = spec.retries;
    // Every attempt may take the whole timeout; the waits between them are capped by it
    // too: at most timeout x (1 + 2 x retries) an item.
    config.backoff_max_s = std::min(config.backoff_max_s, spec.request_timeout_s);
    config.total_timeout_s = spec.request_timeout_s * (spec.retries + 1) +
                             std::min(config.backoff_max_s * spec.retries, 60.0 + spec.request_timeout_s);
    return std::make_unique<OpenAiModel>(std::move(config));
}

}  // namespace

std::unique_ptr<Model> CreateModel(const ModelSpec& spec, std::string* error) {
    if (spec.name.starts_with(kOpenAiPrefix)) return CreateOpenAiModel(spec, error);
    if (auto model = CreateBuiltinModel(spec.name)) return model;
    std::string names;
    for (const auto& n : KnownModelNames()) names += (names.empty() ? "" : ", ") + n;
    if (error)
        *error = spec.name == "builtin:" ? "no built-in baseline chosen: choose one in the model panel (" + names + ")"
                                         : "unknown model \"" + spec.name + "\" (built-ins: " + names + ")";
    return nullptr;
}

}  // namespace gpm
