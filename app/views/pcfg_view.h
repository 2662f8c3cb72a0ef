#pragma once
// The "pcfg" view: one task of the PCFG benchmark (tasks/transform/pcfg.h). The
// program in prefix notation and as an indented tree; the examples and the query as
// chips coloured by symbol with the alphabet's token on them; after Predict, the
// model's answer against the truth with the wrong positions marked. The prompt pane
// shows the exact prompt and the completion. The model is the shared one of the
// inspector's model section (host.PanelModel()).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/jobs/job.h"
#include "app/view.h"
#include "app/views/pcfg_choices.h"
#include "app/views/result_origin.h"
#include "tasks/transform/pcfg.h"
#include "tasks/transform/pcfg_eval.h"

namespace gpm {

class PcfgView : public View {
public:
    PcfgView();
    ~PcfgView() override;
    std::string Name() const override { return "pcfg"; }
    std::string Title() const override { return "PCFG sequences"; }

    void DrawNavigator(ViewHost& host) override;
    void DrawCanvas(ViewHost& host) override;
    void DrawInspector(ViewHost& host) override;
    void DrawPromptPane(ViewHost& host) override;

    nlohmann::json SaveState() const override;
    void LoadState(JsonFields& fields) override;
    void OnSceneOpened(ViewHost& host) override;
    std::string TextToDraw() const override;
    void Predict(ViewHost& host) override;

    // Shows this task (the sweep view's "Open in PCFG view"); an invalid choice
    // shows its problem in place, like one typed into the inspector.
    void Show(const PcfgViewParams& params) {
        m_result.reset();
        Choose(params);
    }

    // For tests.
    const PcfgViewParams& Params() const { return m_params; }
    const PcfgViewParams& Edit() const { return m_edit; }
    const PcfgTask& Task() const { return m_task; }
    const PcfgPromptSettings& PromptSettings() const { return m_settings; }
    const std::string& Prompt() const { return m_prompt; }
    const std::string& Problem() const { return m_error; }
    const std::optional<PcfgTaskResult>& Result() const { return m_result; }
    bool Running() const { return m_job.Running(); }
    // Why the shown result is not the panel model's answer ("" when it is, or none is
    // shown). A prompt change drops the result instead: it would be scored against
    // another truth.
    std::string StaleReason(ViewHost& host) const;

private:
    // Regenerates task, alphabet and prompt when the parameters changed; drops a
    // result that belongs to another prompt.
    void Refresh();
    // Takes a finished server answer if it is for the prompt shown now.
    void Poll(ViewHost& host);
    // Sets the parameters (the inspector's copy follows).
    void Choose(const PcfgViewParams& params);
    // Stops the server request in flight, if any.
    void CancelPrediction();

    void DrawExamples(ViewHost& host);
    void DrawPrediction(ViewHost& host);

    PcfgViewParams m_params;
    PcfgViewParams m_edit;  // what the inspector shows; may be invalid while typed
    bool m_predict_on_open = false;

    PcfgViewParams m_generated_for;
    bool m_generated = false;
    PcfgTask m_task;
    PcfgPromptSettings m_settings;
    std::string m_prompt, m_error, m_warnings;
    std::vector<std::string> m_tree;
    std::string m_prefix;

    std::optional<PcfgTaskResult> m_result;
    ModelOrigin m_result_origin;  // the model that gave m_result
    Job<PcfgTaskResult> m_job;
    ModelOrigin m_job_origin;
};

}  // namespace gpm
