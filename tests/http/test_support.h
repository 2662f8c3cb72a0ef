#pragma once
// Shared set-up of the HTTP tests: a client configured for loopback servers with
// short backoff, so that retries cost milliseconds.
#include <chrono>
#include <string>

#include "app/models/llm/openai_model.h"

namespace gpm::testing {

// The variable that no test sets: requests carry no key.
inline constexpr const char* kNoKeyVariable = "GPM_HTTP_TEST_NO_KEY";

inline OpenAiConfig FastConfig(const std::string& base_url, ServerKind server = ServerKind::OpenAi) {
    OpenAiConfig config;
    config.server = server;
    config.base_url = base_url;
    config.model = "test-model";
    config.api_key_env = kNoKeyVariable;
    config.concurrency = 4;
    config.request_timeout_s = 5;
    config.total_timeout_s = 10;
    config.max_retries = 3;
    config.backoff_initial_s = 0.01;
    config.backoff_max_s = 0.05;
    return config;
}

inline CompletionRequest SimpleRequest(const std::string& prompt = "1, 2, 3,") {
    CompletionRequest request;
    request.prompt = prompt;
    request.max_tokens = 8;
    return request;
}

}  // namespace gpm::testing
