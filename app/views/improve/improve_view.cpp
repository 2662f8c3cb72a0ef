// What the sequence-improvement views share (see improve_view.h).
//
// Index: context edits | runs and the job | navigator | canvas | inspector | prompt
// pane | scene state
#include "app/views/improve/improve_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <set>

#include <imgui.h>

#include "app/ui/text.h"

#include "app/view_host.h"
#include "app/views/complete_common.h"
#include "app/views/result_origin.h"
#include "app/models/model_chain.h"
#include "tasks/core/error.h"
#include "tasks/model/builtin_models.h"
#include "widgets/context_list_buffer.h"
#include "widgets/item_registry.h"
#include "widgets/tooltip.h"

namespace gpm {

using complete_ui::kAmber;
using complete_ui::kGreen;
using complete_ui::kRed;

namespace {

constexpr long long kMaxSeed = 9007199254740991LL;  // what a scene's JSON number holds exactly
constexpr int kMaxEpisodes = 1000;
constexpr int kMaxTrials = 100;

const ImU32 kModelColour = IM_COL32(86, 168, 255, 255);
const ImU32 kRandomColour = IM_COL32(190, 190, 200, 200);
const ImU32 kRandomShade = IM_COL32(150, 160, 190, 30);

const char* OrderTitle(BufferOrder order) { return BufferOrderName(order); }

}  // namespace

// ---- context edits ---------------------------------------------------------------------

void ImproveContextEdits::ApplyTo(ContextBuffer& buffer) const {
    const int n = buffer.Size();
    if (labels) buffer.SetRewardLabels(*labels);
    if (!manual.empty()) {
        std::vector<int> ids;
        std::vector<bool> seen(static_cast<size_t>(n), false);
        for (int id : manual)
            if (id >= 0 && id < n && !seen[static_cast<size_t>(id)]) {
                ids.push_back(id);
                seen[static_cast<size_t>(id)] = true;
            }
        for (int id = 0; id < n; ++id)
            if (!seen[static_cast<size_t>(id)]) ids.push_back(id);
        buffer.SetManualOrder(ids);
    } else if (order) {
        buffer.SetOrder(*order);
    }
    std::set<int> out(excluded.begin(), excluded.end());
    for (int id = 0; id < n; ++id) buffer.SetIncluded(id, !out.count(id));
}

// ---- runs and the job ------------------------------------------------------------------

std::string ImproveView::Shown::Label() const { return stored ? "run " + run.run.id : "scene run (not stored)"; }

ImproveView::ImproveView(ImproveTask task) : m_task(task) {}

ImproveView::~ImproveView() { m_job.Stop(); }

int ImproveView::RandomEpisodesOfRun() const {
    const ImproveRunSpec spec = m_shown ? m_shown->run.spec : ImproveRunSpec{};
    if (!m_shown) return m_params.random_episodes;
    return spec.random_episodes < 0 ? DefaultRandomEpisodes(spec.environment) : spec.random_episodes;
}

OnlineSettings ImproveView::SettingsOf(int trial) const {
    return ImproveTrialSettings(m_shown ? m_shown->run.spec : ParamsSpec(), trial);
}

const std::vector<EpisodeRecord>& ImproveView::ShownEpisodes() const {
    static const std::vector<EpisodeRecord> none;
    if (!m_shown || m_trial < 0 || m_trial >= static_cast<int>(m_shown->episodes.size())) return none;
    return m_shown->episodes[static_cast<size_t>(m_trial)];
}

std::string ImproveView::Provenance() const {
    if (!m_shown) return "no run yet";
    return m_shown->model + " \u00B7 " + m_shown->Label();
}

std::string ImproveView::StaleReason(ViewHost& host) const {
    if (!m_shown || m_job.Running()) return "";
    const ImproveRunSpec& made = m_shown->run.spec;
    const ImproveRunSpec now = SpecOf(host);
    std::string parts;
    auto differs = [&](const std::string& name, const std::string& then, const std::string& today) {
        if (then != today) parts += (parts.empty() ? "" : ", ") + name + " " + then + " (now " + today + ")";
    };
    auto number = [](double v) {
        char text[32];
        std::snprintf(text, sizeof text, "%g", v);
        return std::string(text);
    };
    auto episodes = [&](const ImproveRunSpec& s) {
        return std::to_string(s.episodes < 0 ? DefaultModelEpisodes(s.environment) : s.episodes);
    };
    auto random = [&](const ImproveRunSpec& s) {
        return std::to_string(s.random_episodes < 0 ? DefaultRandomEpisodes(s.environment) : s.random_episodes);
    };
    differs("model", m_shown->model, now.model.name);
    if (!IsBuiltinModel(now.model)) differs("server", ServerLabel(made.model), ServerLabel(now.model));
    differs("episodes", episodes(made), episodes(now));
    differs("random episodes", random(made), random(now));
    differs("trials", std::to_string(made.trials), std::to_string(now.trials));
    differs("seed", std::to_string(made.seed), std::to_string(now.seed));
    differs("ordering", OrderTitle(made.ordering), OrderTitle(now.ordering));
    differs("labels", made.reward_labels ? "on" : "off", now.reward_labels ? "on" : "off");
    differs("token budget", std::to_string(made.token_budget), std::to_string(now.token_budget));
    differs("temperature", number(made.params.temperature), number(now.params.temperature));
    if (m_task == ImproveTask::CartPole) {
        auto target = [](const CartPoleTargetSettings& t) {
            return t.fixed ? "fixed " + std::to_string(*t.fixed) : "best + " + std::to_string(t.margin);
        };
        differs("target", target(made.cartpole_target), target(now.cartpole_target));
    }
    return parts.empty() ? "" : "ran with " + parts;
}

ImproveRunSpec ImproveView::SpecOf(ViewHost& host) const {
    ImproveRunSpec spec = ParamsSpec();
    spec.model = host.CurrentModelSpec();
    spec.model.name = m_params.model;
    spec.params.temperature = host.PanelModel().temperature;
    spec.params.seed = host.PanelModel().seed;
    return spec;
}

ImproveRunSpec ImproveView::ParamsSpec() const {
    ImproveRunSpec spec;
    spec.environment = m_task;
    spec.model.name = m_params.model;
    spec.episodes = m_params.episodes;
    spec.random_episodes = m_params.random_episodes;
    spec.trials = m_params.trials;
    spec.seed = m_params.seed;
    spec.ordering = m_params.ordering;
    spec.reward_labels = m_params.labels;
    spec.token_budget = m_params.budget;
    spec.cartpole_target = m_params.target;
    return spec;
}

void ImproveView::Start(ViewHost& host) {
    if (m_job.Running()) {
        if (m_job.Paused()) {
            m_job.Resume();
            host.SetStatus(Title() + " " + m_shown->Label() + ": resumed");
        }
        return;
    }
    StartNewRun(host, false);
}

void ImproveView::StartNewRun(ViewHost& host, bool paused) {
    ExperimentStore* store = host.Store();
    if (!store) return;
    Shown shown;
    shown.stored = true;
    shown.model = m_params.model;
    try {
        shown.run = CreateImproveRun(*store, SpecOf(host));
    } catch (const std::exception& e) {
        return host.SetError(std::string("cannot run: ") + e.what());
    }
    Launch(host, std::move(shown), {}, paused, false);
}

void ImproveView::Pause() {
    if (m_job.Running()) m_job.Pause();
}

void ImproveView::Step(ViewHost& host) {
    if (!m_job.Running()) {
        StartNewRun(host, true);
        if (!m_job.Running()) return;
    }
    if (!m_job.Paused()) m_job.Pause();
    m_job.Step();
}

void ImproveView::Stop() { m_job.Cancel(); }

void ImproveView::Launch(ViewHost& host, Shown shown, const std::vector<ResultRecord>& stored, bool paused,
                         bool in_place) {
    std::string error;
    std::unique_ptr<Model> made = complete_ui::MakeModel(host, shown.model, &error);
    if (!made) {
        if (shown.stored) {
            if (ExperimentStore* store = host.Store()) store->SetRunStatus(shown.run.run.id, kRunCancelled);
        }
        return host.SetError("cannot run: " + error);
    }
    std::shared_ptr<Model> model(std::move(made));
    shown.episodes.assign(static_cast<size_t>(shown.run.spec.trials), {});
    try {
        const auto finished = StoredImproveEpisodes(shown.run, stored);
        for (size_t t = 0; t < finished.size(); ++t) shown.episodes[t] = finished[t];
    } catch (const InputError& e) {
        return host.SetError(std::string("cannot resume: ") + e.what());
    }
    shown.status = kRunRunning;
    m_shown = std::move(shown);
    m_trial = std::clamp(m_trial, 0, m_shown->run.spec.trials - 1);
    m_live = Live{};
    m_steps_seen = 0;
    m_prompt_dirty = true;
    OnRunChanged();
    ExperimentStore* store = m_shown->stored ? host.Store() : nullptr;
    auto run = std::make_shared<ImproveRun>(m_shown->run);
    std::shared_ptr<SharedEdits> shared = m_shared;
    {
        std::lock_guard lock(shared->mutex);
        shared->trial = m_trial;
    }
    int done = 0;
    for (const auto& t : m_shown->episodes) done += static_cast<int>(t.size());
    const bool emit_steps = !in_place;
    const std::string name = Title() + " " + m_shown->Label();
    m_job.Start({.name = name, .total = run->Total(), .model = model, .start_paused = paused, .in_place = in_place},
                [run, model, store, stored, shared, emit_steps, done](Job<ImproveJobUpdate>::Context& job) {
                    job.SetProgress(done);
                    std::vector<int> applied(static_cast<size_t>(run->spec.trials), 0), applied_size = applied;
                    ImproveControl control;
                    control.cancel = &job.CancelFlag();
                    control.before_step = [&](int trial, OnlineLoop& loop) {
                        if (!job.WaitToStep()) return false;
                        std::lock_guard lock(shared->mutex);
                        const size_t t = static_cast<size_t>(trial);
                        const int size = loop.Buffer().Size();
                        // New edits, or entries added since edits were made (a manual
                        // order and the exclusions still hold for them).
                        if (shared->trial == trial && (shared->version != applied[t] ||
                                                       (shared->edits.Any() && size != applied_size[t]))) {
                            shared->edits.ApplyTo(loop.MutableBuffer());
                            applied[t] = shared->version;
                            applied_size[t] = size;
                        }
                        return true;
                    };
                    control.on_step = [&](int trial, const OnlineLoop& loop) {
                        if (!emit_steps || !loop.InEpisode()) return;
                        ImproveJobUpdate u;
                        u.trial = trial;
                        u.episode_index = loop.EpisodeIndex();
                        u.random = loop.Current().random;
                        u.partial = loop.Partial();
                        u.partial_return = loop.PartialReturn();
                        u.target = loop.Current().target;
                        job.Emit(std::move(u));
                    };
                    control.on_episode = [&](const ImproveEpisodeEvent& e) {
                        ImproveJobUpdate u;
                        u.trial = e.trial;
                        u.episode_end = true;
                        u.episode = *e.episode;
                        u.episode_index = e.episode->index;
                        u.done = e.progress->done;
                        job.Emit(std::move(u));
                        job.SetProgress(e.progress->done);
                    };
                    RunImproveTrials(*run, *model, store, control, stored);
                });
    if (m_shown->stored)
        host.SetStatus(name + ": " + std::to_string(run->Total()) + " episodes with " + m_shown->model +
                       (store ? ", stored in " + store->Path() : std::string()));
    Poll(host);
}

void ImproveView::Poll(ViewHost& host) {
    Job<ImproveJobUpdate>::Update update = m_job.Poll();
    if (!m_shown) return;
    for (ImproveJobUpdate& u : update.results) {
        if (u.trial < 0 || u.trial >= static_cast<int>(m_shown->episodes.size())) continue;
        if (u.episode_end) {
            m_shown->episodes[static_cast<size_t>(u.trial)].push_back(std::move(u.episode));
            if (u.trial == m_trial) {
                m_live.on = false;
                m_prompt_dirty = true;
            }
            continue;
        }
        ++m_steps_seen;
        if (u.trial != m_trial) continue;
        m_live.on = true;
        m_live.episode = u.episode_index;
        m_live.random = u.random;
        m_live.partial = std::move(u.partial);
        m_live.ret = u.partial_return;
        m_live.target = u.target;
        m_prompt_dirty = true;
    }
    if (!update.results.empty()) OnRunChanged();
    if (update.finished) {
        int done = 0;
        for (const auto& t : m_shown->episodes) done += static_cast<int>(t.size());
        m_shown->status = done >= m_shown->run.Total() ? kRunFinished : kRunCancelled;
        m_live.on = false;
        m_prompt_dirty = true;
        if (!update.failure.empty()) host.SetError(Title() + " " + m_shown->Label() + " stopped: " + update.failure);
        if (m_shown->stored) {
            std::string status = Title() + " " + m_shown->Label() + " (" + m_shown->model + "): " + m_shown->status +
                                 ", " + std::to_string(done) + " of " + std::to_string(m_shown->run.Total()) + " episodes";
            if (m_shown->status == kRunCancelled) status += " (the navigator's Resume continues it)";
            if (m_edits.Any()) status += "; the context was edited by hand, which a resume does not repeat";
            host.SetStatus(status);
            m_store_loaded = false;
        }
        if (m_shown->status == kRunFinished) m_history.push_back(*m_shown);
        OnRunChanged();
    }
}

namespace {
// A "compare" entry: an ordering name, or "no-labels" (ascending without labels).
bool ParseCondition(const std::string& name, BufferOrder& order, bool& labels) {
    if (name == "no-labels") {
        order = BufferOrder::Ascending;
        labels = false;
        return true;
    }
    const std::optional<BufferOrder> o = ParseBufferOrder(name);
    if (!o || *o == BufferOrder::Manual) return false;
    order = *o;
    labels = true;
    return true;
}
}  // namespace

void ImproveView::RunSceneRun(ViewHost& host) {
    const ImproveViewParams kept = m_params;
    for (const std::string& condition : m_scene_compare) {
        ParseCondition(condition, m_params.ordering, m_params.labels);
        Shown shown;
        shown.model = m_params.model;
        try {
            shown.run = PlanImproveRun(SpecOf(host));
        } catch (const InputError& e) {
            m_params = kept;
            return host.SetError("scene: " + Name() + ".compare: " + e.what());
        }
        Launch(host, std::move(shown), {}, false, true);
    }
    m_params = kept;
    Shown shown;
    shown.stored = false;
    shown.model = m_params.model;
    try {
        shown.run = PlanImproveRun(SpecOf(host));
    } catch (const InputError& e) {
        return host.SetError("scene: " + Name() + ": " + e.what());
    }
    Launch(host, std::move(shown), {}, false, true);
}

void ImproveView::OnSceneOpened(ViewHost& host) {
    if (!m_open_stored.empty()) {
        OpenStored(host, m_open_stored);
        return;
    }
    if (m_run_on_open) RunSceneRun(host);
}

void ImproveView::ReloadStored(ViewHost& host) {
    m_store_loaded = true;
    m_stored_runs.clear();
    ExperimentStore* store = host.Store();
    if (!store) return;
    try {
        for (RunListing& r : ListImproveRuns(*store))
            if (r.run.split == ImproveTaskName(m_task)) m_stored_runs.push_back(std::move(r));
    } catch (const StoreError& e) {
        host.SetError(std::string("cannot read the improve runs: ") + e.what());
    }
}

void ImproveView::OpenStored(ViewHost& host, const std::string& id) {
    if (m_job.Running()) return host.SetError("a run is running: stop it first (Esc)");
    ExperimentStore* store = host.Store();
    if (!store) return;
    try {
        const std::optional<RunRecord> record = store->FindRun(id, kImproveFamily);
        if (!record) return host.SetError("no improve run \"" + id + "\" in " + store->Path());
        Shown shown;
        shown.run = ReopenImproveRun(*record);
        if (shown.run.spec.environment != m_task)
            return host.SetError("run " + record->id + " is a " + ImproveTaskName(shown.run.spec.environment) + " run");
        shown.stored = true;
        shown.model = record->model;
        shown.status = record->status == kRunFinished ? kRunFinished : kRunCancelled;
        const std::vector<ResultRecord> results = store->Results(record->id);
        const auto finished = StoredImproveEpisodes(shown.run, results);
        shown.episodes.assign(finished.begin(), finished.end());
        m_shown = std::move(shown);
        m_trial = std::clamp(m_trial, 0, m_shown->run.spec.trials - 1);
        m_live = Live{};
        m_prompt_dirty = true;
        OnRunChanged();
    } catch (const std::exception& e) {
        host.SetError(std::string("cannot show run ") + id + ": " + e.what());
    }
}

const std::vector<std::vector<int>>& ImproveView::RandomBaseline() {
    const int trials = m_shown ? m_shown->run.spec.trials : m_params.trials;
    const int total = m_shown ? m_shown->run.EpisodesPerTrial() : m_params.random_episodes + m_params.episodes;
    const std::uint64_t seed = m_shown ? m_shown->run.spec.seed : m_params.seed;
    const std::string key = std::to_string(trials) + "/" + std::to_string(total) + "/" + std::to_string(seed);
    if (key == m_baseline_key) return m_baseline;
    m_baseline_key = key;
    m_baseline.clear();
    if (m_task == ImproveTask::MarkerInCup) return m_baseline;  // no actions to take at random
    for (int t = 0; t < std::min(trials, 20); ++t) {
        OnlineSettings s = SettingsOf(t);
        s.seed = seed;
        s.random_episodes = total;
        s.model_episodes = 0;
        OnlineLoop loop(s, nullptr);
        loop.Run();
        std::vector<int> returns;
        for (const EpisodeRecord& e : loop.Finished()) returns.push_back(e.ret);
        m_baseline.push_back(std::move(returns));
    }
    return m_baseline;
}

// ---- navigator -------------------------------------------------------------------------

void ImproveView::DrawNavigator(ViewHost& host) {
    ImGui::TextDisabled("RUNS (%s)", ImproveTaskName(m_task));
    if (m_shown && !m_shown->stored) {
        ui::FittedSelectable("\u25B6 " + m_shown->Label(), "scene-run", true);
        ImGui::TextDisabled("  %s", m_shown->model.c_str());
        return;  // a scene's: the store is not read, so the snapshot does not depend on it
    }
    if (!m_store_loaded) ReloadStored(host);
    if (ImGui::SmallButton("Reload")) ReloadStored(host);
    widgets::RecordItem(Name() + "/reload");
    if (m_stored_runs.empty()) ImGui::TextDisabled("none stored yet: Start (F5)");
    for (const RunListing& r : m_stored_runs) {
        const bool selected = m_shown && m_shown->stored && m_shown->run.run.id == r.run.id;
        const std::string label = "run " + r.run.id + "  " + r.run.model + "  " + r.run.status;
        if (ui::FittedSelectable(label, r.run.id, selected)) OpenStored(host, r.run.id);
        if (ImGui::BeginPopupContextItem(("##run" + r.run.id).c_str())) {
            if (r.run.status != kRunFinished && ImGui::MenuItem("Resume")) {
                OpenStored(host, r.run.id);
                if (m_shown && m_shown->run.run.id == r.run.id) {
                    ExperimentStore* store = host.Store();
                    if (store) {
                        Shown shown = *m_shown;
                        Launch(host, std::move(shown), store->Results(r.run.id), false, false);
                    }
                }
            }
            ImGui::EndPopup();
        }
    }
}

// ---- canvas ----------------------------------------------------------------------------

void ImproveView::DrawRunControls(ViewHost& host) {
    const bool running = m_job.Running();
    const bool paused = running && m_job.Paused();
    if (ImGui::Button(running && paused ? "Resume" : "Start (F5)")) Start(host);
    widgets::RecordItem(Name() + "/start");
    ImGui::SameLine();
    ImGui::BeginDisabled(!running || paused);
    if (ImGui::Button("Pause")) Pause();
    ImGui::EndDisabled();
    widgets::RecordItem(Name() + "/pause");
    ImGui::SameLine();
    ImGui::BeginDisabled(running && !paused);
    if (ImGui::Button("Step")) Step(host);
    ImGui::EndDisabled();
    widgets::RecordItem(Name() + "/step");
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
        widgets::Tooltip("one environment step (from idle: starts the run paused)");
    ImGui::SameLine();
    ImGui::BeginDisabled(!running);
    if (ImGui::Button("Stop (Esc)")) Stop();
    ImGui::EndDisabled();
    widgets::RecordItem(Name() + "/stop");
    if (m_shown) {
        const float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
        if (right - ImGui::GetItemRectMax().x >= 150.0f) ImGui::SameLine();
        const int total = m_shown->run.Total();
        int done = 0;
        for (const auto& t : m_shown->episodes) done += static_cast<int>(t.size());
        char label[96];
        std::snprintf(label, sizeof label, "%d / %d episodes%s", done, total, paused ? " (paused)" : "");
        ImGui::ProgressBar(total > 0 ? static_cast<float>(done) / static_cast<float>(total) : 0.0f, ImVec2(-1, 0), label);
        widgets::RecordItem(Name() + "/progress");
    }
}

void ImproveView::DrawCanvas(ViewHost& host) {
    Poll(host);
    std::string detail = Provenance();
    if (m_shown) detail += " \u00B7 " + std::string(OrderTitle(m_shown->run.spec.ordering)) +
                           (m_shown->run.spec.reward_labels ? ", labels" : ", no labels") + " \u00B7 " + m_shown->status;
    ui::HeaderLine(Title(), detail, 0.0f);
    DrawRunControls(host);
    DrawStaleNote(StaleReason(host), "Start (F5) runs the inspector's settings", Name() + "/stale");
    // The live episode, or the last one.
    const std::vector<EpisodeRecord>& episodes = ShownEpisodes();
    if (m_live.on) {
        ImGui::TextColored(m_live.random ? kAmber : kGreen, "trial %d, episode %d (%s): return so far %d%s", m_trial,
                           m_live.episode, m_live.random ? "random" : "model", m_live.ret,
                           m_live.random ? "" : (", target " + std::to_string(m_live.target)).c_str());
    } else if (!episodes.empty()) {
        const EpisodeRecord& e = episodes.back();
        ImGui::TextDisabled("trial %d: %zu episodes, the last (%d, %s) returned %d%s", m_trial, episodes.size(), e.index,
                            e.random ? "random" : "model", e.ret,
                            e.invalid_answers ? (", " + std::to_string(e.invalid_answers) + " invalid answers").c_str() : "");
    } else {
        ImGui::TextDisabled("not run yet: Start (F5) runs %s for %d + %d episodes", m_params.model.c_str(),
                            m_params.random_episodes, m_params.episodes);
    }
    widgets::RecordItem(Name() + "/live");
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    // The picture on top, the plots under it side by side (stacked when narrow).
    const float picture_h = std::max(110.0f, avail.y * 0.40f);
    ImGui::BeginChild("##improve_picture", ImVec2(0, picture_h), false, ImGuiWindowFlags_NoScrollbar);
    DrawEnvironment(host, ImGui::GetContentRegionAvail());
    ImGui::EndChild();
    const ImVec2 rest = ImGui::GetContentRegionAvail();
    const bool side = rest.x >= 520.0f;
    const float plot_w = side ? (rest.x - ImGui::GetStyle().ItemSpacing.x) * 0.5f : rest.x;
    // A small window scrolls the canvas rather than squeezing the plots away.
    const float plot_h = std::max(150.0f, side ? rest.y : (rest.y - ImGui::GetStyle().ItemSpacing.y) * 0.5f);
    ImGui::BeginChild("##improve_returns", ImVec2(plot_w, plot_h), false, ImGuiWindowFlags_NoScrollbar);
    DrawReturnsPlot(ImGui::GetContentRegionAvail());
    ImGui::EndChild();
    if (side) ImGui::SameLine();
    ImGui::BeginChild("##improve_extra", ImVec2(plot_w, plot_h), false, ImGuiWindowFlags_NoScrollbar);
    DrawExtraPlot(host, ImGui::GetContentRegionAvail());
    ImGui::EndChild();
}

void ImproveView::DrawReturnsPlot(ImVec2 size) {
    const std::vector<EpisodeRecord>& episodes = ShownEpisodes();
    ImGui::TextDisabled("RETURN PER EPISODE");
    widgets::RecordItem(Name() + "/returns");
    if (m_shown) {
        ImGui::SameLine();
        ImGui::TextDisabled("%s, trial %d", m_shown->model.c_str(), m_trial);
    }
    std::vector<double> model_y, random_y, mean_y;
    model_y.clear();
    for (const EpisodeRecord& e : episodes) model_y.push_back(e.ret);
    const auto& baseline = RandomBaseline();
    random_y.clear();
    if (m_trial < static_cast<int>(baseline.size()))
        for (int r : baseline[static_cast<size_t>(m_trial)]) random_y.push_back(r);
    // The mean over trials, when there are several.
    mean_y.clear();
    if (m_shown && m_shown->episodes.size() > 1) {
        for (size_t i = 0;; ++i) {
            double sum = 0;
            int n = 0;
            for (const auto& t : m_shown->episodes)
                if (t.size() > i) sum += t[i].ret, ++n;
            if (n == 0) break;
            mean_y.push_back(sum / n);
        }
    }
    widgets::PlotOptions options;
    options.x_label = "episode";
    options.y_label = "return";
    options.fit_y_min = 0;
    if (!widgets::BeginPlot("##returns", ImVec2(size.x, size.y - ImGui::GetTextLineHeightWithSpacing()), m_returns_plot, options))
        return;
    const int random = RandomEpisodesOfRun();
    if (random > 0) widgets::PlotShadedX(-0.5, random - 0.5, "random phase", kRandomShade);
    widgets::PlotStyle rs;
    rs.colour = kRandomColour;
    rs.line = widgets::PlotLineStyle::Dashed;
    rs.thickness = 1.0f;
    if (!random_y.empty()) widgets::PlotLine("random agent", random_y.data(), static_cast<int>(random_y.size()), 0, 1, rs);
    widgets::PlotStyle ms;
    ms.colour = kModelColour;
    if (!mean_y.empty()) {
        widgets::PlotStyle mean = ms;
        mean.colour = IM_COL32(255, 168, 64, 255);
        widgets::PlotLine("mean over trials", mean_y.data(), static_cast<int>(mean_y.size()), 0, 1, mean);
    }
    if (!model_y.empty()) {
        const std::string label = m_shown ? m_shown->model : std::string("model");
        widgets::PlotLine(label.c_str(), model_y.data(), static_cast<int>(model_y.size()), 0, 1, ms);
    }
    widgets::EndPlot();
}

// ---- inspector -------------------------------------------------------------------------

void ImproveView::DrawInspector(ViewHost& host) {
    const ImGuiTreeNodeFlags open = ImGuiTreeNodeFlags_DefaultOpen;
    const bool running = m_job.Running();
    if (ImGui::CollapsingHeader("Environment", open)) DrawEnvironmentInspector(host);
    if (ImGui::CollapsingHeader("Run", open)) {
        ImGui::BeginDisabled(running);
        ui::ModelPicker(host, Name().c_str(), m_params.model);
        if (m_task != ImproveTask::MarkerInCup)
            ui::IntField("random episodes", m_params.random_episodes, 0, kMaxEpisodes);
        ui::IntField("model episodes", m_params.episodes, 0, kMaxEpisodes);
        ui::IntField("trials", m_params.trials, 1, kMaxTrials);
        int seed = static_cast<int>(std::min<std::uint64_t>(m_params.seed, 2147483647u));
        if (ui::IntField("seed", seed, 0, 2147483647)) m_params.seed = static_cast<std::uint64_t>(seed);
        ui::FieldLabel("ordering");
        if (ImGui::BeginCombo("##ordering", BufferOrderName(m_params.ordering))) {
            for (BufferOrder o : {BufferOrder::Ascending, BufferOrder::Descending, BufferOrder::Random, BufferOrder::Collected})
                if (ImGui::Selectable(BufferOrderName(o), o == m_params.ordering)) m_params.ordering = o;
            ImGui::EndCombo();
        }
        widgets::RecordItem(Name() + "/ordering");
        ImGui::Checkbox("reward labels (\"NN: \")", &m_params.labels);
        widgets::RecordItem(Name() + "/labels");
        ui::IntField("token budget", m_params.budget, 16, 1 << 20);
        ImGui::EndDisabled();
        if (running) ImGui::TextDisabled("settings are the run's while it runs");
        if (m_params.trials > 1 && m_task != ImproveTask::MarkerInCup)
            ImGui::TextDisabled("the canvas shows trial %d (prompt pane: Trial)", m_trial);
    }
    if (ImGui::CollapsingHeader("Model panel")) host.DrawModelPanel();
}

// ---- prompt pane -----------------------------------------------------------------------

void ImproveView::EditsChanged() {
    ++m_edit_version;
    std::lock_guard lock(m_shared->mutex);
    m_shared->edits = m_edits;
    m_shared->trial = m_trial;
    ++m_shared->version;
}

void ImproveView::RefreshPrompt() {
    const std::vector<EpisodeRecord>& episodes = ShownEpisodes();
    const std::string run_key = m_shown ? m_shown->run.run.id + "/" + std::to_string(m_shown->run.spec.seed) +
                                              BufferOrderName(m_shown->run.spec.ordering) +
                                              std::to_string(m_shown->run.spec.reward_labels)
                                        : "";
    const int n = static_cast<int>(episodes.size());
    if (!m_mirror || m_mirror_episodes != n || m_mirror_trial != m_trial || m_mirror_run != run_key ||
        m_mirror_edits != m_edit_version) {
        try {
            m_mirror = episodes.empty() ? OnlineLoop(SettingsOf(m_trial), nullptr)
                                        : OnlineLoop::Resume(SettingsOf(m_trial), nullptr, episodes);
            m_edits.ApplyTo(m_mirror->MutableBuffer());
        } catch (const InputError&) {
            m_mirror.reset();
        }
        m_mirror_episodes = n;
        m_mirror_trial = m_trial;
        m_mirror_run = run_key;
        m_mirror_edits = m_edit_version;
        m_prompt_dirty = true;
    }
    if (!m_prompt_dirty || !m_mirror) return;
    m_prompt_dirty = false;
    // The query: the live episode's partial trajectory, else the start of the next one,
    // as the loop will make it.
    Trajectory partial;
    int target = 0;
    const ContextBuffer& buffer = m_mirror->Buffer();
    const OnlineSettings s = SettingsOf(m_trial);
    if (m_live.on && m_live.episode == n) {
        partial = m_live.partial;
        target = m_live.random ? CartPoleTargetReturn(buffer.BestReturn(), s.cartpole_target) : m_live.target;
    } else {
        partial.dims = StateDims(m_task);
        Rng rng = EpisodeRng(s.seed, m_trial, n);
        switch (m_task) {
            case ImproveTask::CartPole: {
                CartPole pole;
                pole.Reset(rng);
                partial.states = {pole.Observe().angle, pole.Observe().velocity};
                target = CartPoleTargetReturn(buffer.BestReturn(), s.cartpole_target);
                break;
            }
            case ImproveTask::Grid:
                partial.states = {GridWorld::kStart.x, GridWorld::kStart.y};
                target = GridTargetReturn(buffer.BestReturn(), rng);
                break;
            case ImproveTask::MarkerInCup:
                partial.states = {kMarkerStart.x, kMarkerStart.y, kMarkerStart.z};
                target = MarkerTargetReturn();
                break;
        }
    }
    m_prompt_stats = m_mirror->MutableBuffer().BuildPrompt(m_prompt, partial, target);
}

const std::string& ImproveView::Prompt() {
    RefreshPrompt();
    return m_prompt;
}

const std::vector<int>& ImproveView::PromptLayout() {
    RefreshPrompt();
    static const std::vector<int> none;
    return m_mirror ? m_mirror->Buffer().Layout() : none;
}

void ImproveView::DrawPromptPane(ViewHost& host) {
    Poll(host);
    RefreshPrompt();
    const float width = ImGui::GetContentRegionAvail().x;
    const float height = ImGui::GetContentRegionAvail().y;
    ImGui::BeginChild("##improve_context", ImVec2(std::max(200.0f, width * 0.45f), height), false);
    ImGui::TextDisabled("CONTEXT");
    if (m_shown && m_shown->run.spec.trials > 1) {
        ImGui::SameLine();
        ImGui::SetNextItemWidth(90);
        int trial = m_trial;
        if (ImGui::InputInt("trial##improve_trial", &trial)) {
            m_trial = std::clamp(trial, 0, m_shown->run.spec.trials - 1);
            m_live.on = false;
            EditsChanged();
            OnRunChanged();
        }
        widgets::RecordItem(Name() + "/trial");
    }
    if (m_mirror) {
        ContextBuffer& buffer = m_mirror->MutableBuffer();
        const std::vector<widgets::ContextEntry> entries = widgets::ContextEntriesOf(buffer);
        const widgets::ContextListOptions options = widgets::ContextOptionsOf(buffer, m_prompt_stats.Tokens());
        const widgets::ContextEdit edit = widgets::ContextList("context", entries, m_list_state, options);
        if (edit.Any() && widgets::ApplyContextEdit(buffer, edit, m_params.seed + static_cast<std::uint64_t>(m_edit_version) + 1)) {
            // The buffer's state, as edits the worker can apply to its own buffer.
            ImproveContextEdits edits;
            edits.labels = buffer.RewardLabels();
            edits.order = buffer.Order();
            if (buffer.Order() == BufferOrder::Manual) edits.manual = buffer.ManualOrder();
            for (const BufferEntryInfo& info : buffer.Infos())
                if (!info.included) edits.excluded.push_back(info.id);
            m_edits = edits;
            EditsChanged();
            m_mirror_edits = m_edit_version;  // the mirror has them already
            m_prompt_dirty = true;
            RefreshPrompt();
        }
    }
    ImGui::EndChild();
    ImGui::SameLine();
    ImGui::BeginChild("##improve_prompt", ImVec2(0, height), false);
    ImGui::TextDisabled("NEXT PROMPT");
    ImGui::SameLine();
    ui::CopyButton(host, m_prompt, "the next prompt");
    widgets::RecordItem(Name() + "/copy");
    ImGui::SameLine();
    const int random = RandomEpisodesOfRun();
    const bool random_phase = static_cast<int>(ShownEpisodes().size()) < random;
    ImGui::TextDisabled("%d tokens, %s%s", m_prompt_stats.Tokens(), m_shown ? m_shown->model.c_str() : m_params.model.c_str(),
                        random_phase ? " (sent once the random phase ends)" : "");
    ImGui::BeginChild("##improve_prompt_text", ImVec2(0, 0), true);
    ui::MonoText(host, m_prompt);
    widgets::RecordItem(Name() + "/prompt");
    ImGui::EndChild();
    ImGui::EndChild();
}

// ---- scene state -----------------------------------------------------------------------

nlohmann::json ImproveView::SaveState() const {
    nlohmann::json j;
    j["model"] = m_params.model;
    j["episodes"] = m_params.episodes;
    j["random_episodes"] = m_params.random_episodes;
    j["trials"] = m_params.trials;
    j["seed"] = m_params.seed;
    j["ordering"] = BufferOrderName(m_params.ordering);
    j["labels"] = m_params.labels;
    j["budget"] = m_params.budget;
    j["trial"] = m_trial;
    j["run"] = m_run_on_open;
    if (!m_open_stored.empty()) j["stored_run"] = m_open_stored;
    if (!m_scene_compare.empty()) j["compare"] = m_scene_compare;
    SaveExtra(j);
    return j;
}

void ImproveView::LoadState(JsonFields& f) {
    ImproveViewParams p = m_params;
    p.model = f.String("model", p.model);
    if (!IsBuiltinModelName(p.model) && p.model.rfind("openai:", 0) != 0)
        throw InputError(f.Path("model") + ": expected builtin:NAME or openai:MODEL, got \"" + p.model + "\"");
    p.episodes = static_cast<int>(f.Integer("episodes", p.episodes, 0, kMaxEpisodes));
    p.random_episodes = static_cast<int>(f.Integer("random_episodes", p.random_episodes, 0, kMaxEpisodes));
    if (p.episodes + p.random_episodes < 1)
        throw InputError(f.Path("episodes") + ": a trial needs at least one episode (random_episodes + episodes)");
    p.trials = static_cast<int>(f.Integer("trials", p.trials, 1, kMaxTrials));
    p.seed = static_cast<std::uint64_t>(f.Integer("seed", static_cast<long long>(p.seed), 0, kMaxSeed));
    const std::string ordering = f.String("ordering", BufferOrderName(p.ordering));
    const std::optional<BufferOrder> order = ParseBufferOrder(ordering);
    if (!order || *order == BufferOrder::Manual)
        throw InputError(f.Path("ordering") + ": expected ascending, descending, random or collected, got \"" + ordering + "\"");
    p.ordering = *order;
    p.labels = f.Boolean("labels", p.labels);
    p.budget = static_cast<int>(f.Integer("budget", p.budget, 16, 1 << 20));
    const int trial = static_cast<int>(f.Integer("trial", 0, 0, kMaxTrials - 1));
    if (trial >= p.trials)
        throw InputError(f.Path("trial") + ": expected a trial below trials (" + std::to_string(p.trials) + "), got " +
                         std::to_string(trial));
    const bool run = f.Boolean("run", false);
    const std::string stored = f.String("stored_run", "");
    if (run && !stored.empty()) throw InputError(f.Path("stored_run") + ": a scene either runs (\"run\") or shows a stored run");
    std::vector<std::string> compare;
    if (const nlohmann::json* c = f.Get("compare")) {
        if (!c->is_array()) throw InputError(f.Path("compare") + ": expected an array of orderings, got " + JsonTypeName(*c));
        for (const nlohmann::json& item : *c) {
            BufferOrder o;
            bool l;
            if (!item.is_string() || !ParseCondition(item.get<std::string>(), o, l))
                throw InputError(f.Path("compare") + ": expected ascending, descending, random, collected or no-labels, got " +
                                 item.dump());
            compare.push_back(item.get<std::string>());
        }
        if (!compare.empty() && !run) throw InputError(f.Path("compare") + ": needs \"run\": true");
    }
    std::function<void()> extra = ReadExtra(f);
    // Nothing above threw: take it all.
    m_job.Stop();
    m_job.Poll();
    m_params = p;
    m_trial = trial;
    m_run_on_open = run;
    m_scene_compare = compare;
    m_history.clear();
    m_open_stored = stored;
    m_shown.reset();
    m_live = Live{};
    m_edits = ImproveContextEdits{};
    EditsChanged();
    m_prompt_dirty = true;
    extra();
    OnRunChanged();
}

std::string ImproveView::TextToDraw() const {
    std::string text = "\u00B7\u25B6\u00B1";
    text += Provenance() + m_params.model;
    return text;
}

}  // namespace gpm
