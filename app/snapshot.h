#pragma once
// Rendering a scene offscreen: the one path behind `gpm snapshot`, `gpm tour` and the
// golden-image tests, so a golden checks exactly what users export.
#include <string>

#include "app/app_state.h"
#include "render/backend.h"

namespace gpm {

// Loads the scene's tasks (`arc_dir` overrides the scene's folder), draws frames until
// the layout and the font atlas have settled, and returns the last frame.
// Throws InputError for bad scenes and data; std::runtime_error when no GL context
// can be made.
struct SnapshotTimings {
    double load_ms = 0, context_ms = 0, first_frame_ms = 0, frames_ms = 0, capture_ms = 0;
    int frames = 0;
};
render::Image RenderSceneOffscreen(const AppState& state, const std::string& arc_dir, int frames = 3,
                                   SnapshotTimings* timings = nullptr);

}  // namespace gpm
