#pragma once
// Where ARC tasks come from: --arc-dir, else the scene's data.arc_dir, else
// $GPM_ARC_DIR, else the demo tasks shipped in assets/demo/arc.
#include <string>
#include <vector>

#include "tasks/transform/arc_task.h"

namespace gpm {

std::string AssetDir();      // $GPM_ASSET_DIR or the source tree's assets/
std::string DemoArcDir();    // AssetDir()/demo/arc

struct ArcSource {
    std::string path;   // what was loaded
    std::string label;  // shown in the UI: "demo tasks" or the path
    std::string split = "all";  // training | evaluation | all, as loaded
    ArcTaskSet set;
};

// The tokens of an alphabet spec (digits, spaced-digits, letters, paper, random:SEED
// or an alphabet file) as AppState keeps them ({} for the digits), checked against the
// format. Throws InputError saying what is wrong.
std::vector<std::string> ArcAlphabetTokens(const std::string& spec, const std::string& format);

// Picks the folder by the rules above and loads it (`threads`: see LoadArcTasks).
// Throws InputError.
ArcSource LoadArcSource(const std::string& cli_dir, const std::string& scene_dir, const std::string& split,
                        int threads = 0);

}  // namespace gpm
