#pragma once
// What the sinusoid, loops and sweeping views are made of: one series task, its
// prompt, and the trials a model gives for it, run by a TrialRunner (in place for the
// baselines, on a worker for servers; Esc cancels). A subclass builds the task from
// its settings (Refresh), its plot buffers from the trials (RebuildPlotData), and
// draws the rest.
#include <optional>
#include <string>
#include <vector>

#include "app/view.h"
#include "app/views/complete_common.h"
#include "app/views/result_origin.h"
#include "tasks/complete/series_tasks.h"

namespace gpm {

class SeriesTrialsView : public View {
public:
    void Predict(ViewHost& host) override { Run(host); }
    void OnSceneOpened(ViewHost& host) override;
    bool Busy() const override { return m_runner.Running(); }
    void CancelRunning() override { m_runner.Cancel(); }
    std::vector<Shortcut> Shortcuts() const override { return {{"F5, Ctrl+Enter", "run the trials"}}; }
    std::optional<ViewProgress> Progress() const override;
    std::string OwnModel() const override { return m_model; }

    // Asks the model for the trials of the current task; a problem goes to the error bar.
    void Run(ViewHost& host);
    const std::vector<TrialResult>& Trials() const { return m_trials; }
    // Why the trials shown are not what Run would give now ("" when they are, or none
    // are shown): another model or server, or other settings. A change of the task
    // or the prompt drops them instead.
    std::string StaleReason(ViewHost& host) const;

protected:
    // The panel's server settings with this view's model name (what MakeModel creates).
    ModelSpec SpecOf(ViewHost& host) const;
    // Regenerates the task and prompt when the settings changed since the last call.
    virtual void Refresh() = 0;
    virtual void RebuildPlotData() = 0;

    // Takes the trials that finished from the runner; call every frame.
    void Poll();
    // Drops the trials and any still running (the task changed: they would be scored
    // against the wrong truth).
    void DiscardTrials();
    // The canvas's first lines. With m_error set: the error, and false (draw nothing
    // more). Else the header with Run / Cancel, then a progress bar, the last run's
    // model and summary, or `idle` dimmed; true.
    bool DrawRunHeader(ViewHost& host, const std::string& title, const std::string& detail, const std::string& idle);
    // The inspector's "Prompt format" (for `dims` values a step) and "Model and
    // trials" sections.
    void DrawRunSections(ViewHost& host, int dims);
    // "press Run ..." wording: "3 trials" / "1 trial".
    std::string TrialsWord() const;

    std::string m_model = "builtin:sinefit";
    CompletionSettings m_settings;
    bool m_run_on_open = false;

    SeriesTask m_task;
    std::string m_prompt, m_error;

    std::vector<TrialResult> m_trials;
    std::string m_trials_model;  // the model that gave m_trials
    ModelOrigin m_trials_origin;           // ... with its server
    CompletionSettings m_trials_settings;  // ... and the settings it ran with
    std::string m_trials_run;              // the stored run they were read from, "" = run here
    std::string m_failure;       // why the last run stopped early, or ""
    int m_selected = -1;
    complete_ui::FormatEdit m_format_edit;
    complete_ui::TrialRunner m_runner;
};

}  // namespace gpm
