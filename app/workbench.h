#pragma once
// The workbench: application state, the loaded tasks, the model, results, and the
// actions panels call. Frame() draws the whole window: a navigator, the canvas of the
// active view, an inspector and a prompt pane, separated by splitters.
//
// Sections of workbench.cpp: construction and scenes | selection | prompt | models
// and prediction | evaluate-all job | text the fonts must cover.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <imgui.h>

#include "app/app_state.h"
#include "app/arc_source.h"
#include "app/jobs/job.h"
#include "app/models/model_factory.h"
#include "app/panels/panel_state.h"
#include "app/models/request_log.h"
#include "app/store/experiment_store.h"
#include "app/sweep/arc_sweep.h"
#include "app/task_budget.h"
#include "app/view.h"
#include "app/view_host.h"
#include "tasks/model/model.h"
#include "tasks/prompt/alphabet.h"
#include "tasks/transform/arc_eval.h"

namespace gpm {

class Workbench : public ViewHost {
public:
    // Throws InputError when the scene names a task that is not in `source` or an
    // order that does not fit it.
    Workbench(AppState state, ArcSource source, WorkbenchFonts fonts = {});
    ~Workbench();

    // ---- state
    AppState& State() { return m_state; }
    const AppState& State() const { return m_state; }
    const ArcSource& Source() const { return m_source; }
    const WorkbenchFonts& Fonts() const override { return m_fonts; }
    // The atlas is rebuilt when new characters appear; its fonts change with it.
    void SetFonts(WorkbenchFonts fonts) { m_fonts = fonts; }

    // The state with every view's part filled in: what a session save writes.
    AppState StateForSaving() const;
    // The view objects besides ARC, and the active one (nullptr while ARC is shown).
    const std::vector<std::unique_ptr<View>>& Views() const { return m_views; }
    View* ActiveView() const;

    // Replaces the state with a scene's. On error keeps the current state and returns
    // the message (the GUI shows it).
    std::optional<std::string> ApplyScene(const AppState& scene);

    // Loads a scene file and applies it; on error keeps the state and shows why.
    void OpenSceneFile(const std::string& path);
    // Writes the state to `path` atomically; reports success or failure in the UI.
    void SaveSceneAs(const std::string& path);
    std::string session_path;  // Ctrl+S writes here ("" = saving sessions is off)
    bool quit_requested = false;

    // ---- selection
    const ArcTask* SelectedTask() const;
    int SelectedTaskIndex() const { return m_selected; }
    void SelectTask(int index);
    void SelectTestInput(int test_index);
    // Tasks shown by the navigator under the current filter, as indices.
    std::vector<int> FilteredTasks() const;

    // ---- prompt
    Alphabet CurrentAlphabet() const;
    ArcPromptSettings CurrentSettings() const;
    // The exact prompt for the selected task and test input ("" with an error set
    // when the settings do not produce one, e.g. every example left out).
    const std::string& CurrentPrompt();
    const std::string& PromptError();
    // Sets a token; refuses an empty one or a duplicate (the message goes to the
    // alphabet editor) and keeps the previous alphabet.
    std::optional<std::string> SetToken(int symbol, const std::string& token);
    void ResetOrder();
    // Replaces the whole alphabet from a spec (digits, spaced-digits, letters, paper,
    // random:SEED or an alphabet file); on error returns why and keeps the alphabet.
    std::optional<std::string> ApplyAlphabetSpec(const std::string& spec);
    // Writes the alphabet as JSON (.json) or one token per line; returns the error.
    std::optional<std::string> SaveAlphabet(const std::string& path) const;
    // What the current format says about the alphabet: refusals and warnings.
    std::vector<AlphabetIssue> AlphabetIssues() const;
    bool AllExamplesLeftOut() const;

    // ---- model and prediction
    // The selected model, wrapped so that its requests reach the request log.
    std::unique_ptr<Model> CreateModel(std::string* error) const override;
    ModelSpec CurrentModelSpec() const override;
    const ModelSettings& PanelModel() const override { return m_state.model; }
    void DrawModelPanel() override;
    RequestLog& Log() { return *m_log; }
    std::shared_ptr<RequestLog> SharedLog() const override { return m_log; }
    std::vector<std::string> ModelNames() const override;
    // Runs the model on every test input of the selected task.
    void PredictSelected();
    const ArcTaskResult* ResultFor(const std::string& task_id) const;

    // The experiment store, opened on first use ($GPM_STORE or the default path);
    // nullptr with the error shown when it cannot be opened.
    ExperimentStore* Store() override;

    void OpenView(const std::string& name, const nlohmann::json& selection) override;

    // ---- evaluate all (worker thread)
    // A stored sweep of the tasks the navigator shows (app/sweep/arc_sweep.h): every
    // answer goes into the experiment store as it finishes, repeats at temperature 0
    // come from its cache, and an interrupted run can be resumed.
    void StartEvaluateFiltered();
    // Continues the newest ARC run over the loaded tasks, skipping its stored items.
    void ResumeLastRun();
    // Stops starting items and ends the requests in flight.
    void CancelJob();
    bool JobRunning() const { return m_job.Running(); }
    float JobFraction() const { return m_job.Fraction(); }
    std::string JobLabel() const;
    // The run the last sweep stored into ("" before any).
    const std::string& LastRunId() const { return m_run_id; }
    // Moves finished results from the worker into the results table; call every frame.
    void PollJob();

    // ---- merge marks (with the token view on)
    // Cells whose token joins them with other cells or splits them, per grid of the
    // prompt (2k, 2k+1: the k-th example's input and output in prompt order; 2n: the
    // test input), as TokenCellFlags. The prompt pane sets them when it tokenises.
    struct MergeMarks {
        std::string prompt;  // the prompt they were computed for
        std::string encoding;
        std::vector<std::vector<std::uint8_t>> grids;
        std::string explanation;  // one line, "" when every cell is one token
        // Per symbol, over its cells in this prompt: how many there are, how many are
        // joined with others or split, and the most tokens one of them takes.
        struct SymbolCost {
            int cells = 0;
            int flagged = 0;
            int max_tokens = 0;
        };
        std::vector<SymbolCost> symbols;
    };
    void SetMergeMarks(MergeMarks marks) { m_merge_marks = std::move(marks); }
    bool HasMergeMarksFor(const std::string& prompt, const std::string& encoding) const {
        return m_merge_marks.prompt == prompt && m_merge_marks.encoding == encoding;
    }
    // The marks if they are for the prompt shown now and the token view is on.
    const MergeMarks* CurrentMergeMarks();

    // ---- context budget (with the token view on)
    // Per-task prompt tokens against the context length, counted on a worker.
    const TaskBudget& Budget() const { return m_budget; }
    bool BudgetShown() const { return m_state.arc.tokens.show; }
    // Counts to completion before returning (snapshots).
    void SetSynchronousBudget(bool on) { m_budget.synchronous = on; }
    void UpdateBudget();

    // ---- messages
    void SetError(std::string message) override { m_error = std::move(message); }
    const std::string& Error() const { return m_error; }
    void ClearError() { m_error.clear(); }
    void SetStatus(std::string message) override { m_status = std::move(message); }
    const std::string& Status() const { return m_status; }

    // Edit buffers of the alphabet editor: what the user typed, which may not be
    // valid yet (then alphabet_error says why and the alphabet keeps its tokens).
    std::vector<std::string> alphabet_edit;
    std::string alphabet_error;
    // Set when the selection changed by other means than a click in the list (keys,
    // scenes): the navigator scrolls the selected task into view once.
    bool scroll_to_selected = true;

    // What the panels keep between frames (app/panels/panel_state.h).
    PanelState& Panels() { return m_panels; }

    // Every string the next frame may draw that the font atlas must cover.
    std::string TextToDraw() const;

    // One frame of the whole window.
    void Frame();

private:
    void ValidateSceneAgainstTasks(const AppState& state) const;
    int FindTask(const std::string& id) const;
    void InvalidatePrompt() { m_prompt_key.clear(); }
    void HandleShortcuts();
    void DrawMenuBar();
    void DrawPopups();
    void DrawStatusBar();

    std::string m_path_input;    // the path typed in the open/save popups
    bool m_open_popup = false, m_save_popup = false, m_help_popup = false;

    // Loads every view's part of `state` into new view objects; throws InputError.
    std::vector<std::unique_ptr<View>> LoadViews(const AppState& state) const;
    void StartSweep(std::shared_ptr<ArcSweep> sweep);

    AppState m_state;
    std::vector<std::unique_ptr<View>> m_views;
    ArcSource m_source;
    WorkbenchFonts m_fonts;
    int m_selected = 0;
    std::map<std::string, ArcTaskResult> m_results;
    std::string m_prompt_key, m_prompt, m_prompt_error;
    std::string m_error, m_status;
    Job<ArcTaskResult> m_job;
    std::string m_predicting, m_predicted_task;  // the model and task of a Predict in progress
    TaskBudget m_budget;
    MergeMarks m_merge_marks;
    std::unique_ptr<ExperimentStore> m_store;
    std::shared_ptr<SweepModelChain> m_sweep_chain;  // the running sweep's, for its cache figures
    std::string m_run_id;
    std::shared_ptr<RequestLog> m_log = std::make_shared<RequestLog>();
    PanelState m_panels;
};

}  // namespace gpm
