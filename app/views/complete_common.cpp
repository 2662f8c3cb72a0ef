// Shared pieces of the sequence-completion views (see complete_common.h).
//
// Index: [styles] | [scene fields] | [inspector] | [trial table] | [prompt pane] |
// [runner]
#include "app/views/complete_common.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "app/models/model_factory.h"
#include "app/view_host.h"
#include "app/ui/colours.h"
#include "app/ui/fields.h"
#include "app/ui/header.h"
#include "app/ui/text.h"
#include "tasks/core/error.h"
#include "tasks/model/builtin_identity.h"
#include "tasks/model/builtin_models.h"
#include "widgets/item_registry.h"
#include "widgets/tooltip.h"

namespace gpm::complete_ui {

// ---- [styles] ----------------------------------------------------------------------

widgets::PlotStyle ContextStyle() { return {kContextColour, 2.0f, widgets::PlotLineStyle::Solid, 3.0f}; }
widgets::PlotStyle TruthStyle() { return {kTruthColour, 2.0f, widgets::PlotLineStyle::Dashed, 3.0f}; }
widgets::PlotStyle TrialStyle() { return {kTrialColour, 1.2f, widgets::PlotLineStyle::Solid, 2.0f}; }
widgets::PlotStyle MedianStyle() { return {kMedianColour, 2.6f, widgets::PlotLineStyle::Solid, 3.0f}; }

// ---- [scene fields] ------------------------------------------------------------------

void ReadRunFields(JsonFields& f, std::string& model, CompletionSettings& s, int dims) {
    model = f.String("model", model);
    if (model.empty()) throw InputError(f.Path("model") + ": expected a model name such as builtin:sinefit");
    s.trials = static_cast<int>(f.Integer("trials", s.trials, 1, 1000));
    s.temperature = f.Number("temperature", s.temperature, 0.0, 2.0);
    s.seed = static_cast<std::uint64_t>(f.Integer("seed", static_cast<long long>(s.seed), 0, 1ll << 53));
    s.dtw.band = static_cast<int>(f.Integer("band", s.dtw.band, -1, 1000000));
    s.max_tokens = static_cast<int>(f.Integer("max_tokens", s.max_tokens, 0, 1 << 20));
    const std::string fill = f.String("fill", FillPolicyName(s.fill));
    const auto policy = ParseFillPolicy(fill);
    if (!policy) throw InputError(f.Path("fill") + ": expected repeat, nan or cut, got \"" + fill + "\"");
    s.fill = *policy;
    JsonFields format = f.Object("format");
    s.format.step_separator = format.String("step_separator", s.format.step_separator);
    s.format.dim_separator = format.String("dim_separator", s.format.dim_separator);
    s.format.spaced_digits = format.Boolean("spaced_digits", s.format.spaced_digits);
    format.RejectUnknown();
    ValidateSeriesFormat(s.format, dims, f.Path("format"));
}

void WriteRunFields(nlohmann::json& out, const std::string& model, const CompletionSettings& s) {
    out["model"] = model;
    out["trials"] = s.trials;
    out["temperature"] = s.temperature;
    out["seed"] = s.seed;
    out["band"] = s.dtw.band;
    out["max_tokens"] = s.max_tokens;
    out["fill"] = FillPolicyName(s.fill);
    out["format"] = {{"step_separator", s.format.step_separator},
                     {"dim_separator", s.format.dim_separator},
                     {"spaced_digits", s.format.spaced_digits}};
}

std::string FieldsWhere(const JsonFields& f) {
    std::string where = f.Path("");
    while (!where.empty() && (where.back() == '.' || where.back() == ' ' || where.back() == ':')) where.pop_back();
    return where;
}

// ---- [inspector] ----------------------------------------------------------------------

namespace {

std::string Escaped(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (c == '\n') out += "\\n";
        else if (c == '\t') out += "\\t";
        else out += c;
    }
    return out;
}

std::string Unescaped(const std::string& s) {
    std::string out;
    for (size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '\\' && i + 1 < s.size() && (s[i + 1] == 'n' || s[i + 1] == 't')) {
            out += s[i + 1] == 'n' ? '\n' : '\t';
            ++i;
        } else {
            out += s[i];
        }
    }
    return out;
}

}  // namespace

bool TrialSettings(CompletionSettings& s) {
    bool changed = ui::IntField("trials", s.trials, 1, 1000);
    float temperature = static_cast<float>(s.temperature);
    ui::FieldLabel("temperature");
    if (ImGui::SliderFloat("##temperature", &temperature, 0.0f, 2.0f, "%.2f")) {
        s.temperature = temperature;
        changed = true;
    }
    int seed = static_cast<int>(std::min<std::uint64_t>(s.seed, 2147483647u));
    if (ui::IntField("seed", seed, 0, 2147483647)) {
        s.seed = static_cast<std::uint64_t>(seed);
        changed = true;
    }
    changed |= ui::IntField("DTW band", s.dtw.band, -1, 1000000);
    if (ImGui::IsItemHovered()) widgets::Tooltip("Sakoe-Chiba half-width in steps; -1 = no band");
    return changed;
}

bool FormatSettings(FormatEdit& edit, CompletionSettings& s, int dims) {
    if (!edit.loaded) {
        edit.step_separator = Escaped(s.format.step_separator);
        edit.dim_separator = Escaped(s.format.dim_separator);
        edit.loaded = true;
    }
    bool typed = false;
    ui::FieldLabel("between steps");
    typed |= ImGui::InputText("##step_sep", &edit.step_separator);
    if (dims > 1) {
        ui::FieldLabel("between values");
        typed |= ImGui::InputText("##dim_sep", &edit.dim_separator);
    }
    bool changed = false;
    bool spaced = s.format.spaced_digits;
    ImGui::SetCursorPosX(ui::LabelColumn());
    if (ImGui::Checkbox("spaced digits", &spaced)) typed = true;
    if (ImGui::IsItemHovered())
        widgets::Tooltip("LLMTime style: write 123 as \"1 2 3\" so that every digit is its own token");
    if (typed) {
        SeriesFormat f;
        f.step_separator = Unescaped(edit.step_separator);
        f.dim_separator = dims > 1 ? Unescaped(edit.dim_separator) : s.format.dim_separator;
        f.spaced_digits = spaced;
        try {
            ValidateSeriesFormat(f, dims, "format");
            edit.error.clear();
            changed = !(f == s.format);
            s.format = f;
        } catch (const InputError& e) {
            edit.error = e.what();
        }
    }
    if (!edit.error.empty()) {
        ImGui::PushTextWrapPos(0);
        ImGui::TextColored(kRed, "%s; the previous format is kept", edit.error.c_str());
        ImGui::PopTextWrapPos();
    }
    // What the prompt looks like: separators made visible.
    Series sample(dims);
    for (int step = 0; step < 2; ++step)
        for (int d = 0; d < dims; ++d) sample.values.push_back(step == 0 ? 150 - 19 * d : 48 + 7 * d);
    std::string preview = EncodeSeriesPrompt(sample, s.format);
    if (preview.size() > 60) preview = preview.substr(0, 57) + "...";
    ui::FieldLabel("looks like");
    ImGui::TextDisabled("%s", ("\"" + Escaped(preview) + "\"").c_str());
    ui::FieldLabel("bad steps");
    const char* names[] = {"repeat the last value", "leave a gap (NaN)", "cut the prediction"};
    int fill = static_cast<int>(s.fill);
    if (ImGui::Combo("##fill", &fill, names, 3)) {
        s.fill = static_cast<FillPolicy>(fill);
        changed = true;
    }
    return changed;
}

// ---- [canvas] -----------------------------------------------------------------------------

// ---- [trial table] ----------------------------------------------------------------------

namespace {

void Cell(double v, const char* format = "%.1f") {
    if (std::isfinite(v)) ImGui::Text(format, v);
    else ImGui::TextDisabled("-");
}

}  // namespace

std::string SummaryLine(const TrialSummary& s) {
    if (s.trials == 0) return "not run";
    char buffer[256];
    if (s.dtw.count == 0) {
        std::snprintf(buffer, sizeof buffer, "no trial could be scored (%d of %d failed)", s.model_errors, s.trials);
        return buffer;
    }
    std::snprintf(buffer, sizeof buffer, "median DTW %.1f (mean %.1f \u00B1 %.1f over %d trial%s), %.1f%% invalid",
                  s.dtw.median, s.dtw.mean, s.dtw.sd, s.dtw.count, s.dtw.count == 1 ? "" : "s", 100.0 * s.invalid_fraction);
    return buffer;
}

void TrialTable(const char* id, const std::vector<TrialResult>& trials, const std::string& model, int& selected,
                float height) {
    const bool in_process = IsBuiltinModelName(model);
    const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_ScrollY |
                                  ImGuiTableFlags_SizingStretchProp;
    // A narrow table keeps the columns that matter: trial, DTW, MAE, invalid.
    const bool wide = ImGui::GetContentRegionAvail().x >= 440.0f;
    if (!ImGui::BeginTable(id, wide ? 7 : 4, flags, ImVec2(0, height))) return;
    ImGui::TableSetupScrollFreeze(0, 2);  // the header and the median row stay in view
    ImGui::TableSetupColumn("trial");
    ImGui::TableSetupColumn("DTW");
    ImGui::TableSetupColumn("MAE");
    if (wide) ImGui::TableSetupColumn("MSE");
    ImGui::TableSetupColumn("invalid");
    if (wide) {
        ImGui::TableSetupColumn("finish");
        ImGui::TableSetupColumn("ms");
    }
    ImGui::TableHeadersRow();
    if (!trials.empty()) {
        const TrialSummary s = Summarise(trials);
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextColored(ui::kBlue, "median");
        ImGui::TableNextColumn();
        Cell(s.dtw.median);
        ImGui::TableNextColumn();
        Cell(s.mae.median, "%.2f");
        if (wide) {
            ImGui::TableNextColumn();
            Cell(s.mse.median, "%.1f");
        }
        ImGui::TableNextColumn();
        ImGui::Text("%.0f%%", 100.0 * s.invalid_fraction);
        if (wide) {
            ImGui::TableNextColumn();
            if (s.model_errors) ImGui::TextColored(kRed, "%d failed", s.model_errors);
            ImGui::TableNextColumn();
        }
    }
    for (size_t i = 0; i < trials.size(); ++i) {
        const TrialResult& t = trials[i];
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        char label[32];
        std::snprintf(label, sizeof label, "#%d##%s", t.trial + 1, id);
        if (ImGui::Selectable(label, selected == static_cast<int>(i), ImGuiSelectableFlags_SpanAllColumns))
            selected = selected == static_cast<int>(i) ? -1 : static_cast<int>(i);
        ImGui::TableNextColumn();
        Cell(t.dtw);
        ImGui::TableNextColumn();
        Cell(t.mae, "%.2f");
        if (wide) {
            ImGui::TableNextColumn();
            Cell(t.mse, "%.1f");
        }
        ImGui::TableNextColumn();
        const double invalid = 100.0 * t.decoded.InvalidFraction();
        if (invalid > 0) ImGui::TextColored(kAmber, "%.0f%%", invalid);
        else ImGui::TextDisabled("0%%");
        if (wide) {
            ImGui::TableNextColumn();
            if (!t.completion.error.empty()) ImGui::TextColored(kRed, "error");
            else ImGui::TextUnformatted(t.completion.finish_reason.c_str());
            ImGui::TableNextColumn();
            if (in_process) {
                ImGui::TextDisabled("-");
                if (ImGui::IsItemHovered()) widgets::Tooltip("an in-process baseline: no request was timed");
            } else {
                ImGui::Text("%.1f", t.completion.latency_ms);
            }
        }
    }
    ImGui::EndTable();
}

// ---- [prompt pane] ----------------------------------------------------------------------

namespace {

constexpr size_t kShownPrompt = 20000;  // characters of a prompt the pane draws
constexpr size_t kShownCompletion = 4000;

}  // namespace

void PromptPane(ViewHost& host, const std::string& id, const std::string& prompt, const std::vector<TrialResult>& trials,
                const std::string& model, int& selected, int prompt_tokens) {
    const float width = ImGui::GetContentRegionAvail().x;
    const float height = ImGui::GetContentRegionAvail().y;
    ImGui::PushID(id.c_str());
    ImGui::BeginChild("##prompt", ImVec2(width * 0.5f, height), false);
    ImGui::TextDisabled("PROMPT");
    ImGui::SameLine();
    ui::CopyButton(host, prompt, "the prompt");
    widgets::RecordItem(id + "/copy");
    ImGui::SameLine();
    ImGui::TextDisabled("%zu chars, ~%d tokens", prompt.size(),
                        prompt_tokens >= 0 ? prompt_tokens : ApproximateTokenCount(prompt));
    ImGui::BeginChild("##prompt_text", ImVec2(0, 0), true);
    const size_t shown = std::min(prompt.size(), kShownPrompt);
    ui::MonoText(host, std::string_view(prompt).substr(0, shown));
    if (shown < prompt.size())
        ImGui::TextColored(kAmber, "... showing the first %zu of %zu characters; Copy takes the whole prompt", shown,
                           prompt.size());
    ImGui::EndChild();
    ImGui::EndChild();

    ImGui::SameLine();
    ImGui::BeginChild("##completions", ImVec2(0, height), false);
    ImGui::TextDisabled("COMPLETIONS");
    ImGui::SameLine();
    if (trials.empty()) {
        ImGui::TextDisabled("not run yet (F5 or Run)");
        ImGui::EndChild();
        ImGui::PopID();
        return;
    }
    ImGui::TextDisabled("%zu from %s", trials.size(), model.c_str());
    ImGui::BeginChild("##completion_text", ImVec2(0, 0), true);
    for (size_t i = 0; i < trials.size(); ++i) {
        const TrialResult& t = trials[i];
        if (selected >= 0 && selected != static_cast<int>(i)) continue;
        ImGui::PushID(static_cast<int>(i));
        char header[160];
        std::snprintf(header, sizeof header, "#%d  DTW %.1f  %.1f%% invalid  %s", t.trial + 1, t.dtw,
                      100.0 * t.decoded.InvalidFraction(), t.completion.finish_reason.c_str());
        if (ImGui::Selectable(header, selected == static_cast<int>(i))) selected = selected == static_cast<int>(i) ? -1 : static_cast<int>(i);
        if (!t.completion.error.empty()) {
            ImGui::PushTextWrapPos(0);
            ImGui::TextColored(kRed, "model error: %s", t.completion.error.c_str());
            ImGui::PopTextWrapPos();
        } else {
            const std::string& text = t.completion.text;
            const size_t n = std::min(text.size(), kShownCompletion);
            if (text.empty()) ImGui::TextDisabled("(empty)");
            else ui::MonoText(host, std::string_view(text).substr(0, n));
            if (n < text.size()) ImGui::TextDisabled("... %zu more characters", text.size() - n);
        }
        ImGui::PushTextWrapPos(0);
        const double invalid = t.decoded.InvalidFraction();
        ImGui::TextColored(invalid > 0 ? kAmber : ImGui::GetStyle().Colors[ImGuiCol_TextDisabled], "%s",
                           t.decoded.Summary().c_str());
        for (const std::string& problem : t.decoded.problems) ImGui::TextColored(kAmber, "  %s", problem.c_str());
        ImGui::PopTextWrapPos();
        ImGui::Separator();
        ImGui::PopID();
    }
    ImGui::EndChild();
    ImGui::EndChild();
    ImGui::PopID();
}

// ---- [runner] ---------------------------------------------------------------------------

std::string SettingsDifference(const CompletionSettings& made, const CompletionSettings& now) {
    std::vector<std::string> parts;
    auto differs = [&](bool changed, const std::string& name, const std::string& then, const std::string& today) {
        if (changed) parts.push_back(name + " " + then + " (now " + today + ")");
    };
    auto number = [](double v) {
        char text[32];
        std::snprintf(text, sizeof text, "%g", v);
        return std::string(text);
    };
    differs(made.trials != now.trials, "trials", std::to_string(made.trials), std::to_string(now.trials));
    differs(made.temperature != now.temperature, "temperature", number(made.temperature), number(now.temperature));
    differs(made.seed != now.seed, "seed", std::to_string(made.seed), std::to_string(now.seed));
    differs(made.fill != now.fill, "fill", FillPolicyName(made.fill), FillPolicyName(now.fill));
    auto band = [](int b) { return b < 0 ? std::string("none") : std::to_string(b); };
    differs(made.dtw.band != now.dtw.band, "DTW band", band(made.dtw.band), band(now.dtw.band));
    differs(made.max_tokens != now.max_tokens, "max tokens", std::to_string(made.max_tokens), std::to_string(now.max_tokens));
    // The format is in the prompt: a change of it drops the trials instead.
    if (parts.empty()) return "";
    std::string text = "ran with ";
    for (size_t i = 0; i < parts.size(); ++i) text += (i ? ", " : "") + parts[i];
    return text;
}

std::unique_ptr<Model> MakeModel(ViewHost& host, const std::string& name, std::string* error) {
    // The server settings of the model panel (base URL, endpoint, key variable) with
    // this view's model name.
    ModelSpec spec = host.CurrentModelSpec();
    spec.name = name;
    return CreateModel(spec, error);
}

std::string TrialRunner::Start(ViewHost& host, const std::string& model_name, const SeriesTask& task,
                               const CompletionSettings& settings) {
    if (m_job.Running()) return "a run is in progress (or the previous one is still stopping): cancel it first";
    std::string error;
    std::shared_ptr<Model> model = MakeModel(host, model_name, &error);
    if (!model) return error;
    Model* raw = model.get();
    return m_job.Start({.name = "Asking " + model->Name(), .total = settings.trials, .model = model, .quick = true},
                       [raw, task, settings](Job<TrialResult>::Context& job) {
                           for (int i = 0; i < settings.trials && !job.Cancelled(); ++i) {
                               job.Emit(RunTrial(task, *raw, settings, i));
                               job.AddProgress();
                           }
                       });
}

bool TrialRunner::Poll(std::vector<TrialResult>& trials, std::string& failure) {
    Job<TrialResult>::Update update = m_job.Poll();
    if (!update.failure.empty()) failure = update.failure;
    if (update.results.empty()) return !update.failure.empty();
    for (TrialResult& t : update.results) trials.push_back(std::move(t));
    return true;
}

std::string TrialText(const std::vector<TrialResult>& trials) {
    std::string text;
    for (const TrialResult& t : trials) {
        text += t.completion.text.substr(0, kShownCompletion);
        text += t.completion.error;
        for (const auto& p : t.decoded.problems) text += p;
        if (text.size() > 64 * 1024) break;
    }
    return text;
}

}  // namespace gpm::complete_ui
