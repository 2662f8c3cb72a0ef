#include "app/snapshot.h"

#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "app/sources/arc_source.h"
#include "app/ui_host.h"
#include "app/views/arc/arc_view.h"
#include "app/workbench.h"

namespace gpm {
namespace {

double MsSince(std::chrono::steady_clock::time_point& t) {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - t).count();
    t = now;
    return ms;
}

}  // namespace

OffscreenRenderer::OffscreenRenderer() = default;
OffscreenRenderer::~OffscreenRenderer() = default;

void OffscreenRenderer::Adopt(std::unique_ptr<UiHost> host, render::Size size) {
    m_host = std::move(host);
    m_size = size;
    m_used = false;
}

render::Image OffscreenRenderer::Render(const AppState& state, std::shared_ptr<const ArcSource> arc,
                                        const ShownResults& shown, int frames, SnapshotTimings* timings) {
    SnapshotTimings local;
    SnapshotTimings& t = timings ? *timings : local;
    t = {};
    auto clock = std::chrono::steady_clock::now();
    Workbench wb(state, RegisteredViews(std::move(arc)));
    wb.SetSynchronous(true);  // the counts the scene asks for, not "counting..."
    if (!shown.arc.empty())
        if (auto* view = dynamic_cast<ArcView*>(wb.FindView("arc"))) view->ShowStoredResults(shown.run, shown.arc);
    t.load_ms = MsSince(clock);
    const render::Size size{state.window_width, state.window_height};
    std::string error;
    if (m_host && (m_size.width != size.width || m_size.height != size.height)) m_host.reset();  // one backend at a time
    if (m_host && m_used && !m_host->Reset(&error)) {
        m_host.reset();
        throw std::runtime_error(error);
    }
    if (!m_host) {
        m_host = UiHost::CreateOffscreen(size, &error);
        if (!m_host) throw std::runtime_error(error);
        m_size = size;
    }
    m_used = true;
    UiHost& host = *m_host;
    t.context_ms = MsSince(clock);
    // Frames until the layout has settled and the atlas holds every character shown;
    // a text that keeps growing cannot hold the snapshot hostage.
    // Only the last frame is drawn; the ones before it let the layout settle.
    for (t.frames = 0; t.frames < frames || (host.Fonts().NeedsRebuild() && t.frames < frames + 4); ++t.frames) {
        const bool last = t.frames + 1 >= frames && !host.Fonts().NeedsRebuild();
        host.Frame(wb, last);
        (t.frames == 0 ? t.first_frame_ms : t.frames_ms) += MsSince(clock);
    }
    if (!wb.Error().empty()) std::fprintf(stderr, "gpm: the view shows an error: %s\n", wb.Error().c_str());
    render::Image image = host.Capture();
    t.capture_ms = MsSince(clock);
    return image;
}

render::Image RenderSceneOffscreen(const AppState& state, const std::string& arc_dir, int frames,
                                   SnapshotTimings* timings) {
    auto clock = std::chrono::steady_clock::now();
    auto source = std::make_shared<const ArcSource>(LoadArcSource(arc_dir, state.data.arc_dir, state.data.split));
    const double load_ms = MsSince(clock);
    for (const auto& e : source->set.errors) std::fprintf(stderr, "gpm: skipped %s\n", e.c_str());
    OffscreenRenderer renderer;
    render::Image image = renderer.Render(state, std::move(source), {}, frames, timings);
    if (timings) timings->load_ms += load_ms;
    return image;
}

}  // namespace gpm
