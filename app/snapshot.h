#pragma once
// Rendering a scene offscreen: the one path behind `gpm snapshot`, `gpm tour`,
// `gpm export` and the golden-image tests, so a golden checks exactly what users export.
#include <memory>
#include <string>
#include <vector>

#include "app/app_state.h"
#include "render/backend.h"
#include "app/store/experiment_store.h"
#include "tasks/transform/arc_eval.h"

namespace gpm {

struct ArcSource;
class UiHost;

struct SnapshotTimings {
    double load_ms = 0, context_ms = 0, first_frame_ms = 0, frames_ms = 0, capture_ms = 0;
    int frames = 0;
};

// What a view shows besides the scene: a stored run's results (export, snapshot --run).
struct ShownResults {
    std::vector<ArcTaskResult> arc;
    RunRecord run;  // the run they come from: the view names it and counts it
};

// Draws scenes one after another with one backend. Every image starts from a fresh
// ImGui context (UiHost::Reset), so it is the image a new process would draw; only the
// context is reused. The Workbench is made before the context, as it always was.
class OffscreenRenderer {
public:
    OffscreenRenderer();
    ~OffscreenRenderer();
    OffscreenRenderer(const OffscreenRenderer&) = delete;
    OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

    // Draws frames over `arc` until the layout and the font atlas have settled and
    // returns the last frame (the third is the first whose scrollbars fit their content).
    // Throws InputError for a scene the views refuse; std::runtime_error when no GL
    // context can be made.
    render::Image Render(const AppState& state, std::shared_ptr<const ArcSource> arc, const ShownResults& shown,
                         int frames = 3, SnapshotTimings* timings = nullptr);

    // Draws with `host` (just created, of `size`) instead of making one.
    void Adopt(std::unique_ptr<UiHost> host, render::Size size);

private:
    std::unique_ptr<UiHost> m_host;
    render::Size m_size;
    bool m_used = false;  // the host drew an image: Reset before the next
};

// Loads the scene's tasks (`arc_dir` overrides the scene's folder) and renders it once.
// Throws InputError for bad scenes and data; std::runtime_error when no GL context
// can be made.
render::Image RenderSceneOffscreen(const AppState& state, const std::string& arc_dir, int frames = 3,
                                   SnapshotTimings* timings = nullptr);

}  // namespace gpm
