#pragma once
// What the shell's panels keep between frames, owned by the Workbench (never in
// function statics: they would outlive a window and leak from one UI test into the
// next). Each view keeps its own panels' state.
#include <future>
#include <string>
#include <vector>

#include "app/models/llm/openai_model.h"
#include "app/models/panel_server_config.h"

namespace gpm {

// What the last Test connection / model list said.
struct ServerCheck {
    std::future<ConnectionTest> pending;  // TestConnection: one bounded request, not the runs' retries
    std::string answer;
    bool ok = false;
    std::vector<std::string> models;
    std::string support_key, support;  // ConstraintSupport() of the server last shown
    std::future<ContextLengthResult> pending_context;
    std::string context_answer;
    bool context_ok = false;
};

struct PanelState {
    ServerCheck server;        // the model panel's Test connection and lists
    int request_selected = 0;  // the request log's open row
};

}  // namespace gpm
