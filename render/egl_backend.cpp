// Offscreen frames through EGL on Mesa's surfaceless platform (llvmpipe without a
// display or a DRM device), opened with dlopen like OSMesa. There is no window
// surface: every frame is drawn into a framebuffer object of ours and read back with
// glReadPixels. OSMesa is gone from Mesa 25.1 on; this backend is its replacement
// (GPM_OFFSCREEN=egl, or when libOSMesa cannot be opened).
#include "render/egl_backend.h"

#include <dlfcn.h>

#include <cstdint>
#include <cstdio>
#include <map>
#include <mutex>

#include "render/gl_functions.h"
#include "render/offscreen_backend.h"
#include "render/offscreen_checks.h"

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
constexpr EglInt kEglOpenGlApi = 0x30A2;
constexpr EglInt kEglContextMajorVersion = 0x3098, kEglContextMinorVersion = 0x30FB;
constexpr EglInt kEglContextOpenGlProfileMask = 0x30FD, kEglContextOpenGlCoreProfileBit = 0x0001;
constexpr EglInt kEglPlatformSurfacelessMesa = 0x31DD;

struct EglApi {
    GlProc (*GetProcAddress)(const char* name) = nullptr;
    EglDisplay (*GetPlatformDisplay)(unsigned platform, void* native, const std::intptr_t* attributes) = nullptr;
    unsigned (*Initialize)(EglDisplay display, EglInt* major, EglInt* minor) = nullptr;
    unsigned (*BindApi)(unsigned api) = nullptr;
    unsigned (*ChooseConfig)(EglDisplay display, const EglInt* attributes, EglConfig* configs, EglInt size,
                             EglInt* count) = nullptr;
    EglContext (*CreateContext)(EglDisplay display, EglConfig config, EglContext share, const EglInt* attributes) = nullptr;
    unsigned (*DestroyContext)(EglDisplay display, EglContext context) = nullptr;
    unsigned (*MakeCurrent)(EglDisplay display, EglSurface draw, EglSurface read, EglContext context) = nullptr;
    EglInt (*GetError)() = nullptr;
};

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
    const bool complete = LibrarySymbol(handle, "eglGetProcAddress", &loaded.GetProcAddress) &&
                          LibrarySymbol(handle, "eglGetPlatformDisplay", &loaded.GetPlatformDisplay) &&
                          LibrarySymbol(handle, "eglInitialize", &loaded.Initialize) &&
                          LibrarySymbol(handle, "eglBindAPI", &loaded.BindApi) &&
                          LibrarySymbol(handle, "eglChooseConfig", &loaded.ChooseConfig) &&
                          LibrarySymbol(handle, "eglCreateContext", &loaded.CreateContext) &&
                          LibrarySymbol(handle, "eglDestroyContext", &loaded.DestroyContext) &&
                          LibrarySymbol(handle, "eglMakeCurrent", &loaded.MakeCurrent) &&
                          LibrarySymbol(handle, "eglGetError", &loaded.GetError);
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

class EglBackend final : public OffscreenBackend {
public:
    ~EglBackend() override {
        if (m_frame.Exists() && MakeCurrent()) m_frame.Delete();
        ShutdownRendering();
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

    Image Capture() override {
        MakeCurrent();
        return m_frame.Read();
    }

    void ReleaseThread() override { m_api->MakeCurrent(m_display, nullptr, nullptr, nullptr); }

private:
    EglBackend(const EglApi* api, Size size) : OffscreenBackend(size, "EGL"), m_api(api) {}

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
        if (!StartRenderer(m_api->GetProcAddress, error, " (EGL surfaceless)")) return false;
        // Surfaceless: the frame's own colour buffer.
        if (!m_frame.Create(m_size, error)) {
            *error = "EGL: " + *error;
            return false;
        }
        return true;
    }

    bool MakeCurrent() override { return m_api->MakeCurrent(m_display, nullptr, nullptr, m_context) != 0; }
    void BindFrame() override { m_frame.Bind(); }

    const EglApi* m_api;
    EglDisplay m_display = nullptr;
    EglContext m_context = nullptr;
    Framebuffer m_frame;
};

}  // namespace

std::unique_ptr<Backend> CreateEglBackend(Size size, const char* library, std::string* error) {
    std::string scratch;
    if (!error) error = &scratch;
    if (!CanCreateOffscreen(size, error)) return nullptr;
    const EglApi* api = OpenEgl(library, error);
    if (!api) return nullptr;
    if (!ClaimBackendSlot(error)) return nullptr;
    return EglBackend::Create(api, size, error);
}

}  // namespace gpm::render::detail
