// Offscreen frames through OSMesa (Mesa's llvmpipe), opened with dlopen so that no GL
// library is linked (docs/ARCHITECTURE.md, platform facts). The frame is drawn into a buffer of
// ours; Capture() takes it from there (no glReadPixels).
#include "render/osmesa_backend.h"

#include <dlfcn.h>

#include <map>
#include <mutex>
#include <vector>

#include "render/gl_functions.h"
#include "render/offscreen_backend.h"
#include "render/offscreen_checks.h"

namespace gpm::render {
namespace detail {
namespace {

// From <GL/osmesa.h>, spelled here so that the build needs no GL headers.
constexpr int kOsMesaFormat = 0x22;
constexpr int kOsMesaDepthBits = 0x30;
constexpr int kOsMesaStencilBits = 0x31;
constexpr int kOsMesaAccumBits = 0x32;
constexpr int kOsMesaProfile = 0x33;
constexpr int kOsMesaCoreProfile = 0x34;
constexpr int kOsMesaContextMajorVersion = 0x36;
constexpr int kOsMesaContextMinorVersion = 0x37;
constexpr int kOsMesaRgba = 0x1908;  // GL_RGBA

using OsMesaContext = struct osmesa_context*;

struct OsMesaApi {
    OsMesaContext (*CreateContextAttribs)(const int* attributes, OsMesaContext share) = nullptr;
    unsigned char (*MakeCurrent)(OsMesaContext context, void* buffer, unsigned type, int width,
                                 int height) = nullptr;
    GlProc (*GetProcAddress)(const char* name) = nullptr;
    void (*DestroyContext)(OsMesaContext context) = nullptr;
};

// Mesa is never unloaded: LLVM and Mesa's own threads do not survive dlclose, so a
// library once opened stays for the life of the process.
const OsMesaApi* OpenOsMesa(const char* library, std::string* error) {
    static std::mutex mutex;
    static std::map<std::string, OsMesaApi> opened;
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = opened.find(library); it != opened.end()) return &it->second;

    void* handle = dlopen(library, RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        const char* why = dlerror();
        *error = std::string("cannot open ") + library + " (" + (why ? why : "unknown error") +
                 "): GPM_OFFSCREEN=osmesa needs Mesa's OSMesa library (the Debian package libosmesa6; Mesa 25.1 "
                 "and later have none, and GPM_OFFSCREEN=egl draws with the same llvmpipe)";
        return nullptr;
    }
    OsMesaApi api;
    const bool complete = LibrarySymbol(handle, "OSMesaCreateContextAttribs", &api.CreateContextAttribs) &&
                          LibrarySymbol(handle, "OSMesaMakeCurrent", &api.MakeCurrent) &&
                          LibrarySymbol(handle, "OSMesaGetProcAddress", &api.GetProcAddress) &&
                          LibrarySymbol(handle, "OSMesaDestroyContext", &api.DestroyContext);
    if (!complete) {
        *error = std::string(library) +
                 " lacks OSMesaCreateContextAttribs and friends (Mesa older than 11.2?); install the Debian "
                 "package libosmesa6";
        dlclose(handle);
        return nullptr;
    }
    return &opened.emplace(library, api).first->second;
}

class OsMesaBackend final : public OffscreenBackend {
public:
    ~OsMesaBackend() override {
        ShutdownRendering();
        if (m_context) m_api->DestroyContext(m_context);
        ReleaseBackendSlot();
    }

    // Holds the backend slot from here on: the destructor releases it.
    static std::unique_ptr<OsMesaBackend> Create(const OsMesaApi* api, Size size, std::string* error) {
        std::unique_ptr<OsMesaBackend> backend(new OsMesaBackend(api, size));
        if (!backend->Init(error)) return nullptr;
        return backend;
    }

    const char* Name() const override { return "osmesa"; }

    Image Capture() override {
        MakeCurrent();
        g_gl.Finish();  // OSMesa draws into m_pixels: done once GL is
        return ImageFromGlRows(m_pixels.data(), m_size);
    }

    // Each call makes the context current first, on whichever thread calls it.
    void ReleaseThread() override { m_api->MakeCurrent(nullptr, nullptr, 0, 0, 0); }

private:
    OsMesaBackend(const OsMesaApi* api, Size size)
        : OffscreenBackend(size, "OSMesa"), m_api(api), m_pixels(static_cast<std::size_t>(size.width) * size.height * 4) {}

    bool Init(std::string* error) {
        // A 3.3 core request, as the window backend makes, so that both run the same
        // shaders; Mesa answers with its newest core profile. Without one, the
        // default (compatibility) context also runs the renderer.
        const int core[] = {kOsMesaFormat, kOsMesaRgba, kOsMesaDepthBits, 0, kOsMesaStencilBits, 0,
                            kOsMesaAccumBits, 0, kOsMesaProfile, kOsMesaCoreProfile,
                            kOsMesaContextMajorVersion, 3, kOsMesaContextMinorVersion, 3, 0};
        const int fallback[] = {kOsMesaFormat, kOsMesaRgba, kOsMesaDepthBits, 0, kOsMesaStencilBits, 0,
                                kOsMesaAccumBits, 0, 0};
        m_context = m_api->CreateContextAttribs(core, nullptr);
        if (!m_context) m_context = m_api->CreateContextAttribs(fallback, nullptr);
        if (!m_context) {
            *error = "OSMesa could not create a GL context (is libosmesa6 complete? llvmpipe comes with "
                     "libgl1-mesa-dri)";
            return false;
        }
        if (!MakeCurrent()) {
            *error = "OSMesa could not make its context current on a " + std::to_string(m_size.width) + "x" +
                     std::to_string(m_size.height) + " buffer";
            return false;
        }
        return StartRenderer(m_api->GetProcAddress, error);
    }

    bool MakeCurrent() override {
        return m_api->MakeCurrent(m_context, m_pixels.data(), kGlUnsignedByte, m_size.width, m_size.height) != 0;
    }

    const OsMesaApi* m_api;
    std::vector<std::uint8_t> m_pixels;
    OsMesaContext m_context = nullptr;
};

}  // namespace

std::unique_ptr<Backend> CreateOsMesaBackend(Size size, const char* library, std::string* error) {
    std::string scratch;
    if (!error) error = &scratch;
    if (!CanCreateOffscreen(size, error)) return nullptr;
    const OsMesaApi* api = OpenOsMesa(library, error);
    if (!api) return nullptr;
    if (!ClaimBackendSlot(error)) return nullptr;
    return OsMesaBackend::Create(api, size, error);
}

}  // namespace detail

}  // namespace gpm::render
