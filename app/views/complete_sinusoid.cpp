// The "sinusoid" view (see complete_sinusoid.h).
#include "app/views/complete_sinusoid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <imgui.h>

#include "app/view_host.h"
#include "app/ui/colours.h"
#include "app/sweep/sinusoid_run.h"
#include "tasks/core/error.h"
#include "tasks/model/builtin_identity.h"
#include "widgets/item_registry.h"

namespace gpm {

using namespace complete_ui;
using namespace ui;

SinusoidView::SinusoidView() { Refresh(); }

void SinusoidView::Refresh() {
    if (m_generated && m_params == m_generated_for && m_settings.format == m_prompt_format) return;
    m_error.clear();
    try {
        m_series = GenerateSinusoid(m_params);
        m_task = MakeSinusoidTask(m_params, m_series);
        m_prompt = EncodeSeriesPrompt(m_task.context, m_settings.format);
        m_prompt_tokens = ApproximateTokenCount(m_prompt);
    } catch (const InputError& e) {
        m_error = e.what();
        m_series = SinusoidSeries{};
        m_task = SeriesTask{};
        m_prompt.clear();
        m_prompt_tokens = 0;
    }
    m_generated_for = m_params;
    m_prompt_format = m_settings.format;
    m_generated = true;
    // Trials of another function or prompt would be scored against the wrong truth.
    DiscardTrials();
    if (!m_stored_pending) m_stored_run.clear();
    m_plot.auto_fit = true;
    RebuildPlotData();
}

void SinusoidView::RebuildPlotData() {
    m_truth_line.clear();
    m_median_line.clear();
    m_trial_lines.clear();
    if (m_series.context_steps == 0) return;
    const double last = m_series.levels.values[static_cast<size_t>(m_series.context_steps - 1)];
    auto line_of = [&](const Series& s) {
        std::vector<double> line = {last};
        line.insert(line.end(), s.values.begin(), s.values.end());
        return line;
    };
    m_truth_line = line_of(m_task.truth);
    for (const TrialResult& t : m_trials)
        if (t.completion.error.empty()) m_trial_lines.push_back(line_of(t.decoded.values));
        else m_trial_lines.emplace_back();
    if (!m_trials.empty()) m_median_line = line_of(MedianPrediction(m_trials, 1, m_task.truth.Steps()));
}

// ---- navigator --------------------------------------------------------------------------

void SinusoidView::DrawNavigator(ViewHost&) {
    ImGui::TextDisabled("FUNCTION FAMILIES");
    for (SinusoidFamily f : kSinusoidFamilies) {
        if (ImGui::Selectable(SinusoidFamilyFormula(f), m_params.family == f)) m_params.family = f;
        widgets::RecordItem(std::string("sinusoid/family/") + SinusoidFamilyName(f));
    }
    ImGui::Spacing();
    ImGui::TextDisabled("CONTEXT (the paper: 3 and 5 periods)");
    for (double periods : {3.0, 5.0}) {
        char label[32];
        std::snprintf(label, sizeof label, "%g periods", periods);
        if (ImGui::Selectable(label, m_params.context_periods == periods)) m_params.context_periods = periods;
        widgets::RecordItem("sinusoid/periods/" + std::to_string(static_cast<int>(periods)));
    }
    Refresh();
}

// ---- canvas ---------------------------------------------------------------------------

void SinusoidView::DrawCanvas(ViewHost& host) {
    Refresh();
    Poll();
    char detail[200];
    std::snprintf(detail, sizeof detail, "a %g, b %.4g, step %g: %.1f samples a period; %d in the prompt, %d to predict",
                  m_params.a, m_params.b, m_params.step, SamplesPerPeriod(m_params), m_series.context_steps,
                  m_series.horizon_steps);
    if (!DrawRunHeader(host, SinusoidFamilyFormula(m_params.family),
                       detail,
                       m_model + ": press Run for " + TrialsWord()))
        return;
    if (m_series.clamped > 0) {
        ImGui::SameLine();
        ImGui::TextColored(kAmber, "%d values clamped to %d..%d", m_series.clamped, m_params.range.lo, m_params.range.hi);
    }

    const float avail_h = ImGui::GetContentRegionAvail().y;
    const float row_h = ImGui::GetTextLineHeightWithSpacing() + 2.0f;
    const float table_need = m_trials.empty() ? 0.0f : row_h * static_cast<float>(m_trials.size() + 2) + 6.0f;
    // The plot comes first: the table gets at most a third, and scrolls (its median row stays).
    const float table_h = m_trials.empty() ? 0.0f : std::min(table_need, std::max(row_h * 3.0f + 6.0f, avail_h * 0.33f));
    const float plot_h = std::max(120.0f, avail_h - table_h - (table_h > 0 ? ImGui::GetStyle().ItemSpacing.y : 0.0f));

    widgets::PlotOptions options;
    options.x_label = "x";
    options.y_label = "value (discretised)";
    options.fit_y_min = m_params.range.lo;
    options.fit_y_max = m_params.range.hi;
    if (widgets::BeginPlot("sinusoid_plot", ImVec2(-1, plot_h), m_plot, options)) {
        const double step = m_params.step;
        const double x_split = step * (m_series.context_steps - 1);
        widgets::PlotShadedX(0.0, x_split, "context", kContextShade);
        widgets::PlotShadedX(x_split, step * (m_series.context_steps + m_series.horizon_steps - 1), "prediction",
                             kPredictionShade);
        const Series& levels = m_series.levels;
        widgets::PlotLine("context", levels.values.data(), m_series.context_steps, 0.0, step, ContextStyle());
        for (size_t i = 0; i < m_trial_lines.size(); ++i) {
            widgets::PlotStyle style = TrialStyle();
            if (m_selected == static_cast<int>(i)) style.colour = widgets::WithAlpha(kMedianColour, 0.9f), style.thickness = 1.8f;
            widgets::PlotLine("trial", m_trial_lines[i].data(), static_cast<int>(m_trial_lines[i].size()), x_split, step, style);
        }
        if (!m_median_line.empty())
            widgets::PlotLine("median of trials", m_median_line.data(), static_cast<int>(m_median_line.size()), x_split,
                              step, MedianStyle());
        // The truth last, dashed over the predictions, so a perfect one still shows it.
        widgets::PlotLine("ground truth", m_truth_line.data(), static_cast<int>(m_truth_line.size()), x_split, step,
                          TruthStyle());
        widgets::EndPlot();
        widgets::RecordItem("sinusoid/plot");
    }
    if (!m_trials.empty()) TrialTable("##sinusoid_trials", m_trials, m_trials_model, m_selected, table_h);
}

// ---- inspector -------------------------------------------------------------------------

void SinusoidView::DrawInspector(ViewHost& host) {
    const ImGuiTreeNodeFlags open = ImGuiTreeNodeFlags_DefaultOpen;
    if (ImGui::CollapsingHeader("Function", open)) {
        FieldLabel("family");
        if (ImGui::BeginCombo("##family", SinusoidFamilyFormula(m_params.family))) {
            for (SinusoidFamily f : kSinusoidFamilies)
                if (ImGui::Selectable(SinusoidFamilyFormula(f), f == m_params.family)) m_params.family = f;
            ImGui::EndCombo();
        }
        // Edits go to a copy and are kept only when they make a series.
        SinusoidParams p = m_params;
        NumberField("a", p.a, 0.1);
        NumberField("b", p.b, 0.1);
        NumberField("step", p.step, 0.01);
        NumberField("context periods", p.context_periods, 1.0, "%g");
        NumberField("horizon periods", p.horizon_periods, 1.0, "%g");
        NumberField("scale (0 auto)", p.scale, 0.1);
        int hi = p.range.hi;
        if (IntField("values 0..", hi, 1, 999)) p.range.hi = hi;
        try {
            ValidateSinusoidParams(p, "sinusoid");
            m_params = p;
        } catch (const InputError& e) {
            ui::WrappedText(ui::kRed, e.what());
        }
        ImGui::PushTextWrapPos(0);
        ImGui::TextDisabled("x = i\u00B7step from 0; |f| up to the scale (automatic: its maximum over context and "
                            "horizon) maps to 0..%d, zero to the middle; values beyond are clamped.",
                            m_params.range.hi);
        ImGui::PopTextWrapPos();
    }
    DrawRunSections(host, 1);
    Refresh();
}

// ---- prompt pane -------------------------------------------------------------------------

void SinusoidView::DrawPromptPane(ViewHost& host) {
    Refresh();
    PromptPane(host, "sinusoid", m_prompt, m_trials, m_trials_model, m_selected, m_prompt_tokens);
}

// ---- scene state -------------------------------------------------------------------------

nlohmann::json SinusoidView::SaveState() const {
    nlohmann::json j;
    j["family"] = SinusoidFamilyName(m_params.family);
    j["a"] = m_params.a;
    j["b"] = m_params.b;
    j["step"] = m_params.step;
    j["context_periods"] = m_params.context_periods;
    j["horizon_periods"] = m_params.horizon_periods;
    j["scale"] = m_params.scale;
    j["range_max"] = m_params.range.hi;
    WriteRunFields(j, m_model, m_settings);
    j["run"] = m_run_on_open;
    // Until Run replaced the stored trials with new ones.
    bool stored_shown = !m_stored_run.empty() && m_trials.size() == m_stored_completions.size();
    for (size_t i = 0; stored_shown && i < m_trials.size(); ++i)
        stored_shown = m_trials[i].completion.text == m_stored_completions[i];
    if (stored_shown) j["stored"] = {{"run", m_stored_run}, {"trial", m_stored_trial}};
    return j;
}

void SinusoidView::LoadState(JsonFields& f) {
    SinusoidParams p;
    const std::string family = f.String("family", SinusoidFamilyName(p.family));
    const auto parsed = ParseSinusoidFamily(family);
    if (!parsed) throw InputError(f.Path("family") + ": expected sin, xsin or decay, got \"" + family + "\"");
    p.family = *parsed;
    p.a = f.Number("a", p.a, -1e9, 1e9);
    p.b = f.Number("b", p.b, 1e-9, 1e9);
    p.step = f.Number("step", p.step, 1e-12, 1e9);
    p.context_periods = f.Number("context_periods", p.context_periods, 1e-9, 1e7);
    p.horizon_periods = f.Number("horizon_periods", p.horizon_periods, 1e-9, 1e7);
    p.scale = f.Number("scale", p.scale, 0.0, 1e12);
    p.range.hi = static_cast<int>(f.Integer("range_max", p.range.hi, 1, 999));
    ValidateSinusoidParams(p, FieldsWhere(f));
    std::string model = m_model;
    CompletionSettings settings;
    ReadRunFields(f, model, settings, 1);
    const bool run = f.Boolean("run", false);
    std::string stored_run;
    int stored_trial = 0;
    if (f.Has("stored")) {
        JsonFields s = f.Object("stored");
        stored_run = s.String("run", "");
        if (stored_run.empty()) throw InputError(s.Path("run") + ": expected the id of a stored sinusoid run");
        stored_trial = static_cast<int>(s.Integer("trial", 0, 0, 999));
        s.RejectUnknown();
    }
    // Nothing above threw: take it all.
    m_params = p;
    m_model = model;
    m_settings = settings;
    m_run_on_open = run;
    m_format_edit = FormatEdit{};
    m_generated = false;
    m_stored_run = stored_run;
    m_stored_trial = stored_trial;
    m_stored_pending = !stored_run.empty();
    m_stored_completions.clear();
    Refresh();
}

void SinusoidView::Tick(ViewHost& host) {
    if (!m_stored_pending) return;
    m_stored_pending = false;
    ExperimentStore* store = host.Store();
    if (!store) return;
    try {
        const std::optional<RunRecord> record = store->FindRun(m_stored_run);
        if (!record) throw InputError("no run \"" + m_stored_run + "\" in " + store->Path());
        const SinusoidRun run = ReopenSinusoidRun(*record);
        const long setting = run.SettingIndex(m_params.family, m_params.context_periods);
        if (setting < 0)
            throw InputError("run " + record->id + " has no setting " + SinusoidFamilyName(m_params.family) + " " +
                             PeriodsText(m_params.context_periods));
        m_params = SinusoidSettingParams(run.spec, m_params.family, m_params.context_periods);
        m_settings = run.spec.settings;
        m_model = run.spec.model.name;
        m_format_edit = FormatEdit{};
        m_stored_pending = true;  // Refresh keeps the reference
        Refresh();
        m_stored_pending = false;
        m_trials = SinusoidSettingTrials(run, static_cast<size_t>(setting), store->Results(record->id));
        m_trials_model = m_model;
        m_trials_origin = {record->model, record->server};
        m_trials_settings = m_settings;
        m_trials_run = record->id;
        m_stored_completions.clear();
        for (const TrialResult& t : m_trials) m_stored_completions.push_back(t.completion.text);
        m_selected = -1;
        for (size_t i = 0; i < m_trials.size(); ++i)
            if (m_trials[i].trial == m_stored_trial) m_selected = static_cast<int>(i);
        RebuildPlotData();
    } catch (const std::exception& e) {
        host.SetError("stored sinusoid run: " + std::string(e.what()));
    }
}

std::string SinusoidView::TextToDraw() const {
    std::string text;
    for (SinusoidFamily f : kSinusoidFamilies) text += SinusoidFamilyFormula(f);
    text += m_error + TrialText(m_trials);
    return text;
}

}  // namespace gpm
