#pragma once
// `gpm export arc` and `gpm export pcfg`: many views offscreen to PNG files, by --jobs
// worker processes that each keep one renderer; optionally a contact sheet and an
// HTML index of the images with their verdicts.
//   - arc: one PNG per test input of every chosen task, each drawn exactly as
//     `gpm snapshot --view arc --task ID --test N [--run R] [--show-truth]` draws it
//     (the same SnapshotScene and OffscreenRenderer);
//   - pcfg: one PNG per cell (k, w) and alphabet of a stored PCFG run: the PCFG sweep
//     view with that run selected and that cell's tasks in the prompt pane, as
//     `gpm snapshot --scene` draws a scene with the same "pcfg-sweep" section;
//   - sinusoid: one PNG per stored trial of a sinusoid run: the sinusoid view with the
//     setting's stored trials and that trial selected, as `gpm snapshot --scene` draws
//     a scene with the same "sinusoid" section (SinusoidTrialSection).
#include <string>

#include <nlohmann/json.hpp>

#include "app/cli/registry.h"
#include "app/sweep/sinusoid_run.h"

namespace gpm {

void AddExportCommands(CliRegistry& cli);

// What every export takes.
struct ExportOutput {
    std::string out_dir;
    std::string size;   // WxH, "" = 1280x800
    int jobs = 0;       // worker processes; 0 = the cores
    std::string sheet;  // contact sheet PNG ("" = none); the HTML index goes beside it
    bool quiet = false;
    bool timings = false;  // each worker prints where its time went
};

struct ExportArcOptions {
    ExportOutput output;
    std::string arc_dir;
    std::string split;          // "" = all
    std::string run;            // a stored ARC run whose answers are shown
    std::string store;
    std::string tasks = "all";  // comma-separated ids, or all
    bool show_truth = false;
};
int RunExportArc(const ExportArcOptions& options);

struct ExportPcfgOptions {
    ExportOutput output;
    std::string run = "last";  // a stored PCFG run
    std::string store;
};
int RunExportPcfg(const ExportPcfgOptions& options);

struct ExportSinusoidOptions {
    ExportOutput output;
    std::string run = "last";  // a stored sinusoid run
    std::string store;
};
int RunExportSinusoid(const ExportSinusoidOptions& options);

// The file name of one ARC test input's image: "007bbfb7_0.png".
std::string ExportImageName(const std::string& task_id, int test_index);
// One PCFG cell's: "pcfg_a0_k04_w01.png" (alphabet index, k, w).
std::string ExportPcfgImageName(int alphabet, int k, int w);
// The "pcfg-sweep" section that shows that cell of run `run_id`.
nlohmann::json PcfgCellSection(const std::string& run_id, int alphabet, int k, int w);
// One sinusoid trial's: "sinusoid_xsin_p5_t03.png" (family, periods, trial).
std::string ExportSinusoidImageName(const std::string& family, const std::string& periods, int trial);
// The "sinusoid" section that shows trial `trial` of setting `setting` of a stored run.
nlohmann::json SinusoidTrialSection(const SinusoidRun& run, size_t setting, int trial);

}  // namespace gpm
