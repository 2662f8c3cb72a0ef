#pragma once
// The application's state: what a session saves and what a scene describes. Plain
// data; the Workbench (app/workbench.h) owns one. Each view's part is its own JSON
// (View::SaveState), kept here by view name.
#include <cstdint>
#include <string>
#include <vector>

#include <map>

#include <nlohmann/json.hpp>

namespace gpm {

// Version 2 moved the context length and the answer's room from arc.tokens to
// model (scenes of version 1 are migrated when read: app/scene.cpp).
inline constexpr int kSceneVersion = 2;

struct LayoutState {
    float navigator_width = 250.0f;
    float inspector_width = 330.0f;
    float prompt_height = 230.0f;
    bool show_navigator = true;  // the View menu hides either side panel
    bool show_inspector = true;
};

// The model name while the panel is on baselines and none was chosen yet.
inline constexpr const char* kUnchosenBaseline = "builtin:";

struct ModelSettings {
    std::string name = "builtin:identity";  // builtin:NAME or openai:MODEL
    // The model of the other kind chosen before ("" = none): switching the panel
    // between baseline and server goes back to it instead of choosing for the user.
    std::string other_name;
    double temperature = 0.0;
    double top_p = 1.0;
    int max_tokens = 4096;
    std::uint64_t seed = 0;
    int logprobs = 0;        // top-k per token to ask for; > 0 enables the confidence overlay
    bool constrain = false;  // ARC answers restricted to well-formed grids (servers that can)
    // For openai: models. The API key is read from the variable named here at request
    // time; the key itself never enters a scene, a session or the store.
    std::string preset = "llamacpp";  // openai | vllm | llamacpp | ollama | custom
    std::string base_url;
    std::string endpoint = "completions";  // completions | chat
    std::string api_key_env = "OPENAI_API_KEY";
    int concurrency = 8;
    // One request attempt's timeout and the attempts after the first, for transient
    // failures only (ModelSpec's defaults; --timeout and --retries in the CLI).
    double timeout_s = 60;
    int retries = 2;
    // The model's context length and the tokens kept for its answer: prompt token
    // counts are shown against them (the ARC navigator marks prompts that do not fit).
    int context = 4097;
    int reserve = 1000;
};

struct DataSettings {
    std::string arc_dir;         // "" = --arc-dir, $GPM_ARC_DIR, or the demo tasks
    std::string split = "all";   // training | evaluation | all
    std::vector<std::string> recent;  // task folders opened from the window, newest first
};

struct AppState {
    std::string view = "arc";  // the active view; short words, as `gpm snapshot --view`
    int window_width = 1280;
    int window_height = 800;
    LayoutState layout;
    DataSettings data;
    ModelSettings model;
    // The state of every view (app/view.h), by view name, as its scene JSON.
    // Checked by the view itself when the scene is read and when the workbench opens it.
    std::map<std::string, nlohmann::json> views;
    // Where the state came from, for messages ("scene" or the file's path); not saved.
    std::string origin = "scene";
};

// The views that exist (every registered View); `gpm snapshot --view` and scenes
// accept these names.
const std::vector<std::string>& ViewNames();
std::string ViewNameList();  // "arc, pcfg, ..."

}  // namespace gpm
