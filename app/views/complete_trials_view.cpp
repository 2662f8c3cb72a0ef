#include "app/views/complete_trials_view.h"

#include <imgui.h>

#include "app/ui/colours.h"
#include "app/ui/fields.h"
#include "app/ui/header.h"
#include "app/ui/text.h"
#include "tasks/complete/completion_run.h"
#include "widgets/tooltip.h"

namespace gpm {

using namespace complete_ui;

void SeriesTrialsView::OnSceneOpened(ViewHost& host) {
    if (m_run_on_open) Run(host);
}

std::optional<ViewProgress> SeriesTrialsView::Progress() const {
    if (!m_runner.Running()) return std::nullopt;
    return ViewProgress{m_runner.Fraction(),
                        "trial " + std::to_string(m_runner.Done()) + " of " + std::to_string(m_runner.Total())};
}

void SeriesTrialsView::Run(ViewHost& host) {
    Refresh();
    if (!m_error.empty()) {
        host.SetError(m_error);
        return;
    }
    m_trials.clear();
    m_selected = -1;
    m_failure.clear();
    m_trials_model = m_model;
    m_trials_origin = OriginOf(SpecOf(host));
    m_trials_settings = m_settings;
    m_trials_run.clear();
    const std::string problem = m_runner.Start(host, m_model, m_task, m_settings);
    if (!problem.empty()) {
        host.SetError(problem);
        return;
    }
    Poll();
    if (!m_runner.Running()) host.SetStatus(m_task.label + ": " + SummaryLine(Summarise(m_trials)) + " (" + m_model + ")");
}

ModelSpec SeriesTrialsView::SpecOf(ViewHost& host) const {
    ModelSpec spec = host.CurrentModelSpec();
    spec.name = m_model;
    return spec;
}

std::string SeriesTrialsView::StaleReason(ViewHost& host) const {
    if (m_trials.empty()) return "";
    const std::string model = ModelDifference(m_trials_origin, OriginOf(SpecOf(host)));
    if (!model.empty()) return model;
    return SettingsDifference(m_trials_settings, m_settings);
}

void SeriesTrialsView::Poll() {
    if (m_runner.Poll(m_trials, m_failure)) RebuildPlotData();
}

void SeriesTrialsView::DiscardTrials() {
    m_runner.Discard();
    m_trials.clear();
    m_failure.clear();
    m_selected = -1;
    m_trials_run.clear();
}

void SeriesTrialsView::DrawRunSections(ViewHost& host, int dims) {
    const ImGuiTreeNodeFlags open = ImGuiTreeNodeFlags_DefaultOpen;
    if (ImGui::CollapsingHeader("Prompt format", open)) FormatSettings(m_format_edit, m_settings, dims);
    if (ImGui::CollapsingHeader("Model and trials", open)) {
        ui::ModelPicker(host, Name().c_str(), m_model);
        TrialSettings(m_settings);
    }
}

std::string SeriesTrialsView::TrialsWord() const {
    return std::to_string(m_settings.trials) + (m_settings.trials == 1 ? " trial" : " trials");
}

bool SeriesTrialsView::DrawRunHeader(ViewHost& host, const std::string& title, const std::string& detail,
                                     const std::string& idle) {
    if (!m_error.empty()) {
        ui::WrappedText(ui::kRed, m_error);
        return false;
    }
    ui::HeaderLine(title, detail, 110.0f);
    bool cancel = false;
    if (ui::RunButton((Name() + "/run").c_str(), m_runner.Running(), &cancel)) Run(host);
    if (cancel) m_runner.Cancel();
    if (m_runner.Running()) {
        const std::string label = "trial " + std::to_string(m_runner.Done()) + " of " + std::to_string(m_runner.Total());
        ImGui::ProgressBar(m_runner.Fraction(), ImVec2(-1, 0), label.c_str());
    } else if (!m_trials.empty()) {
        const std::string stale = StaleReason(host);
        ImGui::TextColored(ui::kBlue, "%s", (m_trials_model + (m_trials_run.empty() ? "" : " \u00B7 run " + m_trials_run)).c_str());
        ImGui::SameLine();
        const std::string summary = SummaryLine(Summarise(m_trials));
        const std::string shown = ui::FitText(summary, ImGui::GetContentRegionAvail().x);
        if (stale.empty()) ImGui::TextUnformatted(shown.c_str());
        else ImGui::TextDisabled("%s", shown.c_str());
        if (shown != summary && ImGui::IsItemHovered()) widgets::Tooltip("%s", summary.c_str());
        DrawStaleNote(stale, "F5 to run again", Name() + "/stale");
    } else {
        ImGui::TextDisabled("%s", idle.c_str());
    }
    if (!m_failure.empty()) ui::WrappedText(ui::kRed, "the run stopped: " + m_failure);
    return true;
}

}  // namespace gpm
