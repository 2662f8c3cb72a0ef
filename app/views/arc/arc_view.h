#pragma once
// The "arc" view: ARC tasks as grids (docs/ARCHITECTURE.md, "Views"). The navigator
// lists the loaded tasks with solved/failed marks and evaluates the ones shown as a
// stored sweep; the canvas shows the examples in prompt order, the test input, the
// prediction and the expected output; the inspector edits how the prompt is made
// (format, alphabet, example order); the prompt pane shows the exact prompt, the
// completion and, with Tokens on, the prompt as tokens against the model's context.
//
// Its parts: arc_state (the scene section), arc_navigator, arc_canvas,
// arc_inspector, arc_prompt (one draw function each, in arc_panels.h); this class
// holds the state and the actions they call.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/sources/arc_source.h"
#include "app/jobs/job.h"
#include "app/sweep/arc_sweep.h"
#include "app/views/arc/task_budget.h"
#include "app/view.h"
#include "app/views/arc/arc_panel_state.h"
#include "app/views/arc/arc_results.h"
#include "app/views/arc/arc_state.h"
#include "tasks/prompt/alphabet.h"
#include "tasks/transform/arc_eval.h"

namespace gpm {

class ArcView : public View {
public:
    // `source` may be null (a view made only to check a scene's section): then no
    // task is known and LoadState checks the section alone.
    explicit ArcView(std::shared_ptr<const ArcSource> source);
    ~ArcView() override;

    std::string Name() const override { return "arc"; }
    std::string Title() const override { return "ARC grids"; }
    void DrawNavigator(ViewHost& host) override;
    void DrawCanvas(ViewHost& host) override;
    void DrawInspector(ViewHost& host) override;
    void DrawPromptPane(ViewHost& host) override;
    nlohmann::json SaveState() const override;
    void LoadState(JsonFields& fields) override;
    void OnSceneOpened(ViewHost& host) override;
    std::string TextToDraw() const override;
    void Predict(ViewHost& host) override { PredictSelected(host); }
    void CancelRunning() override { CancelJob(); }
    void Tick(ViewHost& host) override;
    void HandleShortcuts(ViewHost& host, bool typing) override;
    void DrawRunMenu(ViewHost& host) override;
    std::vector<Shortcut> Shortcuts() const override;
    std::optional<ViewProgress> Progress() const override;
    bool Busy() const override { return JobRunning(); }
    void SetSynchronous(bool on) override { m_budget.synchronous = on; }
    std::string DataLabel() const override;

    // ---- state
    ArcViewState& State() { return m_state; }
    const ArcViewState& State() const { return m_state; }
    const ArcSource& Source() const { return *m_source; }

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
    std::string SetToken(int symbol, const std::string& token);
    void ResetOrder();
    // Replaces the whole alphabet from a spec (digits, spaced-digits, letters, paper,
    // random:SEED or an alphabet file); on error returns why and keeps the alphabet.
    std::string ApplyAlphabetSpec(const std::string& spec);
    // Writes the alphabet as JSON (.json) or one token per line; returns the error.
    std::string SaveAlphabet(const std::string& path) const;
    // What the current format says about the alphabet: refusals and warnings.
    std::vector<AlphabetIssue> AlphabetIssues() const;
    bool AllExamplesLeftOut() const;

    // ---- prediction
    // Runs the host's model on every test input of the selected task. Refuses, as
    // `gpm eval arc --context` does, a server prompt that leaves less than the
    // answer's room in the model's context (counted with the token view's encoding).
    void PredictSelected(ViewHost& host);
    // Why the prompt is not sent to the panel's model ("" = it fits, or it is a
    // baseline, or there is no encoding to count with: then *unchecked says why).
    std::string BudgetRefusal(ViewHost& host, const std::string& prompt, std::string* unchecked);

    // ---- results on screen, each with its origin (arc_results.h)
    // What the canvas and the prompt pane show for a task: the newer of its last
    // prediction (F5) and its result in the shown run; nullptr when neither.
    const ArcShown* Shown(const std::string& task_id) const;
    const ArcTaskResult* ResultFor(const std::string& task_id) const;
    // Why the shown result of the selected test input does not answer what is on
    // screen now ("" = it does): the prompt or the model changed since.
    std::string StaleReason(ViewHost& host);
    // The shown run: the navigator's marks and counts come from it alone.
    const ArcShownRun& ShownRun() const { return m_run; }
    const ArcTaskResult* RunResultFor(const std::string& task_id) const;
    // Shows a stored ARC run over these tasks (by id or "last"); returns why not and
    // keeps the run shown before. "" clears the marks.
    std::string ShowRun(ViewHost& host, const std::string& id_or_last);
    std::string ShowStoredRun(ViewHost& host, const std::string& id) override { return ShowRun(host, id); }
    // The stored ARC runs over these tasks, newest first (the navigator's run menu).
    std::vector<RunListing> RunsHere(ViewHost& host);

    // ---- undo and redo of the prompt's making (format, alphabet, example order),
    // per task; edits are noticed once a frame (Tick), whatever made them.
    bool CanUndoPromptEdit() const { return m_edit_task == m_state.task && !m_undo.empty(); }
    bool CanRedoPromptEdit() const { return m_edit_task == m_state.task && !m_redo.empty(); }
    void UndoPromptEdit();
    void RedoPromptEdit();
    void DrawEditMenu(ViewHost& host) override;
    std::string ShownRunId() const override { return m_run.run.id; }
    // Loads another folder (or ARC task file) and shows its first task; what was shown
    // for the old tasks (predictions, the run, answers, counts) goes with them.
    std::string OpenTaskFolder(ViewHost& host, const std::string& dir, const std::string& split) override;

    // ---- answer yourself (human_answer.h)
    // Starts or stops painting the selected task's answers; each test input starts
    // as a copy of its input.
    void SetAnswering(bool on);
    bool Answering() const { return m_panels.human.on; }
    // The editor of the selected test input while answering, else nullptr.
    GridEditor* AnswerEditor();
    // Edit > Edit task as a new task: the dialog on the selected task's copy.
    void OpenTaskEditor();
    // Scores the painted answers and stores them as a run of the model "human", as a
    // sweep would; returns why not ("" = stored and shown).
    std::string SubmitHumanAnswer(ViewHost& host);
    // Results of a stored run, read already (export, snapshot --run): the run shown,
    // as ShowRun shows it, without asking the store again. No model is asked.
    void ShowStoredResults(const RunRecord& run, const std::vector<ArcTaskResult>& results);

    // ---- evaluate all (a stored sweep on the job's worker)
    // A stored sweep of the tasks the navigator shows (app/sweep/arc_sweep.h): every
    // answer goes into the experiment store as it finishes, repeats at temperature 0
    // come from its cache, and an interrupted run can be resumed.
    void StartEvaluateFiltered(ViewHost& host);
    // Continues the newest ARC run over the loaded tasks, skipping its stored items.
    void ResumeLastRun(ViewHost& host);
    // Stops starting items and ends the requests in flight.
    void CancelJob() { m_job.Cancel(); }
    bool JobRunning() const { return m_job.Running(); }
    // The run the last sweep stored into ("" before any).
    const std::string& LastRunId() const { return m_run_id; }
    // Moves finished results from the worker into the results table (Tick does).
    void PollJob(ViewHost& host);

    // ---- merge marks (with the token view on)
    void SetMergeMarks(ArcMergeMarks marks) { m_merge_marks = std::move(marks); }
    bool HasMergeMarksFor(const std::string& prompt, const std::string& encoding) const {
        return m_merge_marks.prompt == prompt && m_merge_marks.encoding == encoding;
    }
    // The marks if they are for the prompt shown now and the token view is on.
    const ArcMergeMarks* CurrentMergeMarks();

    // ---- context budget (with the token view on)
    // Per-task prompt tokens against the model's context length, counted on a worker.
    const TaskBudget& Budget() const { return m_budget; }
    bool BudgetShown() const { return m_state.tokens.show; }
    void UpdateBudget(const ModelSettings& model);

    // What the panels keep between frames (arc_panel_state.h).
    ArcPanelState& Panels() { return m_panels; }

private:
    // Throws InputError when `state` names a task, test input or example that the
    // loaded tasks do not have.
    void CheckAgainstTasks(const ArcViewState& state, const std::string& where) const;
    int FindTask(const std::string& id) const;
    void InvalidatePrompt() { m_prompt_key.clear(); }
    void StartSweep(ViewHost& host, std::shared_ptr<ArcSweep> sweep);

    std::shared_ptr<const ArcSource> m_source;
    ArcViewState m_state;
    int m_selected = 0;
    struct PromptEdit {
        std::string format;
        std::vector<std::string> alphabet;
        std::vector<ExampleSlot> order;
        bool operator==(const PromptEdit&) const = default;
    };
    PromptEdit CurrentEdit() const { return {m_state.format, m_state.alphabet, m_state.order}; }
    void ApplyEdit(const PromptEdit& edit);
    void TrackPromptEdit();
    std::vector<PromptEdit> m_undo, m_redo;
    PromptEdit m_last_edit;
    std::string m_edit_task;  // the task the undo history is for
    std::map<std::string, ArcShown> m_predictions;  // by task id: the last Predict (F5)
    ArcShownRun m_run;                              // the run the navigator marks
    std::uint64_t m_sequence = 0;                   // orders predictions and run results
    std::string m_run_loaded;                       // m_state.run last read from the store
    ModelOrigin m_predicting_origin;
    std::shared_ptr<const Tokenizer> m_counter;     // counts prompts for BudgetRefusal
    std::string m_counter_encoding, m_counter_error;
    std::string m_prompt_key, m_prompt, m_prompt_error;
    Job<ArcTaskResult> m_job;
    std::string m_predicting, m_predicted_task;  // the model and task of a Predict in progress
    TaskBudget m_budget;
    ArcMergeMarks m_merge_marks;
    std::shared_ptr<SweepModelChain> m_sweep_chain;  // the running sweep's, for its cache figures
    std::string m_run_id;
    ArcPanelState m_panels;
};

}  // namespace gpm
