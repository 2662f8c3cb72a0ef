#include "render/software_backend.h"

#include <imgui.h>

#include <cstdint>
#include <memory>

#include "render/offscreen_checks.h"
#include "render/software_raster.h"

namespace gpm::render::detail {
namespace {

// The texture id the atlas gets: any value but null does, as no other texture exists.
ImTextureID AtlasTextureId() { return reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(1)); }

// A frame waiting to be rasterised: a frame is drawn only when it is captured (the
// snapshot and the UI tests draw frames they never capture), with the atlas it was laid
// out on.
struct StoredFrame {
    RasterFrame draw;
    std::shared_ptr<const RasterTexture> atlas;
};

class SoftwareBackend final : public Backend {
public:
    explicit SoftwareBackend(Size size) : m_size(size) {}

    const char* Name() const override { return "software"; }

    bool NewFrame() override {
        const Size size = m_target ? m_target_size : m_size;
        ImGuiIO& io = ImGui::GetIO();
        io.DisplaySize = ImVec2(static_cast<float>(size.width), static_cast<float>(size.height));
        io.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
        // What ImGui's OpenGL 3 renderer tells ImGui, so that the draw lists come out
        // the same: it draws meshes of more than 64K vertices.
        io.BackendFlags |= ImGuiBackendFlags_RendererHasVtxOffset;
        // A fresh ImGui context (Rebind) has an atlas of its own, without our id yet; a
        // rebuilt one comes through ReloadFontTexture.
        if (!m_atlas || io.Fonts->TexID != AtlasTextureId()) LoadAtlas();
        return true;
    }

    void RenderDrawData(ImDrawData* draw_data) override {
        StoredFrame& frame = m_target ? *m_target : m_frame;
        frame.draw = draw_data ? CopyDrawData(*draw_data) : RasterFrame();
        frame.atlas = m_atlas;
    }

    Image Capture() override { return Draw(m_frame, m_size); }
    void Present() override {}
    void ReloadFontTexture() override { LoadAtlas(); }
    Size FramebufferSize() const override { return m_size; }
    bool IsWindow() const override { return false; }
    std::string ContextDescription() const override { return "software rasteriser (CPU, llvmpipe's rules)"; }
    void PrepareDeviceObjects() override { LoadAtlas(); }

    bool BeginTarget(Size size, std::string* error) override {
        if (m_target) {
            *error = "an export at another size is already being drawn";
            return false;
        }
        if (!CanCreateOffscreen(size, error)) return false;
        m_target = std::make_unique<StoredFrame>();
        m_target_size = size;
        return true;
    }

    // The backend's own frame is left as it was, as a GL backend's framebuffer is.
    Image EndTarget() override {
        if (!m_target) return {};
        Image image = Draw(*m_target, m_target_size);
        m_target.reset();
        return image;
    }

    bool Rebind(ImGuiContext* /*previous*/, std::string* /*error*/) override {
        return true;  // nothing belongs to a context: NewFrame checks the atlas
    }

private:
    void LoadAtlas() {
        ImGuiIO& io = ImGui::GetIO();
        unsigned char* pixels = nullptr;
        int width = 0, height = 0;
        io.Fonts->GetTexDataAsRGBA32(&pixels, &width, &height);
        m_atlas = std::make_shared<const RasterTexture>(MakeRasterTexture(pixels, width, height));
        io.Fonts->SetTexID(AtlasTextureId());
    }

    static Image Draw(const StoredFrame& frame, Size size) {
        Image image;
        image.width = size.width;
        image.height = size.height;
        static const RasterTexture kNoTexture;
        RasterizeFrame(frame.draw, frame.atlas ? *frame.atlas : kNoTexture, &image);
        return image;
    }

    const Size m_size;
    std::shared_ptr<const RasterTexture> m_atlas;
    StoredFrame m_frame;
    std::unique_ptr<StoredFrame> m_target;  // an export at another size, between BeginTarget and EndTarget
    Size m_target_size;
};

}  // namespace

std::unique_ptr<Backend> CreateSoftwareBackend(Size size, std::string* error) {
    std::string scratch;
    if (!error) error = &scratch;
    if (!CanCreateOffscreen(size, error)) return nullptr;
    return std::make_unique<SoftwareBackend>(size);
}

}  // namespace gpm::render::detail
