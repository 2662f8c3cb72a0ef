#pragma once
// The "sinusoid" view: one function of the paper's three families, its prompt, a
// model's trials drawn over the ground truth (context solid, truth dashed, trials
// light, their median bold), and the DTW of every trial and of the median.
#include <string>
#include <vector>

#include "app/view.h"
#include "app/views/complete_common.h"
#include "tasks/complete/series_tasks.h"
#include "widgets/plot.h"

namespace gpm {

class SinusoidView : public View {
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
    void OnSceneOpened(ViewHost& host) override;
    std::string TextToDraw() const override;
    void Predict(ViewHost& host) override { Run(host); }

    // For tests and the CLI.
    void Run(ViewHost& host);
    const SinusoidParams& Params() const { return m_params; }
    const std::vector<TrialResult>& Trials() const { return m_trials; }
    const widgets::PlotState& Plot() const { return m_plot; }
    const std::string& Prompt() const { return m_prompt; }

private:
    // Regenerates the series, task and prompt after an edit; clears stale trials.
    void Refresh();
    void Poll();
    void RebuildPlotData();

    SinusoidParams m_params;
    std::string m_model = "builtin:sinefit";
    CompletionSettings m_settings;
    bool m_run_on_open = false;

    SinusoidSeries m_series;
    SeriesTask m_task;
    std::string m_prompt, m_error;
    int m_prompt_tokens = 0;
    SinusoidParams m_generated_for;
    SeriesFormat m_prompt_format;
    bool m_generated = false;

    std::vector<TrialResult> m_trials;
    std::string m_trials_model;
    // Plot buffers: the truth, trials and median start at the last context point so
    // the lines continue the context.
    std::vector<double> m_truth_line, m_median_line;
    std::vector<std::vector<double>> m_trial_lines;

    widgets::PlotState m_plot;
    int m_selected = -1;
    complete_ui::FormatEdit m_format_edit;
    complete_ui::TrialRunner m_runner;
};

}  // namespace gpm
