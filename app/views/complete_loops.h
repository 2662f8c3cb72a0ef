#pragma once
// The "loops" view: whiteboard drawing. Two loops of a style are the prompt, the
// third is to predict; the x-y plot shows the context and the prediction in
// different colours over the dashed ground truth, with the DTW of every trial.
#include <string>
#include <vector>

#include "app/view.h"
#include "app/views/complete_common.h"
#include "tasks/complete/series_tasks.h"
#include "widgets/plot.h"

namespace gpm {

class LoopsView : public View {
public:
    LoopsView();
    std::string Name() const override { return "loops"; }
    std::string Title() const override { return "Whiteboard loops"; }

    void DrawNavigator(ViewHost& host) override;
    void DrawCanvas(ViewHost& host) override;
    void DrawInspector(ViewHost& host) override;
    void DrawPromptPane(ViewHost& host) override;

    nlohmann::json SaveState() const override;
    void LoadState(JsonFields& fields) override;
    void OnSceneOpened(ViewHost& host) override;
    std::string TextToDraw() const override;
    void Predict(ViewHost& host) override { Run(host); }

    void Run(ViewHost& host);
    const std::vector<TrialResult>& Trials() const { return m_trials; }
    const widgets::PlotState& Plot() const { return m_plot; }

private:
    void Refresh();
    void Poll();
    void RebuildPlotData();

    LoopStyle m_style = LoopStyle::Medium;
    LoopParams m_params;
    std::string m_model = "builtin:sinefit";
    CompletionSettings m_settings;
    bool m_run_on_open = false;

    LoopSeries m_series;
    SeriesTask m_task;
    std::string m_prompt, m_error;
    LoopParams m_generated_for;
    SeriesFormat m_prompt_format;
    bool m_generated = false;

    std::vector<TrialResult> m_trials;
    std::string m_trials_model;
    // x and y of the context, the truth and each trial (the truth and predictions
    // start at the last context point).
    std::vector<double> m_cx, m_cy, m_tx, m_ty, m_mx, m_my;
    std::vector<std::vector<double>> m_trial_x, m_trial_y;

    widgets::PlotState m_plot;
    int m_selected = -1;
    complete_ui::FormatEdit m_format_edit;
    complete_ui::TrialRunner m_runner;
};

}  // namespace gpm
