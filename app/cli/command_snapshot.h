#pragma once
// `gpm snapshot` (a view offscreen to a PNG file) and `gpm tour` (every demo scene).
#include <optional>
#include <string>

#include "app/cli/registry.h"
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
    std::optional<render::Size> size;
    std::string out;
    int frames = 3;  // the third frame is the first whose scrollbars fit their content
    bool timings = false;  // print how long each phase took
};
int RunSnapshot(const SnapshotOptions& options);

// Renders every scene in assets/scenes to `out_dir` and prints the folder.
int RunTour(const std::string& out_dir, const std::string& arc_dir);

}  // namespace gpm
