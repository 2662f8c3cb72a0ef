// Offscreen frames through EGL on Mesa's surfaceless platform (llvmpipe without a
// display or a DRM device), opened with dlopen like OSMesa. There is no window
// surface: every frame is drawn into a framebuffer object of ours and read back with
// glReadPixels. OSMesa is gone from Mesa 25.1 on; this backend is its replacement
// (GPM_OFFSCREEN=egl, or when libOSMesa cannot be opened).
#include "render/egl_backend.h"

#include <dlfcn.h>
#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include <cstdint>
#include <cstdio>
#include <map>
#include <mutex>

#include "render/gl_functions.h"

namespace gpm::render::detail {
namespace {

// From <EGL/egl.h> and <EGL/eglext.h>, spelled here so that the build needs no EGL
// headers (as for OSMesa).
using EglDisplay = void*;
using EglConfig = void*;
using EglContext = void*;
using EglSurface = void*;
using EglInt = int;
constexpr EglInt kEglNone = 0x3038;
constexpr EglInt kEglRenderableType = 0x3040;
constexpr EglInt kEglOpenGlBit = 0x0008;
constexpr EglInt kEglRedSize = 0x3024, kEglGreenSize = 0x3023, kEglBlueSize = 0x3022, kEglAlphaSize = 0x3021;
constexpr EglInt kEglOpenGlApi = 0x30A2;
constexpr EglInt kEglContextMajorVersion = 0x3098, kEglContextMinorVersion = 0x30FB;
constexpr EglInt kEglContextOpenGlProfileMask = 0x30FD, kEglContextOpenGlCoreProfileBit = 0x0001;
constexpr EglInt kEglPlatformSurfacelessMesa = 0x31DD;

struct EglApi {
    GlProc (*GetProcAddress)(const char* name) = nullptr;
    EglDisplay (*GetPlatformDisplay)(unsigned platform, void* native, const std::intptr_t* attributes) = nullptr;
    unsigned (*Initialize)(EglDisplay display, EglInt* major, EglInt* minor) = nullptr;
    unsigned (*Terminate)(EglDisplay display) = nullptr;
    unsigned (*BindApi)(unsigned api) = nullptr;
    unsigned (*ChooseConfig)(EglDisplay display, const EglInt* attributes, EglConfig* configs, EglInt size,
                             EglInt* count) = nullptr;
    EglContext (*CreateContext)(EglDisplay display, EglConfig config, EglContext share, const EglInt* attributes) = nullptr;
    unsigned (*DestroyContext)(EglDisplay display, EglContext context) = nullptr;
    unsigned (*MakeCurrent)(EglDisplay display, EglSurface draw, EglSurface read, EglContext context) = nullptr;
    EglInt (*GetError)() = nullptr;
};

template <typename Fn>
bool Symbol(void* library, const char* name, Fn* slot) {
    *slot = reinterpret_cast<Fn>(dlsym(library, name));
    return *slot != nullptr;
}

// Never unloaded, as OSMesa: Mesa's threads do not survive dlclose.
const EglApi* OpenEgl(const char* library, std::string* error) {
    static std::mutex mutex;
    static std::map<std::string, EglApi> opened;
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = opened.find(library); it != opened.end()) return &it->second;
    void* handle = dlopen(library, RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        const char* why = dlerror();
        *error = std::string("cannot open ") + library + " (" + (why ? why : "unknown error") +
                 "): EGL offscreen rendering needs the Debian packages libegl1 and libegl-mesa0";
        return nullptr;
    }
    EglApi loaded;
    const bool complete =
        Symbol(handle, "eglGetProcAddress", &loaded.GetProcAddress) &&
        Symbol(handle, "eglGetPlatformDisplay", &loaded.GetPlatformDisplay) &&
        Symbol(handle, "eglInitialize", &loaded.Initialize) && Symbol(handle, "eglTerminate", &loaded.Terminate) &&
        Symbol(handle, "eglBindAPI", &loaded.BindApi) && Symbol(handle, "eglChooseConfig", &loaded.ChooseConfig) &&
        Symbol(handle, "eglCreateContext", &loaded.CreateContext) &&
        Symbol(handle, "eglDestroyContext", &loaded.DestroyContext) &&
        Symbol(handle, "eglMakeCurrent", &loaded.MakeCurrent) && Symbol(handle, "eglGetError", &loaded.GetError);
    if (!complete) {
        *error = std::string(library) + " lacks EGL 1.5 (eglGetPlatformDisplay and friends)";
        dlclose(handle);
        return nullptr;
    }
    return &opened.emplace(library, loaded).first->second;
}

std::string EglError(const EglApi& api, const std::string& what) {
    char code[16];
    std::snprintf(code, sizeof code, "0x%04X", static_cast<unsigned>(api.GetError()));
    return "EGL: " + what + " (error " + code + ")";
}

class EglBackend final : public Backend {
public:
    ~EglBackend() override {
        if (m_renderer_ready) {
            MakeCurrent();
            if (m_target.Active()) m_target.End();
            DeleteFramebuffer();
            ShutdownRenderer();
        }
        if (m_context) {
            m_api->MakeCurrent(m_display, nullptr, nullptr, nullptr);
            m_api->DestroyContext(m_display, m_context);
        }
        ReleaseBackendSlot();
    }

    // Holds the backend slot from here on: the destructor releases it.
    static std::unique_ptr<EglBackend> Create(const EglApi* api, Size size, std::string* error) {
        std::unique_ptr<EglBackend> backend(new EglBackend(api, size));
        if (!backend->Init(error)) return nullptr;
        return backend;
    }

    const char* Name() const override { return "egl"; }

    bool NewFrame() override {
        MakeCurrent();
        if (m_target.Active()) {
            m_target.NewFrame();
            return true;
        }
        g_gl.BindFramebuffer(kGlFramebuffer, m_framebuffer);
        ImGuiIO& io = ImGui::GetIO();
        io.DisplaySize = ImVec2(static_cast<float>(m_size.width), static_cast<float>(m_size.height));
        io.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
        ImGui_ImplOpenGL3_NewFrame();
        m_frame_started = true;
        return true;
    }

    void RenderDrawData(ImDrawData* draw_data) override {
        MakeCurrent();
        if (m_target.Active()) return m_target.Draw(draw_data);
        g_gl.BindFramebuffer(kGlFramebuffer, m_framebuffer);
        DrawFrame(draw_data, m_size);
        g_gl.Finish();
    }

    Image Capture() override {
        MakeCurrent();
        g_gl.BindFramebuffer(kGlFramebuffer, m_framebuffer);
        g_gl.ReadBuffer(kGlColorAttachment0);
        return ReadFrame(m_size);
    }

    void Present() override {}

    void ReloadFontTexture() override {
        if (!m_frame_started) return;  // the first frame makes it with the device objects
        MakeCurrent();
        ReloadFonts();
    }

    bool Rebind(ImGuiContext* previous, std::string* error) override {
        ImGuiContext* fresh = ImGui::GetCurrentContext();
        MakeCurrent();
        if (m_renderer_ready) {
            ImGui::SetCurrentContext(previous);
            ShutdownRenderer();
            ImGui::SetCurrentContext(fresh);
            m_renderer_ready = false;
        }
        m_frame_started = false;
        if (!InitRenderer(m_api->GetProcAddress, error)) {
            *error = "EGL: " + *error;
            return false;
        }
        m_renderer_ready = true;
        return true;
    }

    Size FramebufferSize() const override { return m_size; }
    bool IsWindow() const override { return false; }
    std::string ContextDescription() const override { return m_description; }
    void ReleaseThread() override { m_api->MakeCurrent(m_display, nullptr, nullptr, nullptr); }
    void PrepareDeviceObjects() override {
        MakeCurrent();
        ImGui_ImplOpenGL3_CreateDeviceObjects();
        m_frame_started = true;
    }
    bool BeginTarget(Size size, std::string* error) override {
        MakeCurrent();
        return m_target.Begin(m_api->GetProcAddress, size, error);
    }
    Image EndTarget() override {
        MakeCurrent();
        return m_target.End();
    }

private:
    EglBackend(const EglApi* api, Size size) : m_api(api), m_size(size) {}

    bool Init(std::string* error) {
        m_display = m_api->GetPlatformDisplay(kEglPlatformSurfacelessMesa, nullptr, nullptr);
        if (!m_display || !m_api->Initialize(m_display, nullptr, nullptr)) {
            *error = EglError(*m_api, "no surfaceless display (is libegl-mesa0 installed?)");
            return false;
        }
        if (!m_api->BindApi(kEglOpenGlApi)) {
            *error = EglError(*m_api, "desktop OpenGL is not available");
            return false;
        }
        // Frames go to a framebuffer object, so no configuration is needed
        // (EGL_KHR_no_config_context); one is taken only where a context wants it.
        const EglInt config_attributes[] = {kEglRenderableType, kEglOpenGlBit, kEglNone};
        EglConfig config = nullptr;
        EglInt count = 0;
        if (!m_api->ChooseConfig(m_display, config_attributes, &config, 1, &count) || count < 1) config = nullptr;
        // 3.3 core, as the other backends ask for.
        const EglInt core[] = {kEglContextMajorVersion, 3, kEglContextMinorVersion, 3, kEglContextOpenGlProfileMask,
                               kEglContextOpenGlCoreProfileBit, kEglNone};
        m_context = m_api->CreateContext(m_display, config, nullptr, core);
        if (!m_context) m_context = m_api->CreateContext(m_display, config, nullptr, nullptr);
        if (!m_context) {
            *error = EglError(*m_api, "could not create an OpenGL context");
            return false;
        }
        if (!MakeCurrent()) {
            *error = EglError(*m_api, "could not make its context current without a surface");
            return false;
        }
        if (!InitRenderer(m_api->GetProcAddress, error)) {
            *error = "EGL: " + *error;
            return false;
        }
        m_renderer_ready = true;
        // Surfaceless: the frame's own colour buffer.
        g_gl.GenFramebuffers(1, &m_framebuffer);
        g_gl.GenRenderbuffers(1, &m_renderbuffer);
        g_gl.BindRenderbuffer(kGlRenderbuffer, m_renderbuffer);
        g_gl.RenderbufferStorage(kGlRenderbuffer, kGlRgba8, m_size.width, m_size.height);
        g_gl.BindFramebuffer(kGlFramebuffer, m_framebuffer);
        g_gl.FramebufferRenderbuffer(kGlFramebuffer, kGlColorAttachment0, kGlRenderbuffer, m_renderbuffer);
        if (g_gl.CheckFramebufferStatus(kGlFramebuffer) != kGlFramebufferComplete) {
            *error = "EGL: cannot draw a " + std::to_string(m_size.width) + "x" + std::to_string(m_size.height) +
                     " frame (out of memory?)";
            return false;
        }
        m_description = DescribeContext() + " (EGL surfaceless)";
        return true;
    }

    bool MakeCurrent() { return m_api->MakeCurrent(m_display, nullptr, nullptr, m_context) != 0; }

    void DeleteFramebuffer() {
        if (m_framebuffer) g_gl.DeleteFramebuffers(1, &m_framebuffer);
        if (m_renderbuffer) g_gl.DeleteRenderbuffers(1, &m_renderbuffer);
        m_framebuffer = m_renderbuffer = 0;
    }

    const EglApi* m_api;
    Size m_size;
    EglDisplay m_display = nullptr;
    EglContext m_context = nullptr;
    unsigned m_framebuffer = 0, m_renderbuffer = 0;
    bool m_renderer_ready = false;
    bool m_frame_started = false;
    std::string m_description;
    OffscreenTarget m_target;
};

}  // namespace

std::unique_ptr<Backend> CreateEglBackend(Size size, const char* library, std::string* error) {
    std::string scratch;
    if (!error) error = &scratch;
    if (size.width <= 0 || size.height <= 0 || size.width > 16384 || size.height > 16384) {
        *error = "offscreen size " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                 " is outside 1..16384";
        return nullptr;
    }
    if (!ImGui::GetCurrentContext()) {
        *error = "create the ImGui context before the render backend";
        return nullptr;
    }
    const EglApi* api = OpenEgl(library, error);
    if (!api) return nullptr;
    if (!ClaimBackendSlot(error)) return nullptr;
    return EglBackend::Create(api, size, error);
}

}  // namespace gpm::render::detail
