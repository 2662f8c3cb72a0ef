#pragma once
// The "sinusoid-sweep" view: DTW against the number of context periods, per model,
// with the spread over trials, as in the paper's sinusoid figure; a heatmap of the
// median DTW of every (model, periods) cell; the prompt and completions of the cell
// clicked. Sweeps run on a worker (scenes run them in place so snapshots show them).
#include <memory>
#include <string>
#include <vector>

#include "app/jobs/job.h"
#include "app/view.h"
#include "app/views/complete_common.h"
#include "tasks/complete/series_tasks.h"
#include "widgets/plot.h"

namespace gpm {

class SinusoidSweepView : public View {
public:
    SinusoidSweepView();
    ~SinusoidSweepView() override;
    std::string Name() const override { return "sinusoid-sweep"; }
    std::string Title() const override { return "Sinusoid sweep"; }

    void DrawNavigator(ViewHost& host) override;
    void DrawCanvas(ViewHost& host) override;
    void DrawInspector(ViewHost& host) override;
    void DrawPromptPane(ViewHost& host) override;

    nlohmann::json SaveState() const override;
    void LoadState(JsonFields& fields) override;
    void OnSceneOpened(ViewHost& host) override;
    std::string TextToDraw() const override;
    void Predict(ViewHost& host) override { Start(host, false); }
    std::string OwnModel() const override;

    struct Cell {
        std::string model;
        double periods = 0;
        std::string prompt;
        std::vector<TrialResult> trials;
    };
    // Runs every (model, periods) cell; in place = on this thread (scenes, tests).
    void Start(ViewHost& host, bool in_place);
    bool Running() const { return m_job.Running(); }
    const std::vector<Cell>& Cells() const { return m_cells; }
    // Why the cells shown are not what Run sweep would give now ("" when they are, or
    // none are shown): another function, periods, models, server, format or settings.
    std::string StaleReason(ViewHost& host) const;

private:
    struct Item {
        size_t cell = 0;
        TrialResult trial;
    };
    void Poll();
    void RebuildPlotData();

    SinusoidParams m_params;
    std::vector<double> m_periods = {1, 2, 3, 4, 5};
    std::vector<std::string> m_models;
    CompletionSettings m_settings;
    bool m_run_on_open = false;
    std::string m_periods_edit, m_periods_error;

    std::vector<Cell> m_cells;
    Job<Item> m_job;
    std::string m_run_label;  // what the cells were computed for
    // ... all of it, for StaleReason.
    struct Made {
        SinusoidParams params;
        std::vector<double> periods;
        std::vector<std::string> models;
        CompletionSettings settings;
        std::string server;
    } m_made;

    // Plot buffers per model: x (periods, nudged apart), mean, mean - sd, mean + sd,
    // and every trial's DTW as points.
    struct ModelLine {
        std::string label;
        std::vector<double> x, mean, lo, hi, trial_x, trial_y;
    };
    std::vector<ModelLine> m_lines;
    std::vector<double> m_heat;  // models x periods, median DTW
    widgets::PlotState m_plot;
    int m_selected_cell = -1, m_selected_trial = -1;
    complete_ui::FormatEdit m_format_edit;
};

}  // namespace gpm
