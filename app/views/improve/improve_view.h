#pragma once
// The sequence-improvement views ("cartpole", "grid", "marker"): one online loop of
// the paper (tasks/improve/online_loop.h) run for a model, episode by episode, as a
// stored run (app/sweep/improve_run.h). What the three share lives here:
//
//   - the run controls: Start (F5), Pause, Step (one environment step; from idle it
//     starts the run paused), Stop (Esc); the live episode's return and progress.
//     The loop runs as a Job on a worker; pause and single step go through
//     Job::Pause/Step and Context::WaitToStep, called before every environment step
//     (ImproveControl::before_step). Every finished episode is stored the moment it
//     ends. A scene's run ("run": true) runs in place and is stored nowhere, so that
//     snapshots are deterministic.
//   - the prompt pane: the context ordering editor (widgets/context_list.h) over the
//     shown trial's buffer beside the exact prompt the loop sends next. An edit
//     (drag, include box, sort, labels) changes the prompt shown at once and reaches
//     the running loop before its next step (edits are not part of what a resume
//     rebuilds; the status line says so).
//   - the returns plot: return per episode with the random phase shaded, against a
//     purely random agent over as many episodes (the same seeds), mean over trials.
//
// Each environment adds its picture (ImproveView::DrawEnvironment) and its own plot
// (DrawExtraPlot): cartpole_view.cpp, grid_view.cpp, marker_view.cpp. Every result
// shown names the model and the run it came from.
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "app/jobs/job.h"
#include "app/sweep/improve_run.h"
#include "app/view.h"
#include "tasks/improve/online_loop.h"
#include "widgets/context_list.h"
#include "widgets/marker_draw.h"
#include "widgets/plot.h"

namespace gpm {

// What the inspector edits; a run's spec is made of it (ImproveSpecOf).
struct ImproveViewParams {
    std::string model = "builtin:nearest";
    int episodes = 20;         // model episodes per trial
    int random_episodes = 20;  // exploration episodes first
    int trials = 1;
    std::uint64_t seed = 0;
    BufferOrder ordering = BufferOrder::Ascending;
    bool labels = true;
    int budget = kPaperTokenBudget;
    CartPoleTargetSettings target;  // CartPole only
    bool operator==(const ImproveViewParams&) const = default;
};

// The context edits of the prompt pane, as they are applied to a loop's buffer.
struct ImproveContextEdits {
    std::optional<BufferOrder> order;   // a sort button; Manual with `manual`
    std::vector<int> manual;            // ids top to bottom (a drag or Shuffle)
    std::vector<int> excluded;          // include boxes unticked
    std::optional<bool> labels;         // the labels toggle
    bool Any() const { return order || !manual.empty() || !excluded.empty() || labels; }
    // Applies them to `buffer`: a manual order is completed with the entries added
    // since (at the end) and drops ids the buffer does not hold.
    void ApplyTo(ContextBuffer& buffer) const;
};

// One update of the worker: a step of the loop or a finished episode.
struct ImproveJobUpdate {
    int trial = 0;
    bool episode_end = false;
    EpisodeRecord episode;     // episode_end: the finished episode
    int episode_index = 0;     // a step: the episode running
    bool random = false;
    Trajectory partial;        // a step: the trajectory so far
    int partial_return = 0;
    int target = 0;
    int done = 0;              // episodes finished, all trials
};

class ImproveView : public View {
public:
    ~ImproveView() override;

    void DrawNavigator(ViewHost& host) override;
    void DrawCanvas(ViewHost& host) override;
    void DrawInspector(ViewHost& host) override;
    void DrawPromptPane(ViewHost& host) override;

    nlohmann::json SaveState() const override;
    void LoadState(JsonFields& fields) override;
    void OnSceneOpened(ViewHost& host) override;
    std::string TextToDraw() const override;
    void Predict(ViewHost& host) override { Start(host); }
    void CancelRunning() override { Stop(); }
    std::string OwnModel() const override { return m_params.model; }
    std::vector<Shortcut> Shortcuts() const override {
        return {{"F5, Ctrl+Enter", "start the run"}, {"Esc", "stop it (the store keeps the episodes done)"}};
    }

    // The run controls. Start: a new stored run of the inspector's settings (or
    // Resume when paused); Step from idle starts one paused and takes a step.
    void Start(ViewHost& host);
    void Pause();
    void Step(ViewHost& host);
    void Stop();
    bool Running() const { return m_job.Running(); }
    bool Paused() const { return m_job.Running() && m_job.Paused(); }
    // Moves the worker's updates into the view; every frame.
    void Poll(ViewHost& host);

    // A run the view shows: stored, or a scene's (stored nowhere).
    struct Shown {
        ImproveRun run;
        std::vector<std::vector<EpisodeRecord>> episodes;  // per trial, in order
        std::string model;
        std::string status;  // kRunRunning / kRunFinished / kRunCancelled
        bool stored = false;
        std::string Label() const;  // "run 12" or "scene run (not stored)"
    };

    // For tests.
    ImproveTask Task() const { return m_task; }
    const ImproveViewParams& Params() const { return m_params; }
    const std::optional<Shown>& Run() const { return m_shown; }
    int StepsSeen() const { return m_steps_seen; }
    const std::string& Prompt();  // the prompt the loop sends next (the prompt pane's)
    const std::vector<int>& PromptLayout();  // its lines' entry ids, top first
    int ShownTrial() const { return m_trial; }
    // What the inspector (and the model panel) would run differently from the run
    // shown ("" when nothing, while it runs, or with no run): "episodes 20 (now 30),
    // ordering descending (now ascending)".
    std::string StaleReason(ViewHost& host) const;

protected:
    explicit ImproveView(ImproveTask task);

    // The environment's picture, in `size`.
    virtual void DrawEnvironment(ViewHost& host, ImVec2 size) = 0;
    // A second plot beside the returns (CartPole: pole angle over time; Grid: max so
    // far; Marker: return per ordering). False = none.
    virtual bool DrawExtraPlot(ViewHost& /*host*/, ImVec2 /*size*/) { return false; }
    // Environment settings in the inspector (above the run's).
    virtual void DrawEnvironmentInspector(ViewHost&) {}
    // Scene fields of the environment: Read throws InputError and returns what to
    // apply, so that a refused scene changes nothing.
    virtual void SaveExtra(nlohmann::json&) const {}
    virtual std::function<void()> ReadExtra(JsonFields&) { return [] {}; }
    virtual void OnRunChanged() {}

    // The episodes of the shown trial, or none.
    const std::vector<EpisodeRecord>& ShownEpisodes() const;
    // "builtin:nearest · run 12" for captions.
    std::string Provenance() const;
    int RandomEpisodesOfRun() const;
    OnlineSettings SettingsOf(int trial) const;

    // The live episode of the shown trial (a worker's step), if one is running.
    struct Live {
        bool on = false;
        int episode = 0;
        bool random = false;
        Trajectory partial;
        int ret = 0;
        int target = 0;
    };
    const Live& LiveEpisode() const { return m_live; }

    // Purely random exploration over as many episodes (the same seeds): per trial.
    const std::vector<std::vector<int>>& RandomBaseline();

    ImproveTask m_task;
    ImproveViewParams m_params;
    std::optional<Shown> m_shown;
    int m_trial = 0;  // the trial shown

    // Past runs of this session (finished), for comparisons (Marker's orderings).
    std::vector<Shown> m_history;

private:
    struct SharedEdits {
        std::mutex mutex;
        int version = 0;
        int trial = 0;
        ImproveContextEdits edits;
    };
    // The inspector's run; SpecOf adds the model panel's server and sampling settings.
    ImproveRunSpec ParamsSpec() const;
    ImproveRunSpec SpecOf(ViewHost& host) const;
    // Creates a stored run of the inspector's settings and starts it (paused: Step).
    void StartNewRun(ViewHost& host, bool paused);
    // Starts `run` (new or resumed, with what is stored) on the job.
    void Launch(ViewHost& host, Shown shown, const std::vector<ResultRecord>& stored, bool paused, bool in_place);
    void RunSceneRun(ViewHost& host);
    void ReloadStored(ViewHost& host);
    void OpenStored(ViewHost& host, const std::string& id);
    void RefreshPrompt();
    void EditsChanged();

    void DrawRunControls(ViewHost& host);
    void DrawReturnsPlot(ImVec2 size);

    Job<ImproveJobUpdate> m_job;
    std::shared_ptr<SharedEdits> m_shared = std::make_shared<SharedEdits>();
    ImproveContextEdits m_edits;
    int m_steps_seen = 0;
    Live m_live;

    bool m_run_on_open = false;
    // A scene's "compare": conditions run in place before the main run, for the
    // return-per-ordering plot ("ascending", "random", ..., "no-labels").
    std::vector<std::string> m_scene_compare;
    std::string m_open_stored;  // a scene's "stored_run": shown from the store on open
    bool m_store_loaded = false;
    std::vector<RunListing> m_stored_runs;

    // The prompt pane: the shown trial's buffer rebuilt from its finished episodes.
    std::optional<OnlineLoop> m_mirror;
    int m_mirror_episodes = -1, m_mirror_trial = -1, m_mirror_edits = -1;
    std::string m_mirror_run;
    std::string m_prompt;
    PromptStats m_prompt_stats;
    bool m_prompt_dirty = true;
    int m_edit_version = 0;
    widgets::ContextListState m_list_state;

    std::vector<std::vector<int>> m_baseline;
    std::string m_baseline_key;
    widgets::PlotState m_returns_plot;
};

class CartPoleView : public ImproveView {
public:
    CartPoleView();
    std::string Name() const override { return "cartpole"; }
    std::string Title() const override { return "CartPole"; }
    // For tests: the replayed episode (index into the shown trial) and frame.
    int ReplayEpisode() const { return m_episode; }
    int ReplayFrame() const { return m_frame; }

protected:
    void DrawEnvironment(ViewHost& host, ImVec2 size) override;
    bool DrawExtraPlot(ViewHost& host, ImVec2 size) override;
    void DrawEnvironmentInspector(ViewHost& host) override;
    void SaveExtra(nlohmann::json& j) const override;
    std::function<void()> ReadExtra(JsonFields& f) override;
    void OnRunChanged() override;

private:
    int m_episode = -1;  // -1 = the last one
    int m_frame = 0;
    bool m_playing = false;
    widgets::PlotState m_angle_plot;
    std::vector<std::vector<double>> m_angle_cache;  // per episode: pole angle (degrees) at m_angle_steps
    std::vector<std::vector<double>> m_angle_steps;
    std::string m_angle_key;
};

class GridView : public ImproveView {
public:
    GridView();
    std::string Name() const override { return "grid"; }
    std::string Title() const override { return "Grid world"; }

protected:
    void DrawEnvironment(ViewHost& host, ImVec2 size) override;
    bool DrawExtraPlot(ViewHost& host, ImVec2 size) override;
    void DrawEnvironmentInspector(ViewHost& host) override;

private:
    widgets::PlotState m_best_plot;
};

class MarkerView : public ImproveView {
public:
    MarkerView();
    std::string Name() const override { return "marker"; }
    std::string Title() const override { return "Marker in Cup"; }

protected:
    void DrawEnvironment(ViewHost& host, ImVec2 size) override;
    bool DrawExtraPlot(ViewHost& host, ImVec2 size) override;
    void DrawEnvironmentInspector(ViewHost& host) override;

private:
    widgets::MarkerViewState m_marker_state;
    widgets::PlotState m_orderings_plot;
};

}  // namespace gpm
