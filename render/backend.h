#pragma once
// Where frames are drawn:
//   - offscreen, by default: the software rasteriser (render/software_raster.h), which
//     follows llvmpipe to within a level in a few pixels, with no GL library opened;
//   - offscreen with GL: OSMesa or EGL surfaceless (libOSMesa / libEGL opened at run time);
//   - window: GLFW (which opens libGL itself).
// The GL backends share one ImGui OpenGL 3 renderer, so a window and a snapshot look
// the same. No GL library is linked: every GL entry point is loaded through the
// backend's own get-proc-address (docs/ARCHITECTURE.md, platform facts).
//
// Use:
//   auto backend = CreateOffscreenBackend({1280, 800}, &error);   // ImGui context must exist
//   backend->NewFrame(); ImGui::NewFrame(); ...draw...; ImGui::Render();
//   backend->RenderDrawData(ImGui::GetDrawData());
//   Image image = backend->Capture();   // before Present()
//   backend->Present();
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

struct ImDrawData;
struct ImGuiContext;

namespace gpm::render {

struct Size {
    int width = 1280;
    int height = 800;
};

// Tightly packed RGBA8, top row first, alpha 255.
struct Image {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba;
};

struct Rgb8 {
    std::uint8_t r = 0;
    std::uint8_t g = 0;
    std::uint8_t b = 0;
};

// Every frame is cleared to this colour before ImGui draws, in every backend.
inline constexpr Rgb8 kBackground{0x1C, 0x1E, 0x22};

class Backend {
public:
    virtual ~Backend() = default;
    virtual const char* Name() const = 0;  // "software", "osmesa", "egl" or "glfw"
    // Pumps window events and prepares the renderer. Sets io.DisplaySize (and, for the
    // window, DeltaTime and input). Returns false when the user closed the window.
    virtual bool NewFrame() = 0;
    // Clears to the background colour and draws ImGui's draw data.
    virtual void RenderDrawData(ImDrawData* draw_data) = 0;
    // The frame just rendered, top row first, alpha forced to 255 (GL: read back;
    // software: rasterised now).
    virtual Image Capture() = 0;
    // Shows the frame (swap buffers); a no-op offscreen.
    virtual void Present() = 0;
    // Re-uploads the font atlas after it was rebuilt (see FontSet).
    virtual void ReloadFontTexture() = 0;
    virtual Size FramebufferSize() const = 0;
    virtual bool IsWindow() const = 0;
    // What draws, e.g. "4.5 (Core Profile) Mesa 22.3.6, llvmpipe (...)" or the software
    // rasteriser: logs and test messages name it.
    virtual std::string ContextDescription() const { return {}; }
    // Lets go of the GL context (if any) on this thread, so that another thread can use
    // the backend from then on (a host made on a thread while data loads: gpm snapshot).
    virtual void ReleaseThread() {}
    // Makes the renderer's device objects (GL: shaders, font texture; software: the
    // atlas' copy) now rather than in the first frame (on the thread that makes the
    // host, while data loads).
    virtual void PrepareDeviceObjects() {}
    // Frames at another size than the backend's (Export view as PNG at a chosen size):
    // from BeginTarget, with another ImGui context current (one that shares the font
    // atlas), NewFrame and RenderDrawData draw into an offscreen framebuffer of `size`;
    // EndTarget, with that context still current, reads the frame back and undoes it.
    virtual bool BeginTarget(Size size, std::string* error) = 0;
    virtual Image EndTarget() = 0;
    // Moves the renderer's bindings from the ImGui context `previous` to the current
    // one (a fresh context; the caller destroys `previous` afterwards), keeping the
    // backend (and its GL context, if any): the next frames come out exactly as from a
    // new backend, without the cost of making one (batch export draws every image this way). Offscreen only: the
    // window answers false and sets *error.
    virtual bool Rebind(ImGuiContext* /*previous*/, std::string* error) {
        *error = std::string(Name()) + " cannot move to another ImGui context";
        return false;
    }
};

// The ImGui context must exist before a backend is created; a GL backend installs the
// ImGui platform/renderer bindings on it and removes them when destroyed (the software
// one only sets ImGuiBackendFlags_RendererHasVtxOffset, as the GL renderer does).
// Offscreen: the software rasteriser (render/software_raster.h), unless GPM_OFFSCREEN
// names osmesa or egl (llvmpipe through OSMesa, or through EGL surfaceless, for Mesa
// 25.1 and later, which have no OSMesa). Goldens hold for the software rasteriser and
// OSMesa alike; EGL differs from OSMesa by up to 2 levels in a few pixels.
std::unique_ptr<Backend> CreateOffscreenBackend(Size size, std::string* error);
// Whether CreateOffscreenBackend draws on the CPU (no GL library opened): then making
// one costs little, and the cores are free for the data meanwhile.
bool OffscreenIsSoftware();
std::unique_ptr<Backend> CreateWindowBackend(Size size, const std::string& title, std::string* error);

// True when a window can be opened (a display is set and GLFW initialises).
bool WindowSystemAvailable();

}  // namespace gpm::render
