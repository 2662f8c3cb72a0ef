#pragma once
// What the panels keep between frames, owned by the Workbench (never in function
// statics: they would outlive a window and leak from one UI test into the next).
#include <cstdint>
#include <future>
#include <memory>
#include <string>
#include <vector>

#include "app/models/llm/openai_model.h"
#include "tasks/prompt/merge_check.h"
#include "tasks/prompt/tokenizer.h"
#include "widgets/token_strip.h"

namespace gpm {

// What the last Test connection / model list said.
struct ServerCheck {
    std::future<std::string> pending;
    std::string answer;
    bool ok = false;
    std::future<ModelListResult> pending_models;
    std::vector<std::string> models;
    std::string support_key, support;  // ConstraintSupport() of the server last shown
    std::future<ContextLengthResult> pending_context;
    std::string context_answer;
    bool context_ok = false;
};

// The token view's results, computed once per (prompt, encoding) and kept between
// frames: a frame only draws.
struct TokenView {
    std::string prompt, encoding;  // what the results are for
    bool valid = false;
    std::shared_ptr<const Tokenizer> tokenizer;
    std::string loaded_from;  // the setting it was loaded for (a name or a file)
    std::string error;
    TokenizedText tokens;
    MergeCheck check;
    std::string explanation, suggestion;
    std::uint64_t generation = 0;
    widgets::TokenStripState strip;
    // The server's own tokenisation of the same prompt (llama.cpp, vLLM /tokenize).
    std::future<TokenizeResult> server_pending;
    std::string server_prompt;  // what was sent
    std::string server_answer;
    bool server_agrees = false;
};

struct PanelState {
    ServerCheck server;                 // the model panel's Test connection and lists
    TokenView tokens;                   // the prompt pane's token view
    std::vector<std::string> encodings;  // installed encodings, looked up when the menu opens
    bool encodings_looked = false;
    std::string tokenizer_file;         // typed into the encoding menu
    int random_alphabet_seed = 0;       // the alphabet editor's Random
    std::string alphabet_file;          // the alphabet editor's Load / Save
    int request_selected = 0;           // the request log's open row
};

}  // namespace gpm
