// The "sinusoid-sweep" view (see complete_sinusoid_sweep.h).
//
// Index: construction and runs | navigator | canvas | inspector | prompt pane |
// scene state
#include "app/views/complete_sinusoid_sweep.h"
#include "app/ui/text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "app/models/model_chain.h"
#include "app/models/model_factory.h"
#include "app/view_host.h"
#include "app/views/result_origin.h"
#include "tasks/core/error.h"
#include "widgets/item_registry.h"

namespace gpm {

using namespace complete_ui;
using namespace ui;

namespace {

const ImU32 kModelColours[] = {IM_COL32(86, 168, 255, 255), IM_COL32(255, 168, 64, 255), IM_COL32(90, 205, 125, 255),
                               IM_COL32(232, 110, 205, 255), IM_COL32(90, 215, 220, 255), IM_COL32(240, 90, 80, 255)};

ImU32 ModelColour(size_t i) { return kModelColours[i % (sizeof kModelColours / sizeof kModelColours[0])]; }

std::string PeriodsText(const std::vector<double>& periods) {
    std::string text;
    for (double p : periods) {
        char b[32];
        std::snprintf(b, sizeof b, "%g", p);
        text += (text.empty() ? "" : ",") + std::string(b);
    }
    return text;
}

// "1,2,3" -> {1, 2, 3}; throws InputError naming `where`.
std::vector<double> ParsePeriods(const std::string& text, const std::string& where) {
    std::vector<double> out;
    std::stringstream in(text);
    std::string part;
    while (std::getline(in, part, ',')) {
        size_t used = 0;
        double v = 0;
        try {
            v = std::stod(part, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        while (used < part.size() && part[used] == ' ') ++used;
        if (used == 0 || used != part.size() || !(v > 0) || v > 1000)
            throw InputError(where + ": expected positive numbers of periods separated by commas, got \"" + part + "\"");
        out.push_back(v);
    }
    if (out.empty()) throw InputError(where + ": expected at least one number of periods");
    if (out.size() > 50) throw InputError(where + ": at most 50 settings");
    return out;
}

std::vector<std::string> DefaultModels() {
    std::vector<std::string> out;
    const std::vector<std::string> known = KnownModelNames();
    for (const char* name : {"builtin:sinefit", "builtin:ngram"})
        if (std::find(known.begin(), known.end(), name) != known.end()) out.emplace_back(name);
    return out;
}

}  // namespace

// ---- construction and runs ---------------------------------------------------------------

SinusoidSweepView::SinusoidSweepView() : m_models(DefaultModels()) { m_periods_edit = PeriodsText(m_periods); }

SinusoidSweepView::~SinusoidSweepView() { m_job.Stop(); }

void SinusoidSweepView::Start(ViewHost& host, bool in_place) {
    if (m_job.Running()) {
        host.SetError("a sweep is running: cancel it first");
        return;
    }
    if (m_models.empty()) {
        host.SetError("sinusoid sweep: tick at least one model in the inspector");
        return;
    }
    // Models and tasks are made here, on the UI thread; the worker only asks them.
    std::vector<std::shared_ptr<Model>> models;
    for (const std::string& name : m_models) {
        std::string error;
        std::unique_ptr<Model> m = MakeModel(host, name, &error);
        if (!m) {
            host.SetError(error);
            return;
        }
        models.emplace_back(std::move(m));
    }
    std::vector<SeriesTask> tasks;
    try {
        for (double periods : m_periods) {
            SinusoidParams p = m_params;
            p.context_periods = periods;
            tasks.push_back(MakeSinusoidTask(p));
        }
    } catch (const InputError& e) {
        host.SetError(e.what());
        return;
    }
    m_cells.clear();
    for (size_t mi = 0; mi < models.size(); ++mi)
        for (size_t pi = 0; pi < tasks.size(); ++pi)
            m_cells.push_back({m_models[mi], m_periods[pi], EncodeSeriesPrompt(tasks[pi].context, m_settings.format), {}});
    m_selected_cell = m_cells.empty() ? -1 : 0;
    m_selected_trial = -1;
    m_run_label = std::string(SinusoidFamilyFormula(m_params.family));
    m_made = {m_params, m_periods, m_models, m_settings, ServerLabel(host.CurrentModelSpec())};
    m_plot.auto_fit = true;
    const CompletionSettings settings = m_settings;
    const size_t n_periods = tasks.size();
    auto body = [models, tasks, settings, n_periods](Job<Item>::Context& job) {
        for (size_t mi = 0; mi < models.size(); ++mi)
            for (size_t pi = 0; pi < n_periods; ++pi)
                for (int t = 0; t < settings.trials; ++t) {
                    if (job.Cancelled()) return;
                    job.Emit(Item{mi * n_periods + pi, RunTrial(tasks[pi], *models[mi], settings, t)});
                    job.AddProgress();
                }
    };
    const int total = static_cast<int>(m_cells.size()) * settings.trials;
    m_job.Start({.name = "Sinusoid sweep", .total = total, .in_place = in_place}, body);
    Poll();
    RebuildPlotData();
    if (in_place) host.SetStatus("sinusoid sweep: " + std::to_string(total) + " trials");
}

std::string SinusoidSweepView::OwnModel() const {
    if (m_models.empty()) return "no model chosen";
    return m_models.size() == 1 ? m_models[0] : m_models[0] + " + " + std::to_string(m_models.size() - 1) + " more";
}

std::string SinusoidSweepView::StaleReason(ViewHost& host) const {
    if (m_cells.empty()) return "";
    auto joined = [](const auto& values) {
        std::string text;
        for (const auto& v : values) {
            std::ostringstream one;
            one << v;
            text += (text.empty() ? "" : ", ") + one.str();
        }
        return text;
    };
    if (m_made.params != m_params) return "ran for another function";
    if (m_made.periods != m_periods) return "ran for periods " + joined(m_made.periods) + " (now " + joined(m_periods) + ")";
    if (m_made.models != m_models) return "ran for " + joined(m_made.models) + " (now " + joined(m_models) + ")";
    const std::string server = ServerLabel(host.CurrentModelSpec());
    const bool servers = std::any_of(m_models.begin(), m_models.end(), [](const std::string& m) {
        return m.rfind("builtin:", 0) != 0;
    });
    if (servers && m_made.server != server) return "ran at " + m_made.server + " (now " + server + ")";
    if (!(m_made.settings.format == m_settings.format)) return "answers an earlier prompt";
    return SettingsDifference(m_made.settings, m_settings);
}

void SinusoidSweepView::Poll() {
    Job<Item>::Update update = m_job.Poll();
    if (update.results.empty()) return;
    for (Item& item : update.results)
        if (item.cell < m_cells.size()) m_cells[item.cell].trials.push_back(std::move(item.trial));
    RebuildPlotData();
}

void SinusoidSweepView::RebuildPlotData() {
    m_lines.clear();
    m_heat.clear();
    const size_t n_periods = m_periods.size();
    if (n_periods == 0 || m_cells.size() % n_periods != 0) return;
    const size_t n_models = m_cells.size() / n_periods;
    // Neighbouring models sit a little apart so their whiskers do not overlap.
    const double spacing = n_periods > 1 ? (m_periods.back() - m_periods.front()) / (n_periods - 1) : 1.0;
    const double nudge = 0.06 * spacing;
    for (size_t mi = 0; mi < n_models; ++mi) {
        ModelLine line;
        line.label = m_cells[mi * n_periods].model;
        const double offset = (static_cast<double>(mi) - 0.5 * static_cast<double>(n_models - 1)) * nudge;
        for (size_t pi = 0; pi < n_periods; ++pi) {
            const Cell& cell = m_cells[mi * n_periods + pi];
            const TrialSummary s = Summarise(cell.trials);
            m_heat.push_back(s.dtw.count ? s.dtw.median : std::nan(""));
            if (s.dtw.count == 0) continue;
            line.x.push_back(cell.periods + offset);
            line.mean.push_back(s.dtw.mean);
            line.lo.push_back(s.dtw.mean - s.dtw.sd);
            line.hi.push_back(s.dtw.mean + s.dtw.sd);
            for (const TrialResult& t : cell.trials)
                if (std::isfinite(t.dtw)) line.trial_x.push_back(cell.periods + offset), line.trial_y.push_back(t.dtw);
        }
        m_lines.push_back(std::move(line));
    }
}

void SinusoidSweepView::OnSceneOpened(ViewHost& host) {
    if (m_run_on_open) Start(host, true);
}

// ---- navigator ---------------------------------------------------------------------------

void SinusoidSweepView::DrawNavigator(ViewHost&) {
    ImGui::TextDisabled("FUNCTION FAMILIES");
    for (SinusoidFamily f : kSinusoidFamilies) {
        if (ImGui::Selectable(SinusoidFamilyFormula(f), m_params.family == f)) m_params.family = f;
        widgets::RecordItem(std::string("sweep/family/") + SinusoidFamilyName(f));
    }
    if (!m_cells.empty()) {
        ImGui::Spacing();
        ImGui::TextDisabled("CELLS");
        for (size_t i = 0; i < m_cells.size(); ++i) {
            char label[128];
            std::snprintf(label, sizeof label, "%s, %g period%s", m_cells[i].model.c_str(), m_cells[i].periods,
                          m_cells[i].periods == 1 ? "" : "s");
            if (ui::FittedSelectable(label, "cell" + std::to_string(i), m_selected_cell == static_cast<int>(i))) {
                m_selected_cell = static_cast<int>(i);
                m_selected_trial = -1;
            }
        }
    }
}

// ---- canvas ------------------------------------------------------------------------------

void SinusoidSweepView::DrawCanvas(ViewHost& host) {
    Poll();
    char detail[200];
    std::snprintf(detail, sizeof detail, "%s, %d trials a cell, %zu model%s",
                  m_cells.empty() ? SinusoidFamilyFormula(m_params.family) : m_run_label.c_str(),
                  m_cells.empty() ? m_settings.trials : m_made.settings.trials, m_models.size(),
                  m_models.size() == 1 ? "" : "s");
    HeaderLine("DTW against context periods", detail, 130.0f);
    bool cancel = false;
    if (RunButton("sweep/run", m_job.Running(), &cancel, "Run sweep (F5)")) Start(host, false);
    if (cancel) m_job.Cancel();
    if (m_job.Running()) {
        char label[64];
        std::snprintf(label, sizeof label, "trial %d of %d", m_job.Done(), m_job.Total());
        ImGui::ProgressBar(m_job.Fraction(), ImVec2(-1, 0), label);
    } else {
        ImGui::TextDisabled(m_cells.empty() ? "press Run sweep: every model at every number of context periods"
                                            : "mean \u00B1 sd over trials (whiskers), each trial a dot; lower is better");
        DrawStaleNote(StaleReason(host), "F5 to run the sweep again", "sweep/stale");
    }
    if (m_cells.empty()) return;

    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const size_t n_models = m_periods.empty() ? 0 : m_cells.size() / m_periods.size();
    const float heat_h = std::clamp(ImGui::GetTextLineHeightWithSpacing() * (static_cast<float>(n_models) + 2.5f), 90.0f,
                                    avail.y * 0.42f);
    const float plot_h = std::max(120.0f, avail.y - heat_h - ImGui::GetStyle().ItemSpacing.y);
    widgets::PlotOptions options;
    options.x_label = "context periods";
    options.y_label = "DTW to the ground truth";
    if (widgets::BeginPlot("sweep_plot", ImVec2(-1, plot_h), m_plot, options)) {
        for (size_t i = 0; i < m_lines.size(); ++i) {
            const ModelLine& l = m_lines[i];
            widgets::PlotStyle style{ModelColour(i), 2.0f, widgets::PlotLineStyle::Solid, 4.0f};
            widgets::PlotStyle dots{widgets::WithAlpha(ModelColour(i), 0.35f), 1.0f, widgets::PlotLineStyle::Solid, 2.0f};
            const std::string hidden = "##" + l.label;
            widgets::PlotScatter((hidden + "trials").c_str(), l.trial_x.data(), l.trial_y.data(),
                                 static_cast<int>(l.trial_x.size()), dots);
            widgets::PlotErrorBars(hidden.c_str(), l.x.data(), l.lo.data(), l.hi.data(), static_cast<int>(l.x.size()), style);
            widgets::PlotLine(l.label.c_str(), l.x.data(), l.mean.data(), static_cast<int>(l.x.size()), style);
            widgets::PlotScatter((hidden + "means").c_str(), l.x.data(), l.mean.data(), static_cast<int>(l.x.size()), style);
        }
        widgets::EndPlot();
        widgets::RecordItem("sweep/plot");
    }
    widgets::HeatmapSpec spec;
    spec.values = m_heat.data();
    spec.rows = static_cast<int>(n_models);
    spec.cols = static_cast<int>(m_periods.size());
    double lo = 0, hi = 1;
    bool any = false;
    for (double v : m_heat)
        if (std::isfinite(v)) {
            lo = any ? std::min(lo, v) : v;
            hi = any ? std::max(hi, v) : v;
            any = true;
        }
    spec.v_min = lo;
    spec.v_max = hi > lo ? hi : lo + 1;
    for (size_t mi = 0; mi < n_models; ++mi) spec.row_labels.push_back(m_cells[mi * m_periods.size()].model);
    for (double p : m_periods) {
        char b[32];
        std::snprintf(b, sizeof b, "%g", p);
        spec.col_labels.push_back(b);
    }
    spec.col_title = "context periods";
    spec.scale_label = "median DTW";
    spec.format = "%.1f";
    spec.reverse_scale = true;  // bright = close to the truth
    const widgets::HeatmapResult hr = widgets::PlotHeatmap("sweep_heat", ImVec2(-1, heat_h), spec);
    widgets::RecordItem("sweep/heatmap");
    if (hr.hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
        m_selected_cell = hr.row * static_cast<int>(m_periods.size()) + hr.col;
        m_selected_trial = -1;
    }
}

// ---- inspector ---------------------------------------------------------------------------

void SinusoidSweepView::DrawInspector(ViewHost& host) {
    const ImGuiTreeNodeFlags open = ImGuiTreeNodeFlags_DefaultOpen;
    if (ImGui::CollapsingHeader("Function", open)) {
        SinusoidParams p = m_params;
        NumberField("a", p.a, 0.1);
        NumberField("b", p.b, 0.1);
        NumberField("step", p.step, 0.01);
        NumberField("horizon periods", p.horizon_periods, 1.0, "%g");
        try {
            ValidateSinusoidParams(p, "sinusoid");
            m_params = p;
        } catch (const InputError& e) {
            ui::WrappedText(ui::kRed, e.what());
        }
        FieldLabel("periods");
        if (ImGui::InputText("##periods", &m_periods_edit)) {
            try {
                m_periods = ParsePeriods(m_periods_edit, "periods");
                m_periods_error.clear();
            } catch (const InputError& e) {
                m_periods_error = e.what();
            }
        }
        widgets::RecordItem("sweep/periods");
        if (!m_periods_error.empty()) ImGui::TextColored(kRed, "%s", m_periods_error.c_str());
    }
    if (ImGui::CollapsingHeader("Models", open)) {
        std::vector<std::string> names = host.ModelNames();  // the built-ins and the panel's server model
        for (const std::string& m : m_models)
            if (std::find(names.begin(), names.end(), m) == names.end()) names.push_back(m);
        for (const std::string& name : names) {
            bool on = std::find(m_models.begin(), m_models.end(), name) != m_models.end();
            if (ImGui::Checkbox(name.c_str(), &on)) {
                if (on) m_models.push_back(name);
                else m_models.erase(std::remove(m_models.begin(), m_models.end(), name), m_models.end());
            }
        }
        ImGui::PushTextWrapPos(0);
        ImGui::TextDisabled("builtin: models are baselines, not language models.");
        ImGui::PopTextWrapPos();
        TrialSettings(m_settings);
    }
    if (ImGui::CollapsingHeader("Prompt format", open)) FormatSettings(m_format_edit, m_settings, 1);
}

// ---- prompt pane -------------------------------------------------------------------------

void SinusoidSweepView::DrawPromptPane(ViewHost& host) {
    if (m_selected_cell < 0 || m_selected_cell >= static_cast<int>(m_cells.size())) {
        ImGui::TextDisabled("Run the sweep, then click a cell of the heatmap to see its prompt and completions.");
        return;
    }
    const Cell& cell = m_cells[static_cast<size_t>(m_selected_cell)];
    ImGui::TextDisabled("CELL");
    ImGui::SameLine();
    ImGui::Text("%s, %g period%s: %s", cell.model.c_str(), cell.periods, cell.periods == 1 ? "" : "s",
                SummaryLine(Summarise(cell.trials)).c_str());
    PromptPane(host, "sweep", cell.prompt, cell.trials, cell.model, m_selected_trial);
}

// ---- scene state -------------------------------------------------------------------------

nlohmann::json SinusoidSweepView::SaveState() const {
    nlohmann::json j;
    j["family"] = SinusoidFamilyName(m_params.family);
    j["a"] = m_params.a;
    j["b"] = m_params.b;
    j["step"] = m_params.step;
    j["horizon_periods"] = m_params.horizon_periods;
    j["periods"] = m_periods;
    j["models"] = m_models;
    WriteRunFields(j, "builtin:sinefit", m_settings);
    j.erase("model");  // a sweep has "models"
    j["run"] = m_run_on_open;
    return j;
}

void SinusoidSweepView::LoadState(JsonFields& f) {
    SinusoidParams p;
    const std::string family = f.String("family", "sin");
    const auto parsed = ParseSinusoidFamily(family);
    if (!parsed) throw InputError(f.Path("family") + ": expected sin, xsin or decay, got \"" + family + "\"");
    p.family = *parsed;
    p.a = f.Number("a", p.a, -1e9, 1e9);
    p.b = f.Number("b", p.b, 1e-9, 1e9);
    p.step = f.Number("step", p.step, 1e-12, 1e9);
    p.horizon_periods = f.Number("horizon_periods", p.horizon_periods, 1e-9, 1e7);
    ValidateSinusoidParams(p, FieldsWhere(f));
    std::vector<double> periods = m_periods;
    if (const nlohmann::json* v = f.Get("periods")) {
        if (!v->is_array()) throw InputError(f.Path("periods") + ": expected an array of numbers, got " + JsonTypeName(*v));
        periods.clear();
        for (size_t i = 0; i < v->size(); ++i) {
            const auto& item = (*v)[i];
            if (!item.is_number() || !(item.get<double>() > 0) || item.get<double>() > 1000)
                throw InputError(f.Path("periods") + "[" + std::to_string(i) + "]: expected a number of periods 0..1000");
            periods.push_back(item.get<double>());
        }
        if (periods.empty()) throw InputError(f.Path("periods") + ": expected at least one number of periods");
    }
    std::vector<std::string> models = DefaultModels();
    if (const nlohmann::json* v = f.Get("models")) {
        if (!v->is_array()) throw InputError(f.Path("models") + ": expected an array of model names, got " + JsonTypeName(*v));
        models.clear();
        for (size_t i = 0; i < v->size(); ++i) {
            if (!(*v)[i].is_string())
                throw InputError(f.Path("models") + "[" + std::to_string(i) + "]: expected a model name");
            models.push_back((*v)[i].get<std::string>());
        }
    }
    std::string unused = "builtin:sinefit";
    CompletionSettings settings;
    if (f.Has("model")) throw InputError(f.Path("model") + ": a sweep takes \"models\", a list");
    f.Get("model");
    ReadRunFields(f, unused, settings, 1);
    const bool run = f.Boolean("run", false);
    m_params = p;
    m_periods = periods;
    m_periods_edit = PeriodsText(periods);
    m_models = models;
    m_settings = settings;
    m_run_on_open = run;
    m_format_edit = FormatEdit{};
    m_cells.clear();
    RebuildPlotData();
}

std::string SinusoidSweepView::TextToDraw() const {
    std::string text;
    for (SinusoidFamily f : kSinusoidFamilies) text += SinusoidFamilyFormula(f);
    if (m_selected_cell >= 0 && m_selected_cell < static_cast<int>(m_cells.size()))
        text += TrialText(m_cells[static_cast<size_t>(m_selected_cell)].trials);
    return text + m_periods_error + m_periods_edit;
}

}  // namespace gpm
