#pragma once
// The "pcfg-sweep" view: the PCFG benchmark's k x w grid run for the model of the
// inspector's model section and an alphabet (or several random ones), as the
// paper's tables: a heatmap of solve rates and a table with "-" where w >= k, the
// average solve rate (mean over cells), and mean ± sd over alphabets when a run has
// several. Runs go into the experiment store as they finish (app/sweep/pcfg_sweep.h),
// so they are kept across restarts, listed in the navigator, and a cancelled one can
// be resumed; two of them can be shown side by side (e.g. digits against random
// alphabets). Clicking a cell lists its tasks in the prompt pane with each prompt,
// completion and verdict; "Open in PCFG view" shows one task there.
//
// A scene's "runs" are run in place and kept nowhere, so that a snapshot never
// depends on what the store holds.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "app/jobs/job.h"
#include "app/sweep/pcfg_sweep.h"
#include "app/view.h"

namespace gpm {

class SweepModelChain;

// What the inspector edits; PcfgSweepSpecOf turns it into a run's spec.
struct PcfgSweepParams {
    std::vector<int> ks = {1, 2, 4, 8, 16, 32};
    std::vector<int> ws = {0, 1, 3, 7, 15, 31};
    int tasks_per_cell = 100;
    int examples = PcfgTaskOptions{}.examples;
    std::uint64_t seed = 0;           // task i of a cell has seed seed + i
    std::string alphabet = "digits";  // a PcfgViewAlphabets() name
    std::uint64_t random_seed = 0;    // alphabet "random": random:(random_seed + i)
    int alphabet_count = 1;           // alphabet "random": this many alphabets
};
// The alphabet specs the parameters stand for ("digits"; "random:3", "random:4").
std::vector<std::string> PcfgSweepAlphabetSpecs(const PcfgSweepParams& params);

class PcfgSweepView : public View {
public:
    PcfgSweepView();
    ~PcfgSweepView() override;
    std::string Name() const override { return "pcfg-sweep"; }
    std::string Title() const override { return "PCFG sweep"; }

    void DrawNavigator(ViewHost& host) override;
    void DrawCanvas(ViewHost& host) override;
    void DrawInspector(ViewHost& host) override;
    void DrawPromptPane(ViewHost& host) override;

    nlohmann::json SaveState() const override;
    void LoadState(JsonFields& fields) override;
    void OnSceneOpened(ViewHost& host) override;
    std::string TextToDraw() const override;
    std::vector<Shortcut> Shortcuts() const override;
    std::string ShownRunId() const override {
        return m_primary >= 0 && m_primary < static_cast<int>(m_runs.size()) && m_runs[static_cast<size_t>(m_primary)].stored
                   ? m_runs[static_cast<size_t>(m_primary)].run->run.id
                   : "";
    }
    // After File > Import batch results: the runs read again, `id` shown.
    std::string ShowStoredRun(ViewHost& host, const std::string& id) override;
    void Predict(ViewHost& host) override { StartRun(host); }
    void CancelRunning() override { Cancel(); }

    // A run shown in the navigator: stored, or a scene's (kept nowhere). While a
    // worker runs it, the worker writes run->run.status; the UI reads `status` instead.
    struct Shown {
        std::shared_ptr<PcfgRun> run;
        std::vector<ResultRecord> results;
        std::vector<PcfgSummary> summaries;  // per alphabet
        // kRunRunning / kRunFinished / kRunCancelled, or kRunExported / kRunSubmitted
        // (planned as batch files: importable, and resumable live like a cancelled run)
        std::string status;
        bool stored = true;
    };

    // Plans and starts a stored run of the inspector's settings on a worker; errors
    // go to the status bar and change nothing.
    void StartRun(ViewHost& host);
    // Continues a cancelled stored run (index into Runs()).
    void ResumeRun(ViewHost& host, int index);
    void Cancel();
    bool Running() const { return m_job.Running(); }
    // Removes a stored run (index into Runs()) from the store and the list; not the
    // one running. The navigator asks first ("Delete run...").
    void DeleteRun(ViewHost& host, int index);
    // Reads the store's PCFG runs again (the one running stays).
    void ReloadStoredRuns(ViewHost& host);

    // For tests.
    const std::vector<Shown>& Runs() const { return m_runs; }
    int Primary() const { return m_primary; }
    int Compared() const { return m_compare; }
    const PcfgSweepParams& Params() const { return m_params; }
    // Moves finished results from the worker into their run; every frame.
    void Poll(ViewHost& host);

private:
    struct SceneRun {
        std::string model;
        std::string alphabet = "digits";
        std::uint64_t random_seed = 0;
        int alphabet_count = 1;
    };
    // Starts `shown` on a worker, stored: a new run, or (replaces >= 0) the run at
    // that index of m_runs, resumed. Changes nothing when its model cannot be made.
    void Launch(ViewHost& host, Shown shown, const std::string& verb, int replaces);
    // "Use its settings": the run's grid and alphabet into the inspector, if it can
    // hold them.
    void UseSettingsOf(ViewHost& host, const Shown& shown);
    // A scene's runs, in place and kept nowhere.
    void RunSceneRuns(ViewHost& host);
    void Select(int primary, int compare);

    void DrawRunColumn(ViewHost& host, int index, float width, float height, const char* id);
    void DrawDeletePopup(ViewHost& host);
    void DrawCellTasks(ViewHost& host);

    PcfgSweepParams m_params;
    std::string m_ks_edit, m_ws_edit, m_grid_error;
    std::vector<SceneRun> m_scene_runs;
    bool m_compare_scene_runs = false;
    bool m_store_loaded = false;

    std::vector<Shown> m_runs;  // newest first
    int m_primary = -1, m_compare = -1;
    std::string m_selected_id, m_compared_id;  // kept in sessions, found again after a restart

    // The selected cell (prompt pane) and task in it.
    int m_cell_run = -1, m_cell_k = -1, m_cell_w = -1, m_cell_alphabet = 0, m_cell_task = -1;

    std::string m_delete_id;  // the run the "Delete run?" popup asks about

    Job<ResultRecord> m_job;
    std::shared_ptr<SweepModelChain> m_chain;  // the running sweep's, for its cache figures
    std::string m_running_id;
};

}  // namespace gpm
