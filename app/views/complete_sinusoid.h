#pragma once
// The "sinusoid" view: one function of the paper's three families, its prompt, a
// model's trials drawn over the ground truth (context solid, truth dashed, trials
// light, their median bold), and the DTW of every trial and of the median.
//
// A scene may show a stored run's trials instead of asking a model: "stored":
// {"run": ID, "trial": N} with the section's family and context_periods naming the
// setting; the run's series, format and model replace the section's on the first
// frame, trial N is selected, and no model is called (`gpm export sinusoid`).
#include <string>
#include <vector>

#include "app/views/complete_trials_view.h"
#include "tasks/complete/series_tasks.h"
#include "widgets/plot.h"

namespace gpm {

class SinusoidView : public SeriesTrialsView {
public:
    SinusoidView();
    std::string Name() const override { return "sinusoid"; }
    std::string Title() const override { return "Sinusoids"; }

    void DrawNavigator(ViewHost& host) override;
    void DrawCanvas(ViewHost& host) override;
    void DrawInspector(ViewHost& host) override;
    void DrawPromptPane(ViewHost& host) override;

    nlohmann::json SaveState() const override;
    void LoadState(JsonFields& fields) override;
    std::string TextToDraw() const override;
    // Reads the stored run a scene names (see above) once the store is at hand.
    void Tick(ViewHost& host) override;

    // For tests and the CLI.
    const SinusoidParams& Params() const { return m_params; }
    const widgets::PlotState& Plot() const { return m_plot; }
    const std::string& Prompt() const { return m_prompt; }

private:
    // Regenerates the series, task and prompt after an edit; clears stale trials.
    void Refresh() override;
    void RebuildPlotData() override;

    SinusoidParams m_params;

    SinusoidSeries m_series;
    int m_prompt_tokens = 0;
    SinusoidParams m_generated_for;
    SeriesFormat m_prompt_format;
    bool m_generated = false;

    // Plot buffers: the truth, trials and median start at the last context point so
    // the lines continue the context.
    std::vector<double> m_truth_line, m_median_line;
    std::vector<std::vector<double>> m_trial_lines;

    widgets::PlotState m_plot;

    // The stored trials the scene asked for: run id ("" = none), trial, whether they
    // are still to be read from the store, and their completions (a saved scene names
    // the run only while they are the trials shown).
    std::string m_stored_run;
    int m_stored_trial = 0;
    bool m_stored_pending = false;
    std::vector<std::string> m_stored_completions;
};

}  // namespace gpm
