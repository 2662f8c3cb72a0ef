#include "app/ui_host.h"

#include <cfloat>

#include "app/ui/keys.h"
#include "render/png.h"
#include "app/ui/symbols.h"
#include "app/workbench.h"

namespace gpm {

void ApplyWorkbenchStyle() {
    ImGui::StyleColorsDark();
    ImGuiStyle& style = ImGui::GetStyle();
    style.WindowRounding = 0.0f;
    style.ChildRounding = 2.0f;
    style.FrameRounding = 2.0f;
    style.ScrollbarRounding = 2.0f;
    style.FramePadding = ImVec2(6, 3);
    style.ItemSpacing = ImVec2(7, 5);
    style.WindowPadding = ImVec2(8, 6);
    ImVec4* c = style.Colors;
    // The main window draws no background: the backend clears to kBackground.
    c[ImGuiCol_WindowBg] = ImVec4(render::kBackground.r / 255.0f, render::kBackground.g / 255.0f,
                                  render::kBackground.b / 255.0f, 1.0f);
    c[ImGuiCol_ChildBg] = ImVec4(0, 0, 0, 0);  // no second fill over the window: llvmpipe time is fill area
    c[ImGuiCol_Border] = ImVec4(0.25f, 0.26f, 0.28f, 1.0f);
    c[ImGuiCol_Header] = ImVec4(0.22f, 0.32f, 0.45f, 1.0f);
    c[ImGuiCol_TextDisabled] = ImVec4(0.60f, 0.62f, 0.65f, 1.0f);
    // Progress bars: white text on ImGui's yellow was unreadable; this blue keeps a
    // contrast of about 5:1 with it.
    c[ImGuiCol_PlotHistogram] = ImVec4(0.20f, 0.45f, 0.70f, 1.0f);
}

std::unique_ptr<UiHost> UiHost::CreateOffscreen(render::Size size, std::string* error) {
    std::unique_ptr<UiHost> host(new UiHost());
    if (!host->Init(size, false, error)) return nullptr;
    return host;
}

std::unique_ptr<UiHost> UiHost::CreateWindow(render::Size size, std::string* error) {
    std::unique_ptr<UiHost> host(new UiHost());
    if (!host->Init(size, true, error)) return nullptr;
    return host;
}

namespace {

// A new ImGui context, current, with the workbench's settings and style.
ImGuiContext* NewWorkbenchContext(ImFontAtlas* shared_fonts = nullptr) {
    ImGuiContext* context = ImGui::CreateContext(shared_fonts);
    ImGui::SetCurrentContext(context);
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // the GUI installs its own ini; snapshots never read one
    io.ConfigInputTextCursorBlink = false;
    ApplyWorkbenchStyle();
    return context;
}

}  // namespace

void UiHost::MakeImGuiContext() {
    m_context = NewWorkbenchContext();
    m_fonts = std::make_unique<render::FontSet>();
    m_fonts->Require(symbols::kAll);
    m_fonts->RebuildIfNeeded(nullptr);
}

void UiHost::PrepareOffscreenInput() {
    ImGuiIO& io = ImGui::GetIO();
    keys::UseGlfwKeyMap(io);
    io.DeltaTime = 1.0f / 60.0f;
    io.MousePos = ImVec2(-FLT_MAX, -FLT_MAX);
}

bool UiHost::Init(render::Size size, bool window, std::string* error) {
    IMGUI_CHECKVERSION();
    MakeImGuiContext();
    m_backend = window ? render::CreateWindowBackend(size, "GPM Workbench", error)
                       : render::CreateOffscreenBackend(size, error);
    if (!m_backend) return false;
    if (!window) PrepareOffscreenInput();
    return true;
}

bool UiHost::Reset(std::string* error) {
    ImGuiContext* previous = m_context;
    ImGui::SetCurrentContext(previous);
    m_fonts.reset();
    MakeImGuiContext();
    const bool ok = m_backend->Rebind(previous, error);
    ImGui::DestroyContext(previous);
    ImGui::SetCurrentContext(m_context);
    if (!ok) return false;
    PrepareOffscreenInput();
    return true;
}

UiHost::~UiHost() {
    if (!m_context) return;
    ImGui::SetCurrentContext(m_context);
    m_backend.reset();  // removes its ImGui bindings first
    m_fonts.reset();
    ImGui::DestroyContext(m_context);
}

ImGuiIO& UiHost::IO() {
    ImGui::SetCurrentContext(m_context);
    return ImGui::GetIO();
}

bool UiHost::Frame(Workbench& workbench, bool draw) {
    ImGui::SetCurrentContext(m_context);
    m_fonts->Require(workbench.TextToDraw());
    m_fonts->Require(symbols::kAll);
    if (m_fonts->RebuildIfNeeded(m_backend.get()) || !workbench.Fonts().regular)
        workbench.SetFonts({m_fonts->Regular(), m_fonts->Mono()});
    if (!m_backend->NewFrame()) return false;
    if (!m_backend->IsWindow()) ImGui::GetIO().DeltaTime = 1.0f / 60.0f;
    ImGui::NewFrame();
    workbench.Frame();
    ImGui::Render();
    if (draw) m_backend->RenderDrawData(ImGui::GetDrawData());
    if (PngExport png; workbench.TakePngExport(&png)) {
        std::string error;
        if (!draw) m_backend->RenderDrawData(ImGui::GetDrawData());
        // The third frame of a new context is the first whose layout has settled (snapshot).
        const render::Image image =
            png.size ? CaptureAt(workbench, *png.size, 3, &error) : m_backend->Capture();
        if (error.empty()) render::WritePng(png.path, image, &error);
        workbench.FinishPngExport(png.path, error);
    }
    return true;
}

render::Image UiHost::Capture() { return m_backend->Capture(); }

render::Image UiHost::CaptureAt(Workbench& workbench, render::Size size, int frames, std::string* error) {
    ImGui::SetCurrentContext(m_context);
    ImFontAtlas* atlas = ImGui::GetIO().Fonts;
    ImFont* font = ImGui::GetIO().FontDefault;
    ImGuiContext* own = NewWorkbenchContext(atlas);
    ImGuiIO& io = ImGui::GetIO();
    io.FontDefault = font;
    PrepareOffscreenInput();
    // Its frames lay the window out for their size: the window's own layout comes back.
    AppState& state = workbench.State();
    const LayoutState layout = state.layout;
    const int width = state.window_width, height = state.window_height;
    render::Image image;
    if (m_backend->BeginTarget(size, error)) {
        for (int i = 0; i < frames; ++i) {
            m_backend->NewFrame();
            io.DeltaTime = 1.0f / 60.0f;
            ImGui::NewFrame();
            workbench.Frame();
            ImGui::Render();
            if (i + 1 == frames) m_backend->RenderDrawData(ImGui::GetDrawData());
        }
        image = m_backend->EndTarget();
    }
    state.layout = layout;
    state.window_width = width;
    state.window_height = height;
    ImGui::DestroyContext(own);
    ImGui::SetCurrentContext(m_context);
    return image;
}

void UiHost::Present() { m_backend->Present(); }

}  // namespace gpm
