#include "app/scene.h"

#include <algorithm>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "app/models/model_factory.h"
#include "app/store/atomic_file.h"
#include "app/view.h"
#include "tasks/core/error.h"
#include "tasks/core/input_file.h"
#include "tasks/core/json_fields.h"
#include "tasks/core/json_read.h"
#include "tasks/transform/arc_task.h"

namespace gpm {

namespace {
// A scene is settings, not data: the largest in assets/ is a few KB.
constexpr std::size_t kSceneMaxBytes = 1u << 20;
}  // namespace

const std::vector<std::string>& ViewNames() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> n;
        for (const auto& view : CreateViews()) n.push_back(view->Name());
        return n;
    }();
    return names;
}

std::string ViewNameList() {
    std::string list;
    for (const auto& n : ViewNames()) list += (list.empty() ? "" : ", ") + n;
    return list;
}

std::string SceneToJson(const AppState& s) {
    nlohmann::ordered_json j;
    j["gpm_scene"] = kSceneVersion;
    j["view"] = s.view;
    j["window"] = {{"width", s.window_width}, {"height", s.window_height}};
    j["layout"] = {{"navigator_width", s.layout.navigator_width},
                   {"inspector_width", s.layout.inspector_width},
                   {"prompt_height", s.layout.prompt_height}};
    if (!s.layout.show_navigator) j["layout"]["show_navigator"] = false;
    if (!s.layout.show_inspector) j["layout"]["show_inspector"] = false;
    j["data"] = {{"arc_dir", s.data.arc_dir}, {"split", s.data.split}};
    if (!s.data.recent.empty()) j["data"]["recent"] = s.data.recent;
    for (const auto& [name, state] : s.views) j[name] = state;
    // Model settings only: API keys never enter a scene.
    j["model"] = {{"name", s.model.name},
                  {"temperature", s.model.temperature},
                  {"top_p", s.model.top_p},
                  {"logprobs", s.model.logprobs},
                  {"constrain", s.model.constrain},
                  {"max_tokens", s.model.max_tokens},
                  {"seed", s.model.seed},
                  {"preset", s.model.preset},
                  {"base_url", s.model.base_url},
                  {"endpoint", s.model.endpoint},
                  {"api_key_env", s.model.api_key_env},
                  {"concurrency", s.model.concurrency},
                  {"timeout_s", s.model.timeout_s},
                  {"retries", s.model.retries},
                  {"context", s.model.context},
                  {"reserve", s.model.reserve}};
    if (!s.model.other_name.empty()) j["model"]["other_name"] = s.model.other_name;
    return j.dump(2) + "\n";
}

namespace {

// Version 1 kept the context length and the answer's room in arc.tokens; they are
// the model's now.
void MigrateFromVersion1(nlohmann::json& j) {
    if (!j.contains("arc") || !j["arc"].is_object() || !j["arc"].contains("tokens") || !j["arc"]["tokens"].is_object())
        return;
    nlohmann::json& tokens = j["arc"]["tokens"];
    if (!j.contains("model")) j["model"] = nlohmann::json::object();
    if (!j["model"].is_object()) return;  // refused with its field named below
    for (const char* key : {"context", "reserve"}) {
        if (!tokens.contains(key)) continue;
        if (!j["model"].contains(key)) j["model"][key] = tokens[key];
        tokens.erase(key);
    }
}

// Each view reads its own section, here on a fresh view so that a bad scene is
// refused when it is read, with the file named; the workbench reads it again
// against the data it has loaded.
void CheckViewSections(const AppState& s, const std::string& label) {
    for (const auto& view : CreateViews()) {
        auto it = s.views.find(view->Name());
        if (it == s.views.end()) continue;
        JsonFields fields(it->second, label + ": " + view->Name());
        view->LoadState(fields);
        fields.RejectUnknown();
    }
}

}  // namespace

AppState SceneFromJson(const std::string& text, const std::string& label) {
    nlohmann::json j = ReadJson(text, label, {.max_bytes = kSceneMaxBytes, .what = "a scene"});
    JsonFields root(j, label);
    if (!root.Has("gpm_scene"))
        throw InputError(label + ": not a GPM scene (no \"gpm_scene\" version field)");
    const long long version = root.Integer("gpm_scene", 0, 0, 1000000);
    if (version < 1 || version > kSceneVersion)
        throw InputError(label + ": scene version " + std::to_string(version) +
                         " is not supported (this gpm reads versions 1 to " + std::to_string(kSceneVersion) + ")");
    if (version == 1) {
        MigrateFromVersion1(j);
        root = JsonFields(j, label);
        root.Integer("gpm_scene", 0, 0, 1000000);
    }

    AppState s;
    s.view = root.String("view", s.view);
    if (std::find(ViewNames().begin(), ViewNames().end(), s.view) == ViewNames().end())
        throw InputError(root.Path("view") + ": unknown view \"" + s.view + "\" (views: " + ViewNameList() + ")");

    JsonFields window = root.Object("window");
    s.window_width = static_cast<int>(window.Integer("width", s.window_width, 64, 8192));
    s.window_height = static_cast<int>(window.Integer("height", s.window_height, 64, 8192));
    window.RejectUnknown();

    JsonFields layout = root.Object("layout");
    s.layout.navigator_width = static_cast<float>(layout.Number("navigator_width", s.layout.navigator_width, 80, 4000));
    s.layout.inspector_width = static_cast<float>(layout.Number("inspector_width", s.layout.inspector_width, 80, 4000));
    s.layout.show_navigator = layout.Boolean("show_navigator", true);
    s.layout.show_inspector = layout.Boolean("show_inspector", true);
    s.layout.prompt_height = static_cast<float>(layout.Number("prompt_height", s.layout.prompt_height, 60, 4000));
    layout.RejectUnknown();

    JsonFields data = root.Object("data");
    s.data.arc_dir = data.String("arc_dir", "");
    s.data.split = data.String("split", s.data.split);
    if (!ParseArcSplit(s.data.split))
        throw InputError(data.Path("split") + ": expected training, evaluation or all, got \"" + s.data.split + "\"");
    s.data.recent = data.StringArray("recent");
    data.RejectUnknown();

    JsonFields model = root.Object("model");
    s.model.name = model.String("name", s.model.name);
    s.model.other_name = model.String("other_name", "");
    s.model.temperature = model.Number("temperature", s.model.temperature, 0.0, 2.0);
    s.model.top_p = model.Number("top_p", s.model.top_p, 0.0, 1.0);
    s.model.logprobs = static_cast<int>(model.Integer("logprobs", s.model.logprobs, 0, 20));
    s.model.constrain = model.Boolean("constrain", s.model.constrain);
    s.model.max_tokens = static_cast<int>(model.Integer("max_tokens", s.model.max_tokens, 1, 1 << 20));
    s.model.seed = static_cast<std::uint64_t>(model.Integer("seed", 0, 0, (1ll << 53)));
    s.model.preset = model.String("preset", s.model.preset);
    if (s.model.preset == "auto") s.model.preset = "custom";  // the CLI's word for "ask the server"
    if (s.model.preset != "openai" && s.model.preset != "vllm" && s.model.preset != "llamacpp" &&
        s.model.preset != "ollama" && s.model.preset != "custom")
        throw InputError(model.Path("preset") + ": expected openai, vllm, llamacpp, ollama, custom or auto, got \"" +
                         s.model.preset + "\"");
    s.model.base_url = model.String("base_url", "");
    s.model.endpoint = model.String("endpoint", s.model.endpoint);
    if (s.model.endpoint != "completions" && s.model.endpoint != "chat")
        throw InputError(model.Path("endpoint") + ": expected completions or chat, got \"" + s.model.endpoint + "\"");
    s.model.api_key_env = model.String("api_key_env", s.model.api_key_env);
    s.model.concurrency = static_cast<int>(model.Integer("concurrency", s.model.concurrency, 1, 256));
    s.model.timeout_s = model.Number("timeout_s", s.model.timeout_s, 0.001, kMaxRequestTimeoutS);
    s.model.retries = static_cast<int>(model.Integer("retries", s.model.retries, 0, kMaxRetries));
    s.model.context = static_cast<int>(model.Integer("context", s.model.context, 1, 1 << 24));
    s.model.reserve = static_cast<int>(model.Integer("reserve", s.model.reserve, 0, 1 << 24));
    model.RejectUnknown();

    for (const std::string& name : ViewNames()) {
        if (const nlohmann::json* v = root.Get(name)) {
            if (!v->is_object()) throw InputError(root.Path(name) + ": expected an object, got " + JsonTypeName(*v));
            s.views[name] = *v;
        }
    }
    root.RejectUnknown();
    CheckViewSections(s, label);
    s.origin = label;
    return s;
}

AppState LoadSceneFile(const std::string& path) {
    const std::string& label = path;
    return SceneFromJson(ReadInputFile(path, kSceneMaxBytes, "a scene"), label);
}

void SaveSceneFile(const std::string& path, const AppState& state) { WriteFileAtomically(path, SceneToJson(state)); }

}  // namespace gpm
