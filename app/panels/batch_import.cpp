#include "app/panels/batch_import.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include "app/store/experiment_store.h"
#include "app/ui/colours.h"
#include "app/ui/keys.h"
#include "app/ui/text.h"
#include "app/workbench.h"
#include "tasks/core/error.h"
#include "widgets/item_registry.h"
#include "widgets/tooltip.h"

namespace gpm {
namespace {

constexpr const char* kTitle = "Import batch results";

bool IsBatchRun(const RunRecord& run) {
    return run.status == kRunExported || run.status == kRunSubmitted || run.status == kRunRunning ||
           run.status == kRunCancelled;
}

}  // namespace

std::string BatchImportDialog::Start(Workbench& wb) {
    if (m_job.Running()) return "an import is running: wait for it or cancel it (Esc)";
    ExperimentStore* store = wb.Store();
    if (!store) return "no experiment store: results cannot be imported";
    if (m_path.empty()) return "choose the results file (.jsonl) a batch engine wrote";
    if (m_path == store->Path()) return m_path + " is the experiment store, not a results file";
    std::vector<BatchOutputFile> files;
    BatchPlan plan;
    try {
        files.push_back(ReadBatchOutputFile(m_path));
        plan = OpenBatchPlan(*store, m_run.empty() ? "last" : m_run);
        RequireLinesOfRun(files, {m_path}, plan.run.id);
    } catch (const std::exception& e) {
        return e.what();
    }
    m_job_run = plan.run.id;
    m_report = files[0].truncated.empty() ? "" : "warning: " + files[0].truncated;
    const int total = static_cast<int>(plan.keys.size());
    return m_job.Start({.name = "Importing into run " + plan.run.id, .total = total},
                       [plan, files, store](Job<BatchImportReport>::Context& job) {
                           job.Emit(ImportBatch(plan, *store, files, CachePolicy::Auto, &job.CancelFlag()));
                       });
}

void BatchImportDialog::Draw(Workbench& wb) {
    // The end of an import: its report, and the run in the view.
    Job<BatchImportReport>::Update update = m_job.Poll();
    for (const BatchImportReport& r : update.results) {
        m_report = (m_report.empty() ? "" : m_report + "\n") + DescribeImport(r, m_job_run);
        for (const std::string& u : r.unchecked) m_report += "\nwarning: cannot check the answers against their requests: " + u;
        wb.SetStatus(DescribeImport(r, m_job_run));
        if (View* view = wb.ActiveView())
            if (const std::string why = view->ShowStoredRun(wb, m_job_run); !why.empty()) m_report += "\n" + why;
    }
    if (!update.failure.empty()) m_error = "the import stopped: " + update.failure;

    if (m_open) {
        m_open = false;
        m_error.clear();
        m_runs.clear();
        if (ExperimentStore* store = wb.Store()) {
            try {
                for (const RunListing& r : store->ListRuns(200))
                    if (r.run.family != "improve" && r.run.family != "clicker" && IsBatchRun(r.run)) m_runs.push_back(r);
            } catch (const std::exception& e) {
                m_error = e.what();
            }
        }
        if (m_run.empty() && !m_runs.empty()) m_run = m_runs.front().run.id;
        ImGui::OpenPopup(kTitle);
    }
    if (!ImGui::BeginPopupModal(kTitle, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
    ImGui::TextUnformatted("The results file of a run planned with gpm batch export (OpenAI Batch API or vllm run-batch):");
    ImGui::TextUnformatted("run");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(480);
    if (ImGui::BeginCombo("##batch_run", m_run.empty() ? "(no batch run in the store)" : m_run.c_str())) {
        for (const RunListing& r : m_runs) {
            const std::string label = r.run.id + "  " + r.run.family + "  " + r.run.model + "  " + r.run.status + ", " +
                                      std::to_string(r.stats.done) + "/" + std::to_string(r.run.item_count);
            if (ImGui::Selectable(label.c_str(), r.run.id == m_run)) m_run = r.run.id;
        }
        ImGui::EndCombo();
    }
    widgets::RecordItem("batch_import/run");
    ImGui::TextUnformatted("file");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(480 - ImGui::GetFontSize() * 5.0f);
    ImGui::InputTextWithHint("##batch_file", "results.jsonl", &m_path);
    widgets::RecordItem("batch_import/path");
    ImGui::SameLine();
    widgets::BrowseButton("batch_import", m_path, {.extensions = {".jsonl", ".json"}});
    if (m_job.Running())
        ImGui::TextColored(ui::kAmber, "importing into run %s: %d items (Cancel stops between items)", m_job_run.c_str(),
                           m_job.Total());
    if (!m_report.empty()) ui::WrappedText(ui::kGreen, m_report);
    if (!m_error.empty()) ui::WrappedText(ui::kRed, m_error);
    ImGui::BeginDisabled(m_job.Running());
    if (ImGui::Button("Import")) m_error = Start(wb);
    ImGui::EndDisabled();
    widgets::RecordItem("batch_import/import");
    if (ImGui::IsItemHovered())
        widgets::Tooltip("Decodes, scores and stores each result as a live sweep would; importing the same file "
                         "again changes nothing");
    ImGui::SameLine();
    if (m_job.Running()) {
        if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(keys::kEscape)) m_job.Cancel();
    } else if (ImGui::Button("Close") || ImGui::IsKeyPressed(keys::kEscape)) {
        ImGui::CloseCurrentPopup();
    }
    widgets::RecordItem("batch_import/close");
    ImGui::EndPopup();
}

}  // namespace gpm
