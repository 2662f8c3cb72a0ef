#pragma once
// `gpm snapshot` (a view offscreen to a PNG file) and `gpm tour` (every demo scene).
#include <optional>
#include <string>

#include "app/cli/output_guard.h"
#include "app/cli/registry.h"
#include "app/snapshot.h"
#include "app/sweep/arc_sweep.h"
#include "render/backend.h"

namespace gpm {

void AddSnapshotCommands(CliRegistry& cli);

struct SnapshotOptions {
    std::string scene;   // a scene file, or
    std::string view;    // a view name ("arc") with the options below
    std::string task;
    std::optional<int> test_index;
    std::string arc_dir;
    std::string split;   // "" = the scene's or "all"
    std::string format;
    std::string alphabet;  // a spec (ParseAlphabetSpec): digits, paper, random:SEED, a file
    std::string model;
    bool predict = false;
    bool show_truth = false;
    std::string run;    // a stored ARC run (id or "last") whose answers are shown; no model is asked
    std::string store;  // --store for --run
    std::optional<render::Size> size;
    std::string out;
    int frames = 3;  // the third frame is the first whose scrollbars fit their content
    bool timings = false;  // print how long each phase took
    std::string command = "snapshot";  // names the command in messages ("export")
};
int RunSnapshot(const SnapshotOptions& options);

// What a snapshot draws besides its scene, loaded once (batch export shares it between
// images): the tasks and, with --run, the run and its results over those tasks.
struct SnapshotData {
    std::shared_ptr<const ArcSource> arc;
    std::optional<StoredArcRun> run;
    ShownResults shown;
    std::string warning;  // results left out (ArcResultsOver)
};
// The scene (or view) with the options applied; the run's format and alphabet unless
// --format / --alphabet say otherwise. Throws InputError naming what is wrong.
AppState SnapshotScene(const SnapshotOptions& options, const std::optional<StoredArcRun>& run);
// With --run: opens the store read-only and reads the run. Returns the exit code of
// a store that cannot be opened (the message printed), else 0. Throws InputError.
int OpenSnapshotRun(const SnapshotOptions& options, std::unique_ptr<ExperimentStore>* store,
                    std::optional<StoredArcRun>* run);
// Loads the scene's tasks (on `threads`: see LoadArcTasks) and the run's results over
// them. Throws InputError / StoreError.
SnapshotData LoadSnapshotData(const SnapshotOptions& options, const AppState& scene, ExperimentStore* store,
                              const std::optional<StoredArcRun>& run, int threads = 0);
// The scene file, the tasks, an alphabet file and the store: what an output must not
// overwrite.
ReadPaths SnapshotReadPaths(const SnapshotOptions& options, const AppState& scene);

// Renders every scene in assets/scenes to `out_dir` and prints the folder.
int RunTour(const std::string& out_dir, const std::string& arc_dir);

}  // namespace gpm
