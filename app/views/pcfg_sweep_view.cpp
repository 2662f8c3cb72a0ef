// The "pcfg-sweep" view (see pcfg_sweep_view.h).
//
// Index: parameters | runs (start, resume, poll, store) | navigator | canvas |
// inspector | prompt pane | scene state
#include "app/views/pcfg_sweep_view.h"
#include "app/ui/text.h"

#include <algorithm>
#include <charconv>
#include <optional>
#include <cmath>
#include <cstdio>
#include <limits>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "app/jobs/stored_sweep_job.h"
#include "app/ui/keys.h"
#include "app/sweep/arc_sweep.h"
#include "app/sweep/pcfg_spread_table.h"
#include "app/views/complete_common.h"
#include "app/views/pcfg_choices.h"
#include "app/view_host.h"
#include "app/ui/latency_text.h"
#include "tasks/core/error.h"
#include "tasks/core/number_text.h"
#include "tasks/model/builtin_models.h"
#include "tasks/model/builtin_pcfg_search.h"
#include "widgets/item_registry.h"
#include "widgets/plot.h"
#include "widgets/tooltip.h"

namespace gpm {

using complete_ui::kAmber;
using complete_ui::kGreen;
using complete_ui::kRed;

namespace {

// The heatmap and table draw one column per w: ImGui tables hold at most 64.
constexpr int kMaxAxisValues = 24;
constexpr int kMaxTableColumns = 64;  // what an ImGui table holds: runs of `gpm eval pcfg` may have more w
constexpr int kMaxExamples = kPcfgViewMaxExamples;
constexpr int kMaxTasksPerCell = 10000;
constexpr long long kMaxSeed = kPcfgViewMaxSeed;

std::vector<PcfgCell> CellsOf(const std::vector<int>& ks, const std::vector<int>& ws) {
    PcfgSweepOptions grid;
    grid.ks = ks;
    grid.ws = ws;
    return PcfgSweepCells(grid);
}

std::string Percent(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.1f%%", v);
    return b;
}

// Solve rate of one cell per alphabet (alphabets without tasks there left out).
std::vector<double> CellRates(const std::vector<PcfgSummary>& summaries, int k, int w) {
    std::vector<double> rates;
    for (const PcfgSummary& s : summaries)
        if (const PcfgCellSummary* c = s.Find(k, w); c && c->tasks > 0) rates.push_back(c->Accuracy());
    return rates;
}

std::vector<double> Averages(const std::vector<PcfgSummary>& summaries) {
    std::vector<double> out;
    for (const PcfgSummary& s : summaries)
        if (s.Tasks() > 0) out.push_back(s.MeanAccuracy());
    return out;
}

int DoneCount(const PcfgSweepView::Shown& s) { return static_cast<int>(s.results.size()); }

std::string RunTitle(const PcfgSweepView::Shown& s) {
    return s.run->spec.model.name + " \u00B7 " + PcfgAlphabetsLabel(s.run->spec.alphabets);
}

// "finished", "running 43%", "cancelled at 900 of 2,100", "scene run".
std::string RunState(const PcfgSweepView::Shown& s) {
    const int total = s.run->Total();
    std::string state;
    if (s.status == kRunFinished) state = "finished";
    else if (s.status == kRunRunning) state = "running " + std::to_string(total ? 100LL * DoneCount(s) / total : 0) + "%";
    else if (s.status == kRunExported || s.status == kRunSubmitted)
        state = std::string(s.status == kRunExported ? "exported as batch files" : "submitted to a batch API") + ", " +
                WithCommas(DoneCount(s)) + " of " + WithCommas(total) + " imported";
    else state = "cancelled at " + WithCommas(DoneCount(s)) + " of " + WithCommas(total);
    return s.stored ? state : state + ", from the scene (not stored)";
}

// "random:17" -> 17; nullopt for anything else.
std::optional<std::uint64_t> RandomSeedOf(const std::string& spec) {
    const std::string prefix = "random:";
    if (spec.rfind(prefix, 0) != 0) return std::nullopt;
    std::uint64_t seed = 0;
    const char* begin = spec.data() + prefix.size();
    const char* end = spec.data() + spec.size();
    const auto [ptr, ec] = std::from_chars(begin, end, seed);
    if (ec != std::errc() || ptr != end || begin == end) return std::nullopt;
    return seed;
}

bool IsPreset(const std::string& name) {
    const std::vector<std::string>& names = PcfgViewAlphabets();
    return std::find(names.begin(), names.end(), name) != names.end();
}

// The model a sweep's worker or a scene asks; builtin:pcfg-search counts search steps
// instead of milliseconds, so that the same run gives the same table on any machine.
void UseSweepLimits(Model& model) {
    if (auto* search = dynamic_cast<PcfgSearchModel*>(&model)) search->UseSweepLimits();
}

}  // namespace

// ---- parameters ----------------------------------------------------------------------

std::vector<std::string> PcfgSweepAlphabetSpecs(const PcfgSweepParams& p) {
    if (p.alphabet != "random") return {p.alphabet};
    std::vector<std::string> specs;
    for (int i = 0; i < std::max(1, p.alphabet_count); ++i)
        specs.push_back("random:" + std::to_string(p.random_seed + static_cast<std::uint64_t>(i)));
    return specs;
}

namespace {

PcfgRunSpec SpecOf(const PcfgSweepParams& p, const ModelSpec& model, const ModelSettings& sampling) {
    PcfgRunSpec spec;
    spec.model = model;
    spec.alphabets = PcfgSweepAlphabetSpecs(p);
    spec.grid.ks = p.ks;
    spec.grid.ws = p.ws;
    spec.grid.tasks_per_cell = p.tasks_per_cell;
    spec.grid.first_seed = p.seed;
    spec.grid.task.examples = p.examples;
    spec.params.temperature = sampling.temperature;
    spec.params.top_p = sampling.top_p;
    spec.params.seed = sampling.seed;
    spec.params.logprobs = sampling.logprobs;
    spec.params.max_tokens = 0;  // each task's own bound
    return spec;
}

}  // namespace

// ---- runs ------------------------------------------------------------------------------

PcfgSweepView::PcfgSweepView() {
    m_ks_edit = PcfgIntListText(m_params.ks);
    m_ws_edit = PcfgIntListText(m_params.ws);
}

PcfgSweepView::~PcfgSweepView() { m_job.Stop(); }

// Requests in flight end too; what they leave is not stored (a resume redoes it).
void PcfgSweepView::Cancel() { m_job.Cancel(); }

void PcfgSweepView::StartRun(ViewHost& host) {
    if (m_job.Running()) return host.SetError("a PCFG sweep is running: wait for it or cancel it (Esc)");
    if (!m_grid_error.empty()) return host.SetError("cannot run: " + m_grid_error);
    ExperimentStore* store = host.Store();
    if (!store) return;
    const PcfgRunSpec spec = SpecOf(m_params, host.CurrentModelSpec(), host.PanelModel());
    // A model that cannot be made (a server without a URL, say) stores no run.
    std::string error;
    if (!CreateModel(spec.model, &error)) return host.SetError("cannot run: " + error);
    Shown shown;
    try {
        shown.run = std::make_shared<PcfgRun>(CreatePcfgRun(*store, spec));
    } catch (const std::exception& e) {
        return host.SetError(std::string("cannot run: ") + e.what());
    }
    shown.summaries = SummarizePcfgRun(*shown.run, {});
    Launch(host, std::move(shown), "run", -1);
}

void PcfgSweepView::ResumeRun(ViewHost& host, int index) {
    if (m_job.Running()) return host.SetError("a PCFG sweep is running: wait for it or cancel it (Esc)");
    if (index < 0 || index >= static_cast<int>(m_runs.size())) return;
    const Shown& shown = m_runs[static_cast<size_t>(index)];
    if (!shown.stored) return host.SetError("a scene's run is not stored: run it again with Run sweep");
    if (shown.status == kRunFinished) return host.SetError("run " + shown.run->run.id + " is finished");
    Launch(host, shown, "resumed", index);
}

void PcfgSweepView::Launch(ViewHost& host, Shown shown, const std::string& verb, int replaces) {
    ExperimentStore* store = host.Store();
    if (!store) return;
    // What the store holds now: another process may have added to the run.
    if (replaces >= 0) {
        try {
            shown.results = store->Results(shown.run->run.id);
            shown.summaries = SummarizePcfgRun(*shown.run, shown.results);
        } catch (const StoreError& e) {
            return host.SetError(std::string("cannot resume: ") + e.what());
        }
    }
    // The key variable, concurrency and limits are the model panel's: they are not
    // part of what a run is, and a resume after a restart must use today's.
    ModelSpec model = shown.run->spec.model;
    const ModelSpec panel = host.CurrentModelSpec();
    model.api_key_env = panel.api_key_env;
    model.concurrency = panel.concurrency;
    model.requests_per_minute = panel.requests_per_minute;
    model.request_timeout_s = panel.request_timeout_s;
    model.retries = panel.retries;
    std::string error;
    std::shared_ptr<SweepModelChain> chain =
        SweepModelChain::Create(model, *store, CachePolicy::Auto, &error, host.SharedLog());
    if (!chain) {
        if (replaces < 0) store->SetRunStatus(shown.run->run.id, kRunCancelled);  // a new run: resumable later
        return host.SetError(error);
    }
    if (replaces >= 0) m_runs.erase(m_runs.begin() + replaces);
    UseSweepLimits(chain->Base());
    shown.status = kRunRunning;
    std::shared_ptr<PcfgRun> run = shown.run;
    const std::vector<ResultRecord> stored = shown.results;
    m_runs.insert(m_runs.begin(), std::move(shown));
    m_running_id = run->run.id;
    int compare = -1;  // the compared run stays compared
    for (size_t i = 1; i < m_runs.size(); ++i)
        if (!m_compared_id.empty() && m_runs[i].run->run.id == m_compared_id) compare = static_cast<int>(i);
    m_cell_run = -1;
    Select(0, compare);
    m_chain = chain;
    const int concurrency = DefaultConcurrency(model);
    m_job.Start({.name = "PCFG " + verb + " " + run->run.id, .total = run->Total(), .model = ChainModel(chain)},
                [run, chain, store, stored, concurrency](Job<ResultRecord>::Context& job) {
                    job.SetProgress(static_cast<int>(stored.size()));
                    RunStoredSweep<ResultRecord>(
                        job, concurrency,
                        [&](const SweepControl& control) { RunPcfgRun(*run, chain->Get(), store, control, stored); },
                        [](const ResultRecord& r) { return r; });
                });
    host.SetStatus("PCFG run " + run->run.id + ": " + WithCommas(run->Total()) + " tasks, stored in " + store->Path());
}

void PcfgSweepView::Poll(ViewHost& host) {
    Job<ResultRecord>::Update update = m_job.Poll();
    auto it = std::find_if(m_runs.begin(), m_runs.end(), [&](const Shown& s) { return s.stored && s.run->run.id == m_running_id; });
    if (!update.results.empty() && it != m_runs.end()) {
        for (ResultRecord& r : update.results) it->results.push_back(std::move(r));
        it->summaries = SummarizePcfgRun(*it->run, it->results);
    }
    if (update.finished) {
        if (it != m_runs.end()) {
            it->status = DoneCount(*it) >= it->run->Total() ? kRunFinished : kRunCancelled;
            const std::vector<double> averages = Averages(it->summaries);
            char average[48];
            std::snprintf(average, sizeof average, "%.1f", averages.empty() ? 0.0 : averages[0]);
            std::string status = "PCFG run " + it->run->run.id + ": average " +
                                 (averages.size() > 1 ? FormatMeanSd(averages) : std::string(average)) + "% over cells";
            if (it->status == kRunCancelled) status += " (cancelled: right-click the run > Resume continues it)";
            if (m_chain) status += "; " + std::to_string(m_chain->Cache().Hits()) + " from the cache";
            host.SetStatus(status);
            // A server that failed is said out loud: its zeros are not a result.
            int errors = 0;
            const ResultRecord* first = nullptr;
            for (const ResultRecord& r : it->results)
                if (!r.error.empty() && errors++ == 0) first = &r;
            if (first)
                host.SetError("PCFG run " + it->run->run.id + ": " + std::to_string(errors) + " of " +
                            std::to_string(it->results.size()) + " tasks failed at the model; the first: " + first->error);
        }
        if (!update.failure.empty()) host.SetError("the PCFG sweep stopped: " + update.failure);
        m_chain.reset();
        m_running_id.clear();
    }
}

void PcfgSweepView::ReloadStoredRuns(ViewHost& host) {
    m_store_loaded = true;
    ExperimentStore* store = host.Store();
    if (!store) return;
    std::vector<Shown> runs;
    for (Shown& s : m_runs)  // the scene's runs and the one running stay as they are
        if (!s.stored || s.run->run.id == m_running_id) runs.push_back(std::move(s));
    int damaged = 0;
    std::string first_problem;
    try {
        for (const RunListing& listing : ListPcfgRuns(*store)) {
            if (listing.run.id == m_running_id) continue;
            try {
                Shown s;
                s.run = std::make_shared<PcfgRun>(ReopenPcfgRun(listing.run));
                s.results = store->Results(listing.run.id);
                s.summaries = SummarizePcfgRun(*s.run, s.results);
                // A run still marked running belongs to a process that ended: resumable.
                const std::string& status = listing.run.status;
                s.status = status == kRunFinished || status == kRunExported || status == kRunSubmitted ? status
                                                                                                       : kRunCancelled;
                runs.push_back(std::move(s));
            } catch (const InputError& e) {
                if (damaged++ == 0) first_problem = e.what();
            }
        }
    } catch (const StoreError& e) {
        host.SetError(std::string("cannot read the PCFG runs: ") + e.what());
    }
    if (damaged > 0) host.SetError(std::to_string(damaged) + " stored PCFG run(s) cannot be shown: " + first_problem);
    m_runs = std::move(runs);
    // The selection follows the runs by id.
    const auto find = [&](const std::string& id) {
        for (size_t i = 0; i < m_runs.size(); ++i)
            if (!id.empty() && m_runs[i].run->run.id == id) return static_cast<int>(i);
        return -1;
    };
    int primary = find(m_selected_id);
    if (primary < 0 && !m_runs.empty()) primary = 0;
    m_cell_run = -1;
    Select(primary, find(m_compared_id));
    if (m_cell_k >= 0) m_cell_run = m_primary;  // a session's cell, shown again
}

std::string PcfgSweepView::ShowStoredRun(ViewHost& host, const std::string& id) {
    ReloadStoredRuns(host);
    for (size_t i = 0; i < m_runs.size(); ++i)
        if (m_runs[i].stored && m_runs[i].run->run.id == id) {
            Select(static_cast<int>(i), -1);
            return "";
        }
    return "run " + id + " is not a PCFG run this view can show";
}

void PcfgSweepView::Select(int primary, int compare) {
    const int n = static_cast<int>(m_runs.size());
    m_primary = primary >= 0 && primary < n ? primary : -1;
    m_compare = compare >= 0 && compare < n && compare != m_primary ? compare : -1;
    m_selected_id = m_primary >= 0 ? m_runs[static_cast<size_t>(m_primary)].run->run.id : "";
    m_compared_id = m_compare >= 0 ? m_runs[static_cast<size_t>(m_compare)].run->run.id : "";
    if (m_cell_run != m_primary && m_cell_run != m_compare) m_cell_run = -1;
}

void PcfgSweepView::RunSceneRuns(ViewHost& host) {
    std::vector<Shown> runs;
    for (const SceneRun& scene : m_scene_runs) {
        PcfgSweepParams p = m_params;
        p.alphabet = scene.alphabet;
        p.random_seed = scene.random_seed;
        p.alphabet_count = scene.alphabet_count;
        ModelSpec model = host.CurrentModelSpec();
        model.name = scene.model;
        Shown s;
        s.stored = false;
        std::string error;
        std::unique_ptr<Model> m = CreateModel(model, &error);
        if (!m) return host.SetError("scene: pcfg-sweep.runs: " + error);
        UseSweepLimits(*m);
        try {
            s.run = std::make_shared<PcfgRun>(PlanPcfgRun(SpecOf(p, model, host.PanelModel())));
            SweepControl control;
            control.on_result = [&](const ResultRecord& r) { s.results.push_back(r); };
            s.status = RunPcfgRun(*s.run, *m, nullptr, control);
        } catch (const std::exception& e) {
            return host.SetError(std::string("scene: pcfg-sweep.runs: ") + e.what());
        }
        s.summaries = SummarizePcfgRun(*s.run, s.results);
        runs.push_back(std::move(s));
    }
    m_runs = std::move(runs);
    Select(m_runs.empty() ? -1 : 0, m_compare_scene_runs && m_runs.size() > 1 ? 1 : -1);
    if (m_cell_k >= 0 && m_primary >= 0) m_cell_run = m_primary;
}

void PcfgSweepView::OnSceneOpened(ViewHost& host) {
    if (!m_scene_runs.empty()) RunSceneRuns(host);
}

// ---- navigator -----------------------------------------------------------------------

void PcfgSweepView::DrawNavigator(ViewHost& host) {
    Poll(host);
    if (!m_store_loaded) ReloadStoredRuns(host);
    ImGui::TextDisabled("RUNS");
    ImGui::SameLine();
    if (ImGui::SmallButton("Reload")) ReloadStoredRuns(host);
    widgets::RecordItem("pcfg-sweep/reload");
    if (ImGui::IsItemHovered()) widgets::Tooltip("read the PCFG runs of the experiment store again");
    if (m_runs.empty()) {
        ImGui::PushTextWrapPos(0);
        ImGui::TextDisabled("No PCFG run yet: press Run sweep (F5).");
        ImGui::PopTextWrapPos();
        return;
    }
    int resume = -1, use_settings = -1;
    for (size_t i = 0; i < m_runs.size(); ++i) {
        const Shown& s = m_runs[i];
        const int index = static_cast<int>(i);
        const std::vector<double> averages = Averages(s.summaries);
        // The number first: a narrow navigator cuts the end of the line.
        std::string label = (averages.empty() ? std::string("-") : Percent(MeanOf(averages))) + "  " + RunTitle(s);
        if (index == m_compare) label = "[B] " + label;
        else if (index == m_primary && m_compare >= 0) label = "[A] " + label;
        if (ui::FittedSelectable(label, "run" + std::to_string(i), index == m_primary || index == m_compare)) {
            if (ImGui::GetIO().KeyCtrl) Select(m_primary, index == m_compare ? -1 : index);
            else Select(index, m_compare == index ? -1 : m_compare);
        }
        widgets::RecordItem("pcfg-sweep/run/" + std::to_string(i));
        if (ImGui::IsItemHovered())
            widgets::Tooltip("%s\n%s\n%s\n%s, %s tasks a cell, %d examples, seed %llu\nclick: show  Ctrl+click: compare  right-click: more",
                              label.c_str(), s.stored ? ("run " + s.run->run.id + ", " + s.run->run.created_at).c_str() : "scene run",
                              RunState(s).c_str(), PcfgAlphabetsLabel(s.run->spec.alphabets).c_str(),
                              WithCommas(s.run->spec.grid.tasks_per_cell).c_str(), s.run->spec.grid.task.examples,
                              static_cast<unsigned long long>(s.run->spec.grid.first_seed));
        if (ImGui::BeginPopupContextItem(("##runmenu" + std::to_string(i)).c_str())) {
            if (ImGui::MenuItem("Show", nullptr, index == m_primary)) Select(index, m_compare == index ? -1 : m_compare);
            if (ImGui::MenuItem("Compare with the shown run", "Ctrl+click", index == m_compare, index != m_primary))
                Select(m_primary, index == m_compare ? -1 : index);
            const bool batch = s.status == kRunExported || s.status == kRunSubmitted;
            if (ImGui::MenuItem(batch ? "Resume live (ask the pending tasks now)" : "Resume", nullptr, false,
                                s.stored && (s.status == kRunCancelled || batch) && !m_job.Running()))
                resume = index;
            if (batch && ImGui::MenuItem("Import batch results...")) host.OpenBatchImport(s.run->run.id);
            widgets::RecordItem("pcfg-sweep/import");
            if (ImGui::MenuItem("Use its settings")) use_settings = index;
            widgets::RecordItem("pcfg-sweep/use_settings");
            ImGui::Separator();
            if (ImGui::MenuItem("Delete run...", nullptr, false, s.stored && s.run->run.id != m_running_id))
                m_delete_id = s.run->run.id;
            widgets::RecordItem("pcfg-sweep/delete");
            ImGui::EndPopup();
        }
        ImGui::SameLine();
        ImGui::TextDisabled("%s", s.status == kRunFinished  ? ""
                                  : s.status == kRunRunning ? "(running)"
                                  : s.status == kRunCancelled ? "(cancelled)"
                                                              : "(batch)");
    }
    if (use_settings >= 0) UseSettingsOf(host, m_runs[static_cast<size_t>(use_settings)]);
    if (resume >= 0) ResumeRun(host, resume);
    DrawDeletePopup(host);
}

void PcfgSweepView::DrawDeletePopup(ViewHost& host) {
    if (m_delete_id.empty()) return;
    if (!ImGui::IsPopupOpen("Delete run?")) {
        ImGui::OpenPopup("Delete run?");
        ImGui::SetNextWindowPos(ImGui::GetMainViewport()->GetCenter(), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    }
    if (!ImGui::BeginPopupModal("Delete run?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
    const auto it = std::find_if(m_runs.begin(), m_runs.end(), [&](const Shown& s) { return s.run->run.id == m_delete_id; });
    if (it == m_runs.end()) {
        m_delete_id.clear();
        ImGui::CloseCurrentPopup();
        ImGui::EndPopup();
        return;
    }
    ImGui::Text("Delete run %s, %s, with its %s results?", m_delete_id.c_str(), RunTitle(*it).c_str(),
                WithCommas(DoneCount(*it)).c_str());
    ImGui::TextDisabled("This cannot be undone. The completion cache keeps its answers.");
    if (ImGui::Button("Delete")) {
        DeleteRun(host, static_cast<int>(it - m_runs.begin()));
        m_delete_id.clear();
        ImGui::CloseCurrentPopup();
    }
    widgets::RecordItem("pcfg-sweep/delete/confirm");
    ImGui::SameLine();
    if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(keys::kEscape)) {
        m_delete_id.clear();
        ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
}

void PcfgSweepView::DeleteRun(ViewHost& host, int index) {
    if (index < 0 || index >= static_cast<int>(m_runs.size())) return;
    const Shown& shown = m_runs[static_cast<size_t>(index)];
    if (!shown.stored) return host.SetError("a scene's run is not stored: there is nothing to delete");
    if (shown.run->run.id == m_running_id) return host.SetError("the run is running: cancel it first (Esc)");
    ExperimentStore* store = host.Store();
    if (!store) return;
    const std::string id = shown.run->run.id;
    try {
        store->DeleteRun(id);
    } catch (const StoreError& e) {
        return host.SetError("cannot delete run " + id + ": " + e.what());
    }
    const std::string primary = m_selected_id == id ? "" : m_selected_id, compared = m_compared_id == id ? "" : m_compared_id;
    m_runs.erase(m_runs.begin() + index);
    const auto find = [&](const std::string& run_id) {
        for (size_t i = 0; i < m_runs.size(); ++i)
            if (!run_id.empty() && m_runs[i].run->run.id == run_id) return static_cast<int>(i);
        return -1;
    };
    m_cell_run = -1;
    const int p = find(primary);
    Select(p >= 0 ? p : (m_runs.empty() ? -1 : 0), find(compared));
    host.SetStatus("deleted PCFG run " + id);
}

void PcfgSweepView::UseSettingsOf(ViewHost& host, const Shown& s) {
    const PcfgRunSpec& spec = s.run->spec;
    // `gpm eval pcfg` allows larger grids than the inspector edits.
    const auto beyond = [](const std::vector<int>& v, int hi) {
        return v.size() > static_cast<size_t>(kMaxAxisValues) || std::any_of(v.begin(), v.end(), [hi](int x) { return x > hi; });
    };
    if (beyond(spec.grid.ks, 256) || beyond(spec.grid.ws, 255) || spec.grid.tasks_per_cell > kMaxTasksPerCell ||
        spec.grid.task.examples > kMaxExamples || spec.grid.first_seed > static_cast<std::uint64_t>(kMaxSeed))
        return host.SetError("this run's grid is larger than the inspector edits (at most " + std::to_string(kMaxAxisValues) +
                           " values of k <= 256 and w <= 255, " + WithCommas(kMaxTasksPerCell) + " tasks a cell, " +
                           std::to_string(kMaxExamples) + " examples): run it again with gpm eval pcfg");
    m_params.ks = spec.grid.ks;
    m_params.ws = spec.grid.ws;
    m_params.tasks_per_cell = spec.grid.tasks_per_cell;
    m_params.examples = spec.grid.task.examples;
    m_params.seed = spec.grid.first_seed;
    m_ks_edit = PcfgIntListText(m_params.ks);
    m_ws_edit = PcfgIntListText(m_params.ws);
    m_grid_error.clear();
    const std::vector<std::string>& specs = spec.alphabets;
    if (const auto seed = RandomSeedOf(specs.empty() ? "" : specs[0])) {
        m_params.alphabet = "random";
        m_params.random_seed = std::min(*seed, static_cast<std::uint64_t>(kMaxSeed));
        m_params.alphabet_count = static_cast<int>(specs.size());
    } else if (!specs.empty() && IsPreset(specs[0])) {
        m_params.alphabet = specs[0];
    }  // else an alphabet file of `gpm eval pcfg`: the menu offers presets only
}

// ---- canvas ----------------------------------------------------------------------------

void PcfgSweepView::DrawCanvas(ViewHost& host) {
    Poll(host);
    const ModelSpec model = host.CurrentModelSpec();
    const std::vector<PcfgCell> cells = CellsOf(m_params.ks, m_params.ws);
    const long long total = static_cast<long long>(cells.size()) * m_params.tasks_per_cell *
                            static_cast<long long>(PcfgSweepAlphabetSpecs(m_params).size());
    ui::HeaderLine("PCFG sweep",
                            model.name + " \u00B7 " + PcfgAlphabetsLabel(PcfgSweepAlphabetSpecs(m_params)) + " \u00B7 " +
                                WithCommas(total) + " tasks",
                            130.0f);
    bool cancel = false;
    if (ui::RunButton("pcfg-sweep/run", m_job.Running(), &cancel, "Run sweep (F5)")) StartRun(host);
    if (cancel) Cancel();
    if (m_job.Running()) {
        char label[96];
        std::snprintf(label, sizeof label, "task %s of %s", WithCommas(m_job.Done()).c_str(), WithCommas(m_job.Total()).c_str());
        ImGui::ProgressBar(m_job.Fraction(), ImVec2(-1, 0), label);
        widgets::RecordItem("pcfg-sweep/progress");
    } else {
        ImGui::PushTextWrapPos(0);
        ImGui::TextDisabled("solve rate (%%) per cell, exact match; \"-\" where w >= k. Click a cell for its tasks.");
        ImGui::PopTextWrapPos();
    }
    if (m_primary < 0) {
        ImGui::Spacing();
        ImGui::PushTextWrapPos(0);
        ImGui::TextDisabled("Run sweep asks the model of the Model section for every task of the grid set in the "
                            "inspector; finished runs are stored and listed in the navigator.");
        ImGui::PopTextWrapPos();
        return;
    }
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    if (m_compare < 0) {
        DrawRunColumn(host, m_primary, avail.x, avail.y - 1, "##runA");
        return;
    }
    // The difference first: it is what the comparison is for.
    const std::vector<double> a = Averages(m_runs[static_cast<size_t>(m_primary)].summaries);
    const std::vector<double> b = Averages(m_runs[static_cast<size_t>(m_compare)].summaries);
    if (!a.empty() && !b.empty()) {
        ImGui::Text("B \u2212 A: %+.1f points of average solve rate", MeanOf(b) - MeanOf(a));
        widgets::RecordItem("pcfg-sweep/difference");
    }
    const float spacing = ImGui::GetStyle().ItemSpacing.x;
    const float half = std::floor((avail.x - spacing) * 0.5f);
    const float h = ImGui::GetContentRegionAvail().y - 1;  // a whole child leaves the canvas a scrollbar
    DrawRunColumn(host, m_primary, half, h, "##runA");
    ImGui::SameLine();
    DrawRunColumn(host, m_compare, avail.x - half - spacing, h, "##runB");
}

void PcfgSweepView::DrawRunColumn(ViewHost& host, int index, float width, float height, const char* id) {
    const Shown& s = m_runs[static_cast<size_t>(index)];
    const PcfgRunSpec& spec = s.run->spec;
    ImGui::BeginChild(id, ImVec2(width, height), false);
    const bool compared = m_compare >= 0;
    const std::string tag = !compared ? "" : index == m_primary ? "A  " : "B  ";
    ImGui::TextUnformatted((tag + RunTitle(s)).c_str());
    ImGui::TextDisabled("%s%s", s.stored ? ("run " + s.run->run.id + " \u00B7 ").c_str() : "", RunState(s).c_str());
    const std::vector<double> averages = Averages(s.summaries);
    if (averages.empty()) ImGui::Text("average -");
    else if (averages.size() == 1) ImGui::Text("average %.1f%%", averages[0]);
    else ImGui::Text("average %s%%", FormatMeanSd(averages).c_str());
    if (ImGui::IsItemHovered())
        widgets::Tooltip("the mean of the cells' solve rates, as the paper's tables%s",
                          averages.size() > 1 ? "; \u00B1 the sample sd over the alphabets" : "");
    ImGui::SameLine();
    if (ImGui::SmallButton((std::string("Copy") + id).c_str())) {
        const std::string text = s.summaries.size() > 1 ? FormatPcfgSpreadTable(s.summaries, spec.grid.ks, spec.grid.ws)
                                                        : FormatPcfgTable(s.summaries[0], spec.grid.ks, spec.grid.ws);
        ImGui::SetClipboardText(text.c_str());
        host.SetStatus("copied the table to the clipboard: " + std::to_string(text.size()) + " characters");
    }
    widgets::RecordItem(std::string("pcfg-sweep/copy/") + (index == m_primary ? "A" : "B"));
    if (ImGui::IsItemHovered()) widgets::Tooltip("the table as text, in the layout of `gpm eval pcfg`");

    // Heatmap: k down, w across, the mean over alphabets.
    const size_t rows = spec.grid.ks.size(), cols = spec.grid.ws.size();
    std::vector<double> values(rows * cols, std::numeric_limits<double>::quiet_NaN());
    for (size_t r = 0; r < rows; ++r)
        for (size_t c = 0; c < cols; ++c)
            if (spec.grid.ws[c] < spec.grid.ks[r])
                values[r * cols + c] = MeanOf(CellRates(s.summaries, spec.grid.ks[r], spec.grid.ws[c]));
    widgets::HeatmapSpec heat;
    heat.values = values.data();
    heat.rows = static_cast<int>(rows);
    heat.cols = static_cast<int>(cols);
    heat.v_min = 0;
    heat.v_max = 100;
    for (int k : spec.grid.ks) heat.row_labels.push_back(std::to_string(k));
    for (int w : spec.grid.ws) heat.col_labels.push_back(std::to_string(w));
    heat.row_title = "k";
    heat.col_title = "w";
    heat.scale_label = "solved %";
    heat.format = "%.0f";
    if (m_cell_run == index)
        for (size_t r = 0; r < rows; ++r)
            for (size_t c = 0; c < cols; ++c)
                if (spec.grid.ks[r] == m_cell_k && spec.grid.ws[c] == m_cell_w) {
                    heat.selected_row = static_cast<int>(r);
                    heat.selected_col = static_cast<int>(c);
                }
    const float line = ImGui::GetTextLineHeightWithSpacing();
    const float table_h = line * (static_cast<float>(rows) + 1.6f);  // with its header row
    const float heat_h = std::clamp(ImGui::GetContentRegionAvail().y - table_h - line, line * 6.0f,
                                    line * (1.8f * static_cast<float>(rows) + 3.0f));
    const widgets::HeatmapResult hr = widgets::PlotHeatmap((std::string(id) + "heat").c_str(), ImVec2(-1, heat_h), heat);
    widgets::RecordItem(std::string("pcfg-sweep/heatmap/") + (index == m_primary ? "A" : "B"));
    if (hr.hovered && hr.row >= 0 && hr.col >= 0) {
        const int k = spec.grid.ks[static_cast<size_t>(hr.row)], w = spec.grid.ws[static_cast<size_t>(hr.col)];
        if (w < k && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
            m_cell_run = index;
            m_cell_k = k;
            m_cell_w = w;
            m_cell_task = -1;
        }
    }

    // Table: the same cells as counts (one alphabet) or mean ± sd (several).
    const bool spread = s.summaries.size() > 1;
    const float first_column = ImGui::CalcTextSize("k \\ w").x + 8;
    const float column = (ImGui::GetContentRegionAvail().x - first_column) / static_cast<float>(cols);
    const bool narrow = column < ImGui::CalcTextSize("100\u00B100").x + 2 * ImGui::GetStyle().CellPadding.x;
    const ImGuiTableFlags flags = ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchSame;
    if (cols + 1 > kMaxTableColumns) {
        ImGui::TextDisabled("%zu w values: the table shows at most %d; Copy gives all of it", cols, kMaxTableColumns - 1);
    } else if (ImGui::BeginTable((std::string(id) + "table").c_str(), static_cast<int>(cols) + 1, flags, ImVec2(-1, 0))) {
        ImGui::TableSetupColumn("k \\ w", ImGuiTableColumnFlags_WidthFixed, first_column);
        for (int w : spec.grid.ws) ImGui::TableSetupColumn(std::to_string(w).c_str());
        ImGui::TableHeadersRow();
        for (size_t r = 0; r < rows; ++r) {
            const int k = spec.grid.ks[r];
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::Text("%d", k);
            for (size_t c = 0; c < cols; ++c) {
                const int w = spec.grid.ws[c];
                ImGui::TableNextColumn();
                if (w >= k) {
                    ImGui::TextDisabled("-");
                    continue;
                }
                const std::vector<double> rates = CellRates(s.summaries, k, w);
                if (rates.empty()) {
                    ImGui::TextDisabled("-");
                    continue;
                }
                if (spread) {
                    // "95±8" where it fits, else the mean alone; the tooltip has the decimals.
                    const std::string full = FormatMeanSd(rates);
                    char shown[32];
                    if (narrow) std::snprintf(shown, sizeof shown, "%.0f", MeanOf(rates));
                    else std::snprintf(shown, sizeof shown, "%.0f\u00B1%.0f", MeanOf(rates), SampleSd(rates));
                    ImGui::TextUnformatted(shown);
                    if (ImGui::IsItemHovered())
                        widgets::Tooltip("k %d, w %d: %s%% over %zu alphabets", k, w, full.c_str(), rates.size());
                } else {
                    const PcfgCellSummary* cell = s.summaries[0].Find(k, w);
                    ImGui::Text("%d/%d", cell->correct, cell->tasks);
                    if (ImGui::IsItemHovered())
                        widgets::Tooltip("k %d, w %d: %d of %d solved\n%d could not be decoded, %d model errors%s", k, w,
                                          cell->correct, cell->tasks, cell->decode_errors, cell->model_errors,
                                          cell->no_answer ? ("\n" + std::to_string(cell->no_answer) + " without a program found").c_str() : "");
                }
            }
        }
        ImGui::EndTable();
        widgets::RecordItem(std::string("pcfg-sweep/table/") + (index == m_primary ? "A" : "B"));
        if (spread && ImGui::IsItemHovered() && !ImGui::IsAnyItemHovered())
            widgets::Tooltip(narrow ? "the mean over the alphabets; hover a cell for \u00B1 sd"
                                     : "mean \u00B1 sd over the alphabets");
    }
    ImGui::EndChild();
}

// ---- inspector -------------------------------------------------------------------------

void PcfgSweepView::DrawInspector(ViewHost& host) {
    const ImGuiTreeNodeFlags open = ImGuiTreeNodeFlags_DefaultOpen;
    if (ImGui::CollapsingHeader("Grid", open)) {
        bool changed = false;
        ui::FieldLabel("k values");
        changed |= ImGui::InputText("##ks", &m_ks_edit);
        widgets::RecordItem("pcfg-sweep/ks");
        ui::FieldLabel("w values");
        changed |= ImGui::InputText("##ws", &m_ws_edit);
        widgets::RecordItem("pcfg-sweep/ws");
        if (changed) {
            try {
                std::vector<int> ks = ParsePcfgIntList(m_ks_edit, "k values", 1, 256);
                std::vector<int> ws = ParsePcfgIntList(m_ws_edit, "w values", 0, 255);
                if (ks.size() > kMaxAxisValues || ws.size() > kMaxAxisValues)
                    throw InputError("at most " + std::to_string(kMaxAxisValues) + " values of k and of w");
                if (CellsOf(ks, ws).empty())
                    throw InputError("w values: expected at least one w below a k (a cell needs w < k)");
                m_params.ks = std::move(ks);
                m_params.ws = std::move(ws);
                m_grid_error.clear();
            } catch (const InputError& e) {
                m_grid_error = e.what();  // the last valid grid stays
            }
        }
        if (!m_grid_error.empty()) ui::WrappedText(kRed, m_grid_error);
        ui::IntField("tasks a cell", m_params.tasks_per_cell, 1, kMaxTasksPerCell);
        ui::IntField("examples", m_params.examples, 0, kMaxExamples);
        ui::FieldLabel("seed");
        ImGui::InputScalar("##seed", ImGuiDataType_U64, &m_params.seed);
        if (m_params.seed > static_cast<std::uint64_t>(kMaxSeed)) m_params.seed = static_cast<std::uint64_t>(kMaxSeed);
        widgets::RecordItem("pcfg-sweep/seed");
        const int cells = static_cast<int>(CellsOf(m_params.ks, m_params.ws).size());
        ImGui::TextDisabled("%d cells x %s tasks", cells, WithCommas(m_params.tasks_per_cell).c_str());
    }
    if (ImGui::CollapsingHeader("Alphabet", open)) {
        ui::FieldLabel("alphabet");
        if (ImGui::BeginCombo("##alphabet", PcfgAlphabetTitle(m_params.alphabet))) {
            for (const std::string& name : PcfgViewAlphabets())
                if (ImGui::Selectable(PcfgAlphabetTitle(name), name == m_params.alphabet)) m_params.alphabet = name;
            ImGui::EndCombo();
        }
        widgets::RecordItem("pcfg-sweep/alphabet");
        if (m_params.alphabet == "random") {
            ui::FieldLabel("first seed");
            ImGui::InputScalar("##random_seed", ImGuiDataType_U64, &m_params.random_seed);
            if (m_params.random_seed > static_cast<std::uint64_t>(kMaxSeed))
                m_params.random_seed = static_cast<std::uint64_t>(kMaxSeed);
            ui::IntField("alphabets", m_params.alphabet_count, 1, kPcfgMaxAlphabets);
            ImGui::PushTextWrapPos(0);
            ImGui::TextDisabled("%s; with two or more the tables show mean \u00B1 sd over them (token invariance).",
                                PcfgAlphabetsLabel(PcfgSweepAlphabetSpecs(m_params)).c_str());
            ImGui::PopTextWrapPos();
        }
    }
    if (ImGui::CollapsingHeader("Model", open)) {
        host.DrawModelPanel();
        if (host.CurrentModelSpec().name == PcfgSearchModel::kName) {
            ImGui::PushTextWrapPos(0);
            ImGui::TextDisabled("In a sweep, %s stops after %s search steps a task (not a time budget), so runs repeat "
                                "exactly.",
                                PcfgSearchModel::kName, WithCommas(static_cast<int>(PcfgSearchModel::kSweepSteps)).c_str());
            ImGui::PopTextWrapPos();
        }
    }
}

// ---- prompt pane -----------------------------------------------------------------------

void PcfgSweepView::DrawPromptPane(ViewHost& host) { DrawCellTasks(host); }

void PcfgSweepView::DrawCellTasks(ViewHost& host) {
    if (m_cell_run < 0 || m_cell_run >= static_cast<int>(m_runs.size())) {
        ImGui::TextDisabled("Click a cell of a heatmap to see its tasks, their prompts and the model's answers.");
        return;
    }
    const Shown& s = m_runs[static_cast<size_t>(m_cell_run)];
    if (m_cell_alphabet >= static_cast<int>(s.run->alphabets.size())) m_cell_alphabet = 0;
    // The cell's results, in task order.
    std::vector<std::pair<int, const ResultRecord*>> tasks;
    for (const ResultRecord& r : s.results) {
        const std::optional<PcfgItemId> id = ParsePcfgItemKey(r.item_key);
        if (id && id->alphabet == m_cell_alphabet && id->k == m_cell_k && id->w == m_cell_w) tasks.emplace_back(id->index, &r);
    }
    std::sort(tasks.begin(), tasks.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    int solved = 0;
    for (const auto& t : tasks) solved += t.second->correct.value_or(false);

    ImGui::TextDisabled("CELL");
    ImGui::SameLine();
    ImGui::Text("k %d, w %d: %d of %zu solved by %s", m_cell_k, m_cell_w, solved, tasks.size(), s.run->spec.model.name.c_str());
    if (s.run->alphabets.size() > 1) {
        ImGui::SameLine();
        ImGui::SetNextItemWidth(160);
        std::string current = s.run->spec.alphabets[static_cast<size_t>(m_cell_alphabet)];
        if (ImGui::BeginCombo("##cell_alphabet", current.c_str())) {
            for (size_t a = 0; a < s.run->spec.alphabets.size(); ++a)
                if (ImGui::Selectable(s.run->spec.alphabets[a].c_str(), static_cast<int>(a) == m_cell_alphabet)) {
                    m_cell_alphabet = static_cast<int>(a);
                    m_cell_task = -1;
                }
            ImGui::EndCombo();
        }
    }
    const float height = ImGui::GetContentRegionAvail().y;
    // A narrow pane drops the seed column (the task's side says it) to leave room
    // for the prompt.
    const bool narrow = ImGui::GetContentRegionAvail().x < 520.0f;
    const float list_w = std::clamp(ImGui::GetContentRegionAvail().x * (narrow ? 0.33f : 0.4f), 110.0f, 300.0f);
    ImGui::BeginChild("##cell_tasks", ImVec2(list_w, height), true);
    const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY | ImGuiTableFlags_SizingFixedFit;
    if (ImGui::BeginTable("##cell_task_table", narrow ? 2 : 3, flags)) {
        ImGui::TableSetupScrollFreeze(0, 1);
        ImGui::TableSetupColumn("task");
        if (!narrow) ImGui::TableSetupColumn("seed");
        ImGui::TableSetupColumn("answer", ImGuiTableColumnFlags_WidthStretch);
        ImGui::TableHeadersRow();
        for (const auto& [index, record] : tasks) {
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            const std::string label = std::to_string(index + 1) + "##task" + std::to_string(index);
            if (ImGui::Selectable(label.c_str(), index == m_cell_task, ImGuiSelectableFlags_SpanAllColumns)) m_cell_task = index;
            if (!narrow) {
                ImGui::TableNextColumn();
                ImGui::Text("%llu", static_cast<unsigned long long>(s.run->spec.grid.first_seed + static_cast<std::uint64_t>(index)));
            }
            ImGui::TableNextColumn();
            if (!record->error.empty()) ImGui::TextColored(kRed, "model error");
            else if (record->correct.value_or(false)) ImGui::TextColored(kGreen, "correct");
            else if (record->answer == "null") ImGui::TextColored(kAmber, record->finish_reason == "no_program" ? "no program" : "undecodable");
            else ImGui::TextColored(kRed, "wrong");
        }
        ImGui::EndTable();
    }
    widgets::RecordItem("pcfg-sweep/cell_tasks");
    ImGui::EndChild();
    ImGui::SameLine();
    ImGui::BeginChild("##cell_task", ImVec2(0, height), true);
    const auto chosen = std::find_if(tasks.begin(), tasks.end(), [&](const auto& t) { return t.first == m_cell_task; });
    if (chosen == tasks.end()) {
        ImGui::TextDisabled(tasks.empty() ? "No task of this cell has finished yet." : "Click a task for its prompt and answer.");
        ImGui::EndChild();
        return;
    }
    const std::optional<PcfgTaskResult> r = PcfgTaskResultFromRecord(*s.run, *chosen->second);
    if (!r) {
        ImGui::TextColored(kRed, "this result does not belong to the run's grid");
        ImGui::EndChild();
        return;
    }
    bool good = false;
    const std::string verdict = PcfgVerdict(*r, &good);
    ImGui::TextColored(good ? kGreen : kRed, "%s", verdict.c_str());
    ImGui::SameLine();
    ImGui::TextDisabled("seed %llu", static_cast<unsigned long long>(r->seed));
    const char* open_label = "Open in PCFG view";
    const float open_w = ImGui::CalcTextSize(open_label).x + 2 * ImGui::GetStyle().FramePadding.x;
    const float room = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x - ImGui::GetItemRectMax().x;
    if (room > open_w + 2 * ImGui::GetStyle().ItemSpacing.x) ImGui::SameLine();  // else on a line of its own
    if (ImGui::SmallButton(open_label)) {
        // The PCFG view's own scene fields (PcfgView::LoadState).
        nlohmann::json selection{{"k", r->k}, {"w", r->w}, {"examples", s.run->spec.grid.task.examples}, {"seed", r->seed}};
        const std::string& alphabet = s.run->spec.alphabets[static_cast<size_t>(m_cell_alphabet)];
        if (const auto seed = RandomSeedOf(alphabet); seed && *seed <= static_cast<std::uint64_t>(kMaxSeed)) {
            selection["alphabet"] = "random";
            selection["random_seed"] = *seed;
        } else {
            selection["alphabet"] = alphabet;
        }
        if (!IsPreset(selection["alphabet"].get<std::string>()))
            host.SetError("the PCFG view offers the preset alphabets; this run's is " + alphabet);
        else
            host.OpenView("pcfg", selection);
    }
    widgets::RecordItem("pcfg-sweep/open_task");
    if (ImGui::IsItemHovered()) widgets::Tooltip("this task in the PCFG view: the program as a tree, chips, F5 asks again");
    ImGui::TextDisabled("PROGRAM");
    ui::MonoText(host, r->program);
    ImGui::TextDisabled("PROMPT");
    ImGui::SameLine();
    ui::CopyButton(host, r->prompt, "the prompt");
    ui::MonoText(host, r->prompt);
    ImGui::Separator();
    ImGui::TextDisabled("COMPLETION");
    if (!r->completion.error.empty()) ui::WrappedText(kRed, "model error: " + r->completion.error);
    else if (r->completion.text.empty()) ImGui::TextDisabled("(empty%s)", r->completion.finish_reason == "no_program" ? ": no program found" : "");
    else ui::MonoText(host, r->completion.text);
    ImGui::TextDisabled("finish %s, %s%s", r->completion.finish_reason.empty() ? "-" : r->completion.finish_reason.c_str(),
                        ui::LatencyText(s.run->spec.model.name, r->completion.latency_ms).c_str(),
                        r->completion.cached ? ", from the cache" : "");
    ImGui::EndChild();
}

// ---- scene state -----------------------------------------------------------------------

nlohmann::json PcfgSweepView::SaveState() const {
    nlohmann::json j;
    j["k"] = m_params.ks;
    j["w"] = m_params.ws;
    j["tasks_per_cell"] = m_params.tasks_per_cell;
    j["examples"] = m_params.examples;
    j["seed"] = m_params.seed;
    j["alphabet"] = m_params.alphabet;
    j["random_seed"] = m_params.random_seed;
    j["alphabets"] = m_params.alphabet_count;
    if (!m_scene_runs.empty()) {
        nlohmann::json runs = nlohmann::json::array();
        for (const SceneRun& r : m_scene_runs)
            runs.push_back({{"model", r.model}, {"alphabet", r.alphabet}, {"random_seed", r.random_seed}, {"alphabets", r.alphabet_count}});
        j["runs"] = runs;
        j["compare"] = m_compare_scene_runs;
    }
    if (!m_selected_id.empty()) j["selected"] = m_selected_id;
    if (!m_compared_id.empty()) j["compared"] = m_compared_id;
    if (m_cell_k >= 0) j["cell"] = {{"k", m_cell_k}, {"w", m_cell_w}, {"alphabet", m_cell_alphabet}, {"task", m_cell_task}};
    return j;
}

namespace {

std::vector<int> IntArray(JsonFields& f, const char* key, const std::vector<int>& fallback, int lo, int hi) {
    const nlohmann::json* v = f.Get(key);
    if (!v) return fallback;
    const std::string expected = "expected an array of whole numbers " + std::to_string(lo) + ".." + std::to_string(hi);
    if (!v->is_array() || v->empty()) throw InputError(f.Path(key) + ": " + expected);
    if (v->size() > static_cast<size_t>(kMaxAxisValues))
        throw InputError(f.Path(key) + ": at most " + std::to_string(kMaxAxisValues) + " values");
    std::vector<int> out;
    for (size_t i = 0; i < v->size(); ++i) {
        const auto& item = (*v)[i];
        if (!item.is_number_integer() || item.get<long long>() < lo || item.get<long long>() > hi)
            throw InputError(f.Path(key) + "[" + std::to_string(i) + "]: " + expected);
        const int value = item.get<int>();
        if (std::find(out.begin(), out.end(), value) != out.end())
            throw InputError(f.Path(key) + "[" + std::to_string(i) + "]: " + std::to_string(value) + " is given twice");
        out.push_back(value);
    }
    return out;
}

std::string AlphabetName(JsonFields& f, const std::string& fallback) {
    const std::string name = f.String("alphabet", fallback);
    const auto& names = PcfgViewAlphabets();
    if (std::find(names.begin(), names.end(), name) == names.end())
        throw InputError(f.Path("alphabet") + ": expected digits, spaced-digits, letters, paper or random, got \"" + name + "\"");
    return name;
}

}  // namespace

void PcfgSweepView::LoadState(JsonFields& f) {
    PcfgSweepParams p;
    p.ks = IntArray(f, "k", p.ks, 1, 256);
    p.ws = IntArray(f, "w", p.ws, 0, 255);
    if (CellsOf(p.ks, p.ws).empty())
        throw InputError(f.Path("w") + ": expected at least one w below a k (a cell needs w < k)");
    p.tasks_per_cell = static_cast<int>(f.Integer("tasks_per_cell", p.tasks_per_cell, 1, kMaxTasksPerCell));
    p.examples = static_cast<int>(f.Integer("examples", p.examples, 0, kMaxExamples));
    p.seed = static_cast<std::uint64_t>(f.Integer("seed", 0, 0, kMaxSeed));
    p.alphabet = AlphabetName(f, p.alphabet);
    p.random_seed = static_cast<std::uint64_t>(f.Integer("random_seed", 0, 0, kMaxSeed));
    p.alphabet_count = static_cast<int>(f.Integer("alphabets", 1, 1, kPcfgMaxAlphabets));
    std::vector<SceneRun> scene_runs;
    if (const nlohmann::json* runs = f.Get("runs")) {
        if (!runs->is_array()) throw InputError(f.Path("runs") + ": expected an array of {\"model\": ..., \"alphabet\": ...}");
        for (size_t i = 0; i < runs->size(); ++i) {
            JsonFields r((*runs)[i], f.Path("runs") + "[" + std::to_string(i) + "]");
            SceneRun run;
            run.model = r.String("model", "");
            // A scene runs in place as the window opens: a server would hold it up.
            if (!IsBuiltinModelName(run.model))
                throw InputError(r.Path("model") + ": expected a built-in model (builtin:NAME), got \"" + run.model +
                                 "\"; run server models from the window");
            const std::vector<std::string> known = KnownModelNames();
            if (std::find(known.begin(), known.end(), run.model) == known.end()) {
                std::string names;
                for (const std::string& k : known) names += (names.empty() ? "" : ", ") + k;
                throw InputError(r.Path("model") + ": no built-in model \"" + run.model + "\"; expected one of " + names);
            }
            run.alphabet = AlphabetName(r, "digits");
            run.random_seed = static_cast<std::uint64_t>(r.Integer("random_seed", 0, 0, kMaxSeed));
            run.alphabet_count = static_cast<int>(r.Integer("alphabets", 1, 1, kPcfgMaxAlphabets));
            r.RejectUnknown();
            scene_runs.push_back(run);
        }
    }
    const bool compare = f.Boolean("compare", false);
    const std::string selected = f.String("selected", "");
    const std::string compared = f.String("compared", "");
    int cell_k = -1, cell_w = -1, cell_alphabet = 0, cell_task = -1;
    if (f.Has("cell")) {
        JsonFields c = f.Object("cell");
        cell_k = static_cast<int>(c.Integer("k", 1, 1, 256));
        cell_w = static_cast<int>(c.Integer("w", 0, 0, 255));
        if (cell_w >= cell_k) throw InputError(c.Path("w") + ": expected w below k (" + std::to_string(cell_k) + ")");
        cell_alphabet = static_cast<int>(c.Integer("alphabet", 0, 0, kPcfgMaxAlphabets - 1));
        cell_task = static_cast<int>(c.Integer("task", -1, -1, kMaxTasksPerCell - 1));
        c.RejectUnknown();
    }
    // Nothing above threw: take it all.
    m_params = p;
    m_ks_edit = PcfgIntListText(p.ks);
    m_ws_edit = PcfgIntListText(p.ws);
    m_grid_error.clear();
    m_scene_runs = std::move(scene_runs);
    m_compare_scene_runs = compare;
    m_selected_id = selected;
    m_compared_id = compared;
    m_cell_k = cell_k;
    m_cell_w = cell_w;
    m_cell_alphabet = cell_alphabet;
    m_cell_task = cell_task;
    m_cell_run = -1;
    // A scene with runs shows those; otherwise the store's runs are read on first draw.
    // (LoadState is called on a new view: nothing runs yet.)
    m_runs.clear();
    m_primary = m_compare = -1;
    m_store_loaded = !m_scene_runs.empty();
}

std::string PcfgSweepView::TextToDraw() const {
    std::string text = "\u00B7\u00B1\u2212";
    for (const Shown& s : m_runs) {
        text += s.run->spec.model.name;
        for (const Alphabet& a : s.run->alphabets)
            for (const std::string& t : a.Tokens()) text += t;
    }
    if (m_cell_run >= 0 && m_cell_run < static_cast<int>(m_runs.size()))
        for (const ResultRecord& r : m_runs[static_cast<size_t>(m_cell_run)].results)
            if (ParsePcfgItemKey(r.item_key) && r.test_index == m_cell_task) text += r.completion.substr(0, 4096) + r.error;
    return text + m_grid_error;
}

std::vector<Shortcut> PcfgSweepView::Shortcuts() const {
    return {{"F5, Ctrl+Enter", "run the sweep"},
            {"Ctrl+click a run", "compare it with the run shown (click again to stop comparing)"},
            {"Esc", "cancel the sweep (right-click the run > Resume continues it)"}};
}

}  // namespace gpm
