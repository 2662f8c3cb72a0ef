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

// Reads a folder's ARC files on up to `threads` threads (0: one a core, at most 4) in
// contiguous parts joined in order: the set and its errors are those of one thread.
// Parsing is most of loading a corpus (800 files: ~70 ms on one core).
ArcFileLoader ParallelArcFileLoader(int threads = 0);

// Picks the folder by the rules above and loads it with ParallelArcFileLoader(threads).
// Throws InputError.
ArcSource LoadArcSource(const std::string& cli_dir, const std::string& scene_dir, const std::string& split,
                        int threads = 0);

}  // namespace gpm
