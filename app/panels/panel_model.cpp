// The model panel: a built-in baseline, or an OpenAI-compatible server (preset, URL,
// model picked from the server's /v1/models, endpoint, the API key's variable name,
// concurrency) with a Test connection button. Server calls run on std::async so the
// window never waits on the network.
#include <algorithm>
#include <cstdlib>
#include <future>
#include <string>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "app/models/llm/openai_model.h"
#include "app/models/panel_server_config.h"
#include "app/ui/colours.h"
#include "app/panels/panels.h"
#include "app/ui/symbols.h"
#include "app/models/model_factory.h"
#include "app/workbench.h"
#include "tasks/model/builtin_models.h"
#include "widgets/item_registry.h"
#include "widgets/tooltip.h"

namespace gpm {

namespace {

using ui::kGreen;
using ui::kRed;

bool IsServer(const ModelSettings& m) { return m.name.rfind("openai:", 0) == 0; }


void ServerSettings(Workbench& wb) {
    ModelSettings& m = wb.State().model;
    const char* presets[] = {"llamacpp", "vllm", "ollama", "openai", "custom"};
    const char* titles[] = {"llama.cpp server", "vLLM", "Ollama", "OpenAI", "other OpenAI-compatible"};
    int current = 4;
    for (int i = 0; i < 5; ++i)
        if (m.preset == presets[i]) current = i;
    ImGui::SetNextItemWidth(-90);
    if (ImGui::Combo("server", &current, titles, 5)) {
        m.preset = presets[current];
        if (auto kind = ParseServerKind(m.preset)) m.base_url = PresetBaseUrl(*kind);
    }
    ImGui::SetNextItemWidth(-90);
    ImGui::InputTextWithHint("base URL", "http://127.0.0.1:8080/v1", &m.base_url);
    widgets::RecordItem("model/base_url");
    std::string model = m.name.substr(7);
    ImGui::SetNextItemWidth(-90);
    if (ImGui::InputTextWithHint("model", "name on the server", &model)) m.name = "openai:" + model;
    ServerCheck& check = wb.Panels().server;
    if (!check.models.empty() && ImGui::BeginCombo("##served", "pick a served model")) {
        for (const auto& name : check.models)
            if (ImGui::Selectable(name.c_str(), name == model)) m.name = "openai:" + name;
        ImGui::EndCombo();
    }
    int endpoint = m.endpoint == "chat" ? 1 : 0;
    if (ImGui::RadioButton("completions", &endpoint, 0)) m.endpoint = "completions";
    ImGui::SameLine();
    if (ImGui::RadioButton("chat", &endpoint, 1)) m.endpoint = "chat";
    ImGui::SetNextItemWidth(-90);
    ImGui::InputText("key variable", &m.api_key_env);
    const char* key = std::getenv(m.api_key_env.c_str());
    ImGui::PushTextWrapPos(0);
    if (key && *key) ImGui::TextDisabled("$%s is set (its value is never shown or saved)", m.api_key_env.c_str());
    else ImGui::TextDisabled("$%s is not set: servers that need a key will refuse", m.api_key_env.c_str());
    ImGui::PopTextWrapPos();
    ImGui::SetNextItemWidth(-90);
    if (ImGui::InputInt("concurrency", &m.concurrency)) m.concurrency = std::clamp(m.concurrency, 1, 256);
    ImGui::SetNextItemWidth(-90);
    if (ImGui::InputDouble("timeout s", &m.timeout_s, 0, 0, "%g"))
        m.timeout_s = std::clamp(m.timeout_s, 1.0, kMaxRequestTimeoutS);
    ImGui::SetNextItemWidth(-90);
    if (ImGui::InputInt("retries", &m.retries)) m.retries = std::clamp(m.retries, 0, kMaxRetries);

    const bool busy = check.pending.valid();
    if (busy) ImGui::BeginDisabled();
    // Its own short bound (one attempt of 10 s), not the timeout and retries above.
    if (ImGui::Button("Test connection")) check.pending = std::async(std::launch::async, [m] { return TestConnection(m); });
    widgets::RecordItem("model/test_connection");
    if (busy) ImGui::EndDisabled();
    using namespace std::chrono_literals;
    if (check.pending.valid() && check.pending.wait_for(0s) == std::future_status::ready) {
        ConnectionTest test = check.pending.get();
        check.answer = std::move(test.line);
        check.ok = test.ok;
        if (!test.models.empty()) check.models = std::move(test.models);
    }
    if (busy) {
        ImGui::SameLine();
        ImGui::TextDisabled("asking the server...");
    }
    if (!check.answer.empty()) {
        ImGui::PushTextWrapPos(0);
        ImGui::TextColored(check.ok ? kGreen : kRed, "%s", check.answer.c_str());
        ImGui::PopTextWrapPos();
    }
    ImGui::Checkbox("constrain answers to grids", &m.constrain);
    widgets::RecordItem("model/constrain");
    // What the server can do with a constraint; a client is made only when the
    // server changes, not every frame.
    const std::string support_key = m.preset + "|" + m.base_url;
    if (check.support_key != support_key) {
        check.support_key = support_key;
        check.support = OpenAiModel(PanelServerConfig(m)).ConstraintSupport();
    }
    if (m.constrain) {
        ImGui::PushTextWrapPos(0);
        ImGui::TextDisabled("%s", check.support.c_str());
        ImGui::PopTextWrapPos();
    }
}

// The context length and the room kept for the answer: the token view counts against
// them and the navigator marks the tasks that do not fit.
void ContextBudget(Workbench& wb) {
    ModelSettings& m = wb.State().model;
    ImGui::SetNextItemWidth(-90);
    if (ImGui::InputInt("context", &m.context, 256, 4096)) m.context = std::clamp(m.context, 1, 1 << 24);
    widgets::RecordItem("model/context");
    ImGui::SetNextItemWidth(-90);
    if (ImGui::InputInt("answer room", &m.reserve, 100, 1000)) m.reserve = std::clamp(m.reserve, 0, 1 << 24);
    widgets::RecordItem("model/reserve");
    ServerCheck& check = wb.Panels().server;
    if (IsServer(m)) {
        const bool busy = check.pending_context.valid();
        if (busy) ImGui::BeginDisabled();
        if (ImGui::Button("Ask the server")) {
            const OpenAiConfig config = PanelServerConfig(m);
            check.pending_context = std::async(std::launch::async, [config] { return OpenAiModel(config).ContextLength(); });
        }
        widgets::RecordItem("model/ask_context");
        if (busy) ImGui::EndDisabled();
        using namespace std::chrono_literals;
        if (check.pending_context.valid() && check.pending_context.wait_for(0s) == std::future_status::ready) {
            const ContextLengthResult r = check.pending_context.get();
            check.context_ok = r.ok();
            if (r.ok()) {
                m.context = r.tokens;
                check.context_answer = std::to_string(r.tokens) + " tokens, from " + r.source;
            } else {
                check.context_answer = r.error;
            }
        }
        if (!check.context_answer.empty()) {
            ImGui::SameLine();
            ImGui::PushTextWrapPos(0);
            ImGui::TextColored(check.context_ok ? kGreen : kRed, "%s", check.context_answer.c_str());
            ImGui::PopTextWrapPos();
        }
    }
    ImGui::PushTextWrapPos(0);
    ImGui::TextDisabled("The token view (Tokens in the prompt pane) counts against these, and the navigator marks the tasks whose prompts leave less room.");
    ImGui::PopTextWrapPos();
}

}  // namespace

void DrawModelSettings(Workbench& wb) {
    ModelSettings& m = wb.State().model;
    int kind = IsServer(m) ? 1 : 0;
    // Switching the kind goes back to the model of that kind chosen before; it never
    // picks one for the user (a first switch leaves the choice open).
    if (ImGui::RadioButton("built-in baseline", &kind, 0) && IsServer(m)) {
        std::swap(m.name, m.other_name);
        if (!m.name.starts_with("builtin:")) m.name = kUnchosenBaseline;
        wb.SetStatus(m.name == kUnchosenBaseline ? "model: choose a built-in baseline" : "model: " + m.name + ", chosen before");
    }
    widgets::RecordItem("model/kind/builtin");
    ImGui::SameLine();
    if (ImGui::RadioButton("server", &kind, 1) && !IsServer(m)) {
        std::swap(m.name, m.other_name);
        if (!m.name.starts_with("openai:")) m.name = "openai:";
        if (m.other_name == kUnchosenBaseline) m.other_name.clear();
        if (m.base_url.empty())
            if (auto k = ParseServerKind(m.preset)) m.base_url = PresetBaseUrl(*k);
        wb.SetStatus(m.name == "openai:" ? "model: type or list the server's model" : "model: " + m.name + ", chosen before");
    }
    widgets::RecordItem("model/kind/server");
    if (kind == 0) {
        ImGui::SetNextItemWidth(-1);
        const bool unchosen = m.name == kUnchosenBaseline;
        if (ImGui::BeginCombo("##builtin", unchosen ? "choose a baseline..." : m.name.c_str())) {
            for (const std::string& name : BuiltinModelNames())
                if (ImGui::Selectable(name.c_str(), name == m.name)) m.name = name;
            ImGui::EndCombo();
        }
        widgets::RecordItem("inspector/model");
        ImGui::PushTextWrapPos(0);
        if (unchosen) ImGui::TextColored(kRed, "No baseline chosen yet: choose one above before predicting.");
        ImGui::TextDisabled("A built-in baseline: runs in process and learns only from the prompt. It is not a language model.");
        ImGui::PopTextWrapPos();
    } else {
        ServerSettings(wb);
    }
    ImGui::Separator();
    float temperature = static_cast<float>(m.temperature);
    ImGui::SetNextItemWidth(-90);
    if (ImGui::SliderFloat("temperature", &temperature, 0.0f, 2.0f, "%.2f")) m.temperature = temperature;
    float top_p = static_cast<float>(m.top_p);
    ImGui::SetNextItemWidth(-90);
    if (ImGui::SliderFloat("top p", &top_p, 0.0f, 1.0f, "%.2f")) m.top_p = top_p;
    ImGui::SetNextItemWidth(-90);
    if (ImGui::InputInt("max tokens", &m.max_tokens, 256, 1024)) m.max_tokens = std::max(1, m.max_tokens);
    ImGui::SetNextItemWidth(-90);
    if (ImGui::InputInt("logprobs", &m.logprobs)) m.logprobs = std::clamp(m.logprobs, 0, 20);
    widgets::RecordItem("model/logprobs");
    if (ImGui::IsItemHovered())
        widgets::Tooltip("Top-k log probabilities per answer token. Above 0, the prediction can show\n"
                          "each cell's confidence (where the model reports them; builtin:ngram does).");
    int seed = static_cast<int>(m.seed);
    ImGui::SetNextItemWidth(-90);
    if (ImGui::InputInt("seed", &seed)) m.seed = static_cast<std::uint64_t>(std::max(0, seed));
    ImGui::Separator();
    ContextBudget(wb);
}

}  // namespace gpm
