#pragma once
// The "clicker" view: clicker training (the paper's section 5). A simulated robot
// moves every step; the person presses Reward when a move was good. The
// (reward, observation, action) tuples become the prompt (clicker_context.h) and,
// after the exploration episodes, the model of the model panel proposes each move.
//
// Inputs (each but the button can be switched off, saved in the scene): the Reward
// button, Space, PageDown / Right (what presentation clickers send) and any button
// of a gamepad (GLFW; none offscreen). A press rewards the most recent move
// (ClickerLoop::Press); a second press in the same step counts once.
//
// Clock: ImGui's DeltaTime x speed (0.25x..4x) a frame while running (offscreen the
// DeltaTime is fixed, so frames are deterministic); scene time stands still while
// the model answers. A server is asked on a worker (a quick Job), a built-in in place.
//
// Storage: a run started in the window (Reset, or the first run of a fresh view)
// is stored tuple by tuple as each reward becomes final (app/sweep/clicker_store.h),
// so closing the window loses nothing; the navigator lists stored clicker runs and
// reopens one where it stood. A scene's episode (its "tuples" or "scripted_steps")
// is kept nowhere, so a snapshot never depends on the store; Reset makes it stored.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/jobs/job.h"
#include "app/store/experiment_store.h"
#include "app/view.h"
#include "tasks/improve/clicker_context.h"
#include "tasks/improve/clicker_loop.h"
#include "widgets/plot.h"

namespace gpm {

struct ClickerInputs {
    bool space = true;
    bool presenter = true;  // PageDown and Right
    bool gamepad = true;
    bool operator==(const ClickerInputs&) const = default;
};

struct ClickerViewSettings {
    std::uint64_t seed = 0;
    double step_seconds = 2.0;      // 0.25..10
    double episode_seconds = 30.0;  // step_seconds..600
    int explore_episodes = 2;       // 0..100
    double speed = 1.0;             // 0.25..4
    ClickerInputs inputs;
};
ClickerLoopConfig ClickerConfigOf(const ClickerViewSettings& settings);

class ClickerView : public View {
public:
    static constexpr int kFlashFrames = 12;

    ClickerView();
    ~ClickerView() override;
    std::string Name() const override { return "clicker"; }
    std::string Title() const override { return "Clicker training"; }

    void DrawNavigator(ViewHost& host) override;
    void DrawCanvas(ViewHost& host) override;
    void DrawInspector(ViewHost& host) override;
    void DrawPromptPane(ViewHost& host) override;

    nlohmann::json SaveState() const override;
    void LoadState(JsonFields& fields) override;
    void OnSceneOpened(ViewHost& host) override;
    std::string TextToDraw() const override;
    std::vector<Shortcut> Shortcuts() const override;
    void CancelRunning() override { m_paused = true; }

    // A press from `via` ("button", "space", ...): true when it counted.
    bool Press(const char* via);
    // Moves the scene clock (asking the model when a model step falls due) and
    // stores new final tuples. What a running frame does with DeltaTime x speed.
    void Advance(ViewHost& host, double seconds);
    // A new run of the inspector's settings, stored as it goes.
    void Reset(ViewHost& host);
    // Reopens a stored run where it stood (paused). Errors go to the error bar.
    void Reopen(ViewHost& host, const std::string& run_id);

    // For tests.
    const ClickerLoop& Loop() const { return *m_loop; }
    const ClickerViewSettings& Settings() const { return m_settings; }
    bool Paused() const { return m_paused; }
    int FlashFrames() const { return m_flash; }
    const std::string& RunId() const { return m_run_id; }
    std::size_t StoredTuples() const { return m_stored; }
    const std::string& LastPress() const { return m_last_press; }

private:
    struct Answer {
        std::uint64_t step = 0;
        Completion completion;
    };
    void Tick(ViewHost& host);  // once a frame: inputs, clock, model, store
    void PollInputs();
    void PollModel(ViewHost& host);
    bool AskModel(ViewHost& host);  // false: could not (error shown, paused)
    void StoreTuples(ViewHost& host);
    void RefreshContext();
    void Replace(std::unique_ptr<ClickerLoop> loop);

    void DrawControls(ViewHost& host);
    void DrawTable(ImVec2 size);
    void DrawHeightStrip(ImVec2 size);
    void DrawDistancePlot(ImVec2 size);

    ClickerViewSettings m_settings;  // what runs now
    ClickerViewSettings m_edit;      // the inspector's copy; applies on Reset
    std::unique_ptr<ClickerLoop> m_loop;
    bool m_paused = true;
    int m_flash = 0;
    std::string m_last_press;
    int m_last_frame = -1;
    bool m_gamepad_down = false;
    int m_gamepads = -1;  // -1: no GLFW window (offscreen)

    // Storage.
    bool m_record = true;  // false: a scene's episode, kept nowhere
    std::string m_run_id;
    std::size_t m_stored = 0;
    bool m_store_failed = false;
    std::string m_open_run;  // a scene's "run": reopened on open
    std::vector<RunListing> m_runs;
    bool m_runs_loaded = false;
    bool m_list_runs = true;  // a scene's view lists the store only when asked

    // The model step.
    Job<Answer> m_job;
    std::shared_ptr<Model> m_model;
    std::string m_model_name;
    std::string m_last_answer, m_last_answer_error;

    // The prompt for the current observation, rebuilt when the loop moves.
    ClickerContext m_context;
    std::uint64_t m_context_steps = ~0ull;
    std::size_t m_context_tuples = 0;

    widgets::PlotState m_plot;
    // Scene bookkeeping for SaveState.
    int m_scripted_steps = 0;
    std::string m_scripted_rewarder = "none";
};

}  // namespace gpm
