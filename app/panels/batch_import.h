#pragma once
// File > Import batch results: the window's `gpm batch import` (app/batch/batch_run.h).
// The user picks a run planned as batch files (exported or submitted) and the result
// files a batch engine wrote (OpenAI Batch API, vllm run-batch); the import runs on a
// job (progress in the status bar, Esc cancels between items) and its report is
// shown; the view then shows the run when it can (View::ShowStoredRun).
#include <string>
#include <vector>

#include "app/batch/batch_run.h"
#include "app/jobs/job.h"
#include "widgets/file_browser.h"

namespace gpm {

class Workbench;

class BatchImportDialog {
public:
    // Opens the dialog on the next frame, on `run` ("" = the newest batch run).
    void Open(const std::string& run) { m_open = true, m_run = run; }
    // The dialog while it is open, and the job's end (status, the view's run).
    void Draw(Workbench& wb);
    bool Running() const { return m_job.Running(); }
    void Cancel() { m_job.Cancel(); }
    // For tests.
    std::string& RunId() { return m_run; }
    std::string& Path() { return m_path; }
    const std::string& Report() const { return m_report; }
    // Starts the import of Path() into RunId(); "" or why not.
    std::string Start(Workbench& wb);

private:
    bool m_open = false;
    std::string m_run, m_path, m_report, m_error;
    std::vector<RunListing> m_runs;  // batch runs in the store, read when the dialog opens
    Job<BatchImportReport> m_job;
    std::string m_job_run;
};

}  // namespace gpm
