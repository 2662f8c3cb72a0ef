#pragma once
// What the sequence-completion views (sinusoid, sinusoid-sweep, loops, sweeping)
// share: their colours, the model and prompt-format sections of the inspector, the
// trial table, the prompt pane with the raw completions, scene fields, and a runner
// that asks a model for the trials of one task, on a worker for servers and in
// place for the built-in baselines (which answer in milliseconds).
#include <memory>
#include <string>
#include <vector>

#include <imgui.h>
#include <nlohmann/json.hpp>

#include "app/jobs/job.h"
#include "app/ui/colours.h"
#include "app/ui/fields.h"
#include "app/ui/header.h"
#include "app/ui/text.h"
#include "tasks/complete/completion_run.h"
#include "tasks/core/json_fields.h"
#include "widgets/plot.h"

namespace gpm {

class ViewHost;

namespace complete_ui {

// Series colours: the same meaning in every completion view.
inline const ImU32 kContextColour = IM_COL32(222, 224, 230, 255);
inline const ImU32 kTruthColour = IM_COL32(255, 168, 64, 255);
inline const ImU32 kTrialColour = IM_COL32(86, 168, 255, 80);
inline const ImU32 kMedianColour = IM_COL32(86, 168, 255, 255);
inline const ImU32 kContextShade = IM_COL32(150, 160, 190, 26);
inline const ImU32 kPredictionShade = IM_COL32(255, 168, 64, 18);
using ui::kAmber;
using ui::kGreen;
using ui::kRed;

widgets::PlotStyle ContextStyle();
widgets::PlotStyle TruthStyle();
widgets::PlotStyle TrialStyle();
widgets::PlotStyle MedianStyle();

// ---- scene fields (strict: the caller rejects unknown keys) ----------------------
// Reads "model", "trials", "temperature", "seed", "band", "fill" and "format" into
// copies; throws InputError naming the field (ValidateCompletionSettings included).
void ReadRunFields(JsonFields& fields, std::string& model, CompletionSettings& settings, int dims);
void WriteRunFields(nlohmann::json& out, const std::string& model, const CompletionSettings& settings);
// "scene: sinusoid" for a JsonFields reading that object, to prefix messages of
// validators that name fields themselves ("scene: sinusoid.b: ...").
std::string FieldsWhere(const JsonFields& fields);

// ---- inspector sections ----------------------------------------------------------
// Trials, temperature, seed, DTW band. Returns true when something changed.
bool TrialSettings(CompletionSettings& settings);
// What the separator fields show while the user types ("\\n" for a newline), and
// why the typed format is refused; the settings keep the last valid format.
struct FormatEdit {
    std::string step_separator, dim_separator, error;
    bool loaded = false;
};
// Separators, digit spacing and the fill policy. Returns true when settings changed.
bool FormatSettings(FormatEdit& edit, CompletionSettings& settings, int dims);

// ---- canvas pieces ------------------------------------------------------------------
// The per-trial table (trial, DTW, MAE, MSE, invalid %, finish) with the median row.
// `selected` is the highlighted trial (-1 = none); clicking a row selects it.
// `model` names what produced the trials: a baseline's wall-clock milliseconds are
// not shown (they say nothing about a model, and would make snapshots differ).
void TrialTable(const char* id, const std::vector<TrialResult>& trials, const std::string& model, int& selected,
                float height);
// What differs between the settings trials ran with and the inspector's now ("" when
// nothing that changes them): "ran with temperature 0.7 (now 0), 11 trials (now 5)".
std::string SettingsDifference(const CompletionSettings& made, const CompletionSettings& now);
// "median DTW 12.3 (mean 13.1 ± 2.0 over 11 trials), 0.0% invalid" or "not run".
std::string SummaryLine(const TrialSummary& summary);


// ---- the prompt pane ----------------------------------------------------------------
// The exact prompt (long prompts shown in part; Copy takes all of it) beside the raw
// completion of every trial with what the decoder made of it.
// `prompt_tokens` < 0: counted here (pass a cached count for long prompts).
void PromptPane(ViewHost& host, const std::string& id, const std::string& prompt, const std::vector<TrialResult>& trials,
                const std::string& model, int& selected, int prompt_tokens = -1);

// ---- running trials -----------------------------------------------------------------
// One run = the trials of one task. Baselines run in place; other models on a
// worker, with progress and cancellation between trials.
class TrialRunner {
public:
    // Starts (or runs) the trials. Returns "" or the reason it could not start.
    std::string Start(ViewHost& host, const std::string& model, const SeriesTask& task, const CompletionSettings& settings);
    // Moves finished trials into `trials`, and a failure of the run into `failure`;
    // call every frame. True when something changed.
    bool Poll(std::vector<TrialResult>& trials, std::string& failure);
    bool Running() const { return m_job.Running(); }
    float Fraction() const { return m_job.Fraction(); }
    void Cancel() { m_job.Cancel(); }
    // Cancels and drops whatever the worker still delivers (the task changed).
    void Discard() { m_job.Discard(); }
    int Done() const { return m_job.Done(); }
    int Total() const { return m_job.Total(); }

private:
    Job<TrialResult> m_job;
};

// Creates a model by name through app/model_factory.h, with the server settings of
// the workbench's model panel; nullptr with *error.
std::unique_ptr<Model> MakeModel(ViewHost& host, const std::string& name, std::string* error);

// Text the completions may hold, for the font atlas (capped).
std::string TrialText(const std::vector<TrialResult>& trials);

}  // namespace complete_ui
}  // namespace gpm
