#pragma once
// The client settings the model panel's server fields describe, for the window's own
// short calls (Test connection, the model list, the context length, /tokenize):
// short timeouts and no retries, so that they answer quickly.
#include <string>
#include <vector>

#include "app/app_state.h"
#include "app/models/llm/openai_model.h"
#include "app/models/model_factory.h"

namespace gpm {

inline constexpr double kPanelCallTimeoutS = 10;  // each of those calls: one attempt, no retry

OpenAiConfig PanelServerConfig(const ModelSettings& m);

// What the model panel's Test connection found: one request (llama.cpp: /health, then
// /models for the list once it is ready; others: /models, which is both), each of one
// attempt within kPanelCallTimeoutS, never the runs' timeout x retries. `line` starts
// "ok: " or "error: "; an error says the bound it was asked with.
struct ConnectionTest {
    bool ok = false;
    std::string line;
    std::vector<std::string> models;  // what the server serves, when it said
};
ConnectionTest TestConnection(const ModelSettings& m);

// The model every run started from the window uses: the panel's preset is the server
// kind its requests are shaped for ("custom": ask the server, --server auto), with the
// panel's (scene's) timeout and retries.
ModelSpec PanelModelSpec(const ModelSettings& m);

}  // namespace gpm
