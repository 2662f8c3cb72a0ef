#include "render/software_backend.h"

#include <imgui.h>

#include <cstdint>
#include <vector>

#include "render/gl_functions.h"
#include "render/software_raster.h"

namespace gpm::render::detail {
namespace {

// The texture id the atlas gets: any value but null does, as no other texture exists.
ImTextureID AtlasTextureId() { return reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(1)); }

// A frame's draw lists, copied: a frame is only rasterised when it is captured, and
// ImGui reuses its own lists in the next frame (the snapshot draws three frames and
// captures one).
class StoredFrame {
public:
    StoredFrame() = default;
    StoredFrame(const StoredFrame&) = delete;
    StoredFrame& operator=(const StoredFrame&) = delete;
    ~StoredFrame() { Clear(); }

    void Store(const ImDrawData& data) {
        Clear();
        for (int i = 0; i < data.CmdListsCount; ++i) m_lists.push_back(data.CmdLists[i]->CloneOutput());
        m_data = data;
        m_data.CmdLists = m_lists.data();
        m_data.CmdListsCount = static_cast<int>(m_lists.size());
    }
    void Clear() {
        for (ImDrawList* list : m_lists) IM_DELETE(list);
        m_lists.clear();
        m_data = ImDrawData();
    }
    const ImDrawData& Data() const { return m_data; }

private:
    std::vector<ImDrawList*> m_lists;
    ImDrawData m_data;
};

class SoftwareBackend final : public Backend {
public:
    explicit SoftwareBackend(Size size) : m_size(size) { Install(); }

    const char* Name() const override { return "software"; }

    bool NewFrame() override {
        Install();
        const Size size = m_target_active ? m_target_size : m_size;
        ImGuiIO& io = ImGui::GetIO();
        io.DisplaySize = ImVec2(static_cast<float>(size.width), static_cast<float>(size.height));
        io.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
        // A fresh ImGui context (Rebind, an export at another size) or a rebuilt atlas.
        if (io.Fonts != m_atlas_source || io.Fonts->TexID != AtlasTextureId()) LoadAtlas();
        return true;
    }

    void RenderDrawData(ImDrawData* draw_data) override {
        if (draw_data) m_frame.Store(*draw_data);
        else m_frame.Clear();
    }

    Image Capture() override { return Draw(m_size); }
    void Present() override {}
    void ReloadFontTexture() override { LoadAtlas(); }
    Size FramebufferSize() const override { return m_size; }
    bool IsWindow() const override { return false; }
    std::string ContextDescription() const override { return "software rasteriser (CPU, llvmpipe's rules)"; }
    void PrepareDeviceObjects() override { LoadAtlas(); }

    bool BeginTarget(Size size, std::string* error) override {
        if (m_target_active) {
            *error = "an export at another size is already being drawn";
            return false;
        }
        if (!CanCreateOffscreen(size, error)) return false;
        m_target_active = true;
        m_target_size = size;
        return true;
    }

    Image EndTarget() override {
        Image image = Draw(m_target_size);
        m_target_active = false;
        return image;
    }

    bool Rebind(ImGuiContext* /*previous*/, std::string* /*error*/) override {
        Install();  // nothing else belongs to a context: the atlas is checked each frame
        return true;
    }

private:
    // What ImGui's OpenGL 3 renderer tells ImGui, so that the draw lists come out the
    // same: it can draw meshes of more than 64K vertices.
    static void Install() {
        ImGuiIO& io = ImGui::GetIO();
        io.BackendRendererName = "gpm_software";
        io.BackendFlags |= ImGuiBackendFlags_RendererHasVtxOffset;
    }

    void LoadAtlas() {
        ImGuiIO& io = ImGui::GetIO();
        unsigned char* pixels = nullptr;
        int width = 0, height = 0;
        io.Fonts->GetTexDataAsRGBA32(&pixels, &width, &height);
        m_atlas = MakeRasterTexture(pixels, width, height);
        io.Fonts->SetTexID(AtlasTextureId());
        m_atlas_source = io.Fonts;
    }

    Image Draw(Size size) const {
        Image image;
        image.width = size.width;
        image.height = size.height;
        RasterizeDrawData(m_frame.Data(), m_atlas, &image);
        return image;
    }

    const Size m_size;
    bool m_target_active = false;
    Size m_target_size;
    RasterTexture m_atlas;
    const ImFontAtlas* m_atlas_source = nullptr;
    StoredFrame m_frame;
};

}  // namespace

std::unique_ptr<Backend> CreateSoftwareBackend(Size size, std::string* error) {
    std::string scratch;
    if (!error) error = &scratch;
    if (!CanCreateOffscreen(size, error)) return nullptr;
    return std::make_unique<SoftwareBackend>(size);
}

}  // namespace gpm::render::detail
