// render/: the offscreen (software, OSMesa, EGL) and window (GLFW) backends, capture, PNG files and
// the font set. The window cases need a display (the `window` test runs them under
// `xvfb-run -a`); elsewhere they are skipped (tests/skip.h).
#include <doctest/doctest.h>
#include <imgui.h>

#include <array>
#include <cstdlib>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "render/backend.h"
#include "tests/ui/imgui_scope.h"
#include "render/fonts.h"
#include "render/egl_backend.h"
#include "render/osmesa_backend.h"
#include "render/software_backend.h"
#include "render/png.h"
#include "tests/scoped_env.h"
#include "tests/skip.h"

namespace render = gpm::render;

namespace {

using gpm::test::ImGuiScope;

using Rgb = std::array<int, 3>;
constexpr Rgb kBlue{0x00, 0x74, 0xD9};  // ARC 1
constexpr Rgb kRed{0xFF, 0x41, 0x36};   // ARC 2

ImU32 ToImU32(Rgb c) {
    return IM_COL32(c[0], c[1], c[2], 255);
}

Rgb PixelAt(const render::Image& image, int x, int y) {
    const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) +
                           static_cast<std::size_t>(x)) * 4;
    return {image.rgba[i], image.rgba[i + 1], image.rgba[i + 2]};
}

// A 200x200 window at the top left holding a blue bar near the top, a red bar near the
// bottom and a line of text; right of it only the cleared background shows.
render::Image RenderTestFrame(render::Backend& backend, const char* text = "GPM render test") {
    REQUIRE(backend.NewFrame());
    ImGui::GetIO().DeltaTime = 1.0f / 60.0f;
    ImGui::NewFrame();
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(200, 200));
    ImGui::Begin("render test", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoSavedSettings);
    ImDrawList* draw = ImGui::GetWindowDrawList();
    draw->AddRectFilled(ImVec2(20, 10), ImVec2(120, 40), ToImU32(kBlue));
    draw->AddRectFilled(ImVec2(20, 150), ImVec2(120, 180), ToImU32(kRed));
    ImGui::SetCursorPos(ImVec2(20, 60));
    ImGui::TextUnformatted(text);
    ImGui::End();
    ImGui::Render();
    backend.RenderDrawData(ImGui::GetDrawData());
    render::Image image = backend.Capture();
    backend.Present();
    return image;
}

bool AllOpaque(const render::Image& image) {
    for (std::size_t i = 3; i < image.rgba.size(); i += 4)
        if (image.rgba[i] != 255) return false;
    return true;
}

// Pixels inside [x0,x1)x[y0,y1) that differ from `colour`.
int CountDifferent(const render::Image& image, int x0, int y0, int x1, int y1, Rgb colour) {
    int count = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x)
            if (PixelAt(image, x, y) != colour) ++count;
    return count;
}

// The checks both backends must pass on RenderTestFrame's picture.
void CheckTestFrame(const render::Image& image) {
    const Rgb background{render::kBackground.r, render::kBackground.g, render::kBackground.b};
    CHECK(AllOpaque(image));
    // Top-left origin: the bar drawn at y 10..40 is in the top rows.
    CHECK(CountDifferent(image, 20, 10, 120, 40, kBlue) == 0);
    CHECK(CountDifferent(image, 20, 150, 120, 180, kRed) == 0);
    CHECK(PixelAt(image, 70, 5) != kBlue);
    CHECK(PixelAt(image, 70, 45) != kBlue);
    CHECK(PixelAt(image, 70, image.height - 10) != kRed);
    CHECK(CountDifferent(image, 210, 0, image.width, image.height, background) == 0);
    // The text drew something other than the window's own background.
    const Rgb window_fill = PixelAt(image, 180, 100);
    CHECK(CountDifferent(image, 20, 60, 120, 75, window_fill) > 20);
}

std::filesystem::path ScratchDir(const char* name) {
    const std::filesystem::path dir = std::filesystem::path(GPM_BINARY_DIR) / "test_render_files" / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

// Opaque, as every Image is (captures force alpha to 255; PNG files hold RGB).
render::Image PatternImage(int width, int height) {
    render::Image image;
    image.width = width;
    image.height = height;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            image.rgba.insert(image.rgba.end(), {static_cast<std::uint8_t>(x * 37), static_cast<std::uint8_t>(y * 53),
                                                 static_cast<std::uint8_t>((x ^ y) * 11),
                                                 std::uint8_t{255}});
    return image;
}

}  // namespace

// The three offscreen backends, by the name GPM_OFFSCREEN gives them.
std::unique_ptr<render::Backend> MakeOffscreen(const std::string& kind, render::Size size, std::string* error) {
    if (kind == "osmesa") return render::detail::CreateOsMesaBackend(size, render::detail::kOsMesaLibrary, error);
    if (kind == "egl") return render::detail::CreateEglBackend(size, render::detail::kEglLibrary, error);
    return render::detail::CreateSoftwareBackend(size, error);
}

TEST_CASE("offscreen backends: size, opaque pixels, colours, top-left origin, the same bytes each frame") {
    for (const std::string kind : {"software", "osmesa", "egl"}) {
        CAPTURE(kind);
        ImGuiScope imgui;
        std::string error;
        auto backend = MakeOffscreen(kind, {320, 200}, &error);
        REQUIRE_MESSAGE(backend, error);
        CHECK(backend->Name() == kind);
        CHECK_FALSE(backend->IsWindow());
        CHECK(backend->FramebufferSize().width == 320);
        CHECK(backend->FramebufferSize().height == 200);
        MESSAGE(kind, ": ", backend->ContextDescription());

        const render::Image image = RenderTestFrame(*backend);
        REQUIRE(image.width == 320);
        REQUIRE(image.height == 200);
        REQUIRE(image.rgba.size() == 320u * 200u * 4u);
        CheckTestFrame(image);
        CHECK(ImGui::GetIO().DisplaySize.x == 320.0f);
        CHECK(ImGui::GetIO().DisplaySize.y == 200.0f);

        RenderTestFrame(*backend);  // the first frames settle window layout
        const render::Image first = RenderTestFrame(*backend);
        const render::Image second = RenderTestFrame(*backend);
        CHECK(first.rgba == second.rgba);
    }
}

TEST_CASE("offscreen backends: the software rasteriser is the default and GPM_OFFSCREEN chooses") {
    ImGuiScope imgui;
    std::string error;
    gpm::test::ScopedEnv chosen("GPM_OFFSCREEN", nullptr);
    auto default_backend = render::CreateOffscreenBackend({64, 64}, &error);
    REQUIRE_MESSAGE(default_backend, error);
    CHECK(std::string(default_backend->Name()) == "software");
    CHECK(render::OffscreenIsSoftware());
    default_backend.reset();
    for (const std::string kind : {"software", "osmesa", "egl"}) {
        chosen.Set(kind.c_str());
        auto backend = render::CreateOffscreenBackend({64, 64}, &error);
        REQUIRE_MESSAGE(backend, error);
        CHECK(backend->Name() == kind);
        CHECK(render::OffscreenIsSoftware() == (kind == "software"));
    }
    chosen.Set("vulkan");
    CHECK(render::CreateOffscreenBackend({64, 64}, &error) == nullptr);
    CHECK(error == "GPM_OFFSCREEN=vulkan: expected software, osmesa or egl");
}

TEST_CASE("offscreen backends: one GL backend at a time, and again after the first is gone") {
    ImGuiScope imgui;
    std::string error;
    auto first = MakeOffscreen("osmesa", {64, 48}, &error);
    REQUIRE_MESSAGE(first, error);
    CHECK(MakeOffscreen("egl", {64, 48}, &error) == nullptr);
    CHECK(error.find("already") != std::string::npos);
    // The software rasteriser has no GL state to share.
    CHECK(MakeOffscreen("software", {64, 48}, &error) != nullptr);
    RenderTestFrame(*first);
    first.reset();

    auto second = MakeOffscreen("osmesa", {320, 200}, &error);
    REQUIRE_MESSAGE(second, error);
    CheckTestFrame(RenderTestFrame(*second));
}

TEST_CASE("offscreen backends: errors say what is wrong") {
    ImGuiScope imgui;
    std::string error;
    CHECK(render::detail::CreateOsMesaBackend({64, 64}, "libOSMesa-not-here.so.8", &error) == nullptr);
    CHECK(error.find("libosmesa6") != std::string::npos);
    CHECK(error.find("libOSMesa-not-here.so.8") != std::string::npos);
    CHECK(render::detail::CreateEglBackend({64, 64}, "libEGL-not-here.so.1", &error) == nullptr);
    CHECK(error.find("libegl1") != std::string::npos);

    for (const std::string kind : {"software", "osmesa", "egl"}) {
        CHECK(MakeOffscreen(kind, {0, 200}, &error) == nullptr);
        CHECK(error.find("0x200") != std::string::npos);
        CHECK(MakeOffscreen(kind, {20000, 20}, &error) == nullptr);
        CHECK(error.find("20000x20") != std::string::npos);
    }
    // A failed attempt leaves nothing behind.
    auto backend = MakeOffscreen("osmesa", {32, 32}, &error);
    CHECK_MESSAGE(backend, error);
}

TEST_CASE("offscreen backends: the test frame as OSMesa draws it, within a level or two") {
    ImGuiScope imgui;
    std::string error;
    render::Image osmesa;
    {
        auto backend = MakeOffscreen("osmesa", {320, 200}, &error);
        REQUIRE_MESSAGE(backend, error);
        RenderTestFrame(*backend);
        osmesa = RenderTestFrame(*backend);
    }
    for (const std::string kind : {"software", "egl"}) {
        CAPTURE(kind);
        auto backend = MakeOffscreen(kind, {320, 200}, &error);
        REQUIRE_MESSAGE(backend, error);
        RenderTestFrame(*backend);
        const render::Image image = RenderTestFrame(*backend);
        REQUIRE(image.rgba.size() == osmesa.rgba.size());
        int far = 0;
        for (size_t i = 0; i < image.rgba.size(); ++i) far += std::abs(int(image.rgba[i]) - int(osmesa.rgba[i])) > 2;
        CHECK(far == 0);
    }
}

TEST_CASE("PNG: write and read back, fast and smallest") {
    const auto dir = ScratchDir("png_round_trip");
    const render::Image image = PatternImage(37, 23);
    for (auto speed : {render::PngSpeed::Fast, render::PngSpeed::Smallest}) {
        const std::string path = (dir / (speed == render::PngSpeed::Fast ? "fast.png" : "small.png")).string();
        std::string error;
        REQUIRE_MESSAGE(render::WritePng(path, image, &error, speed), error);
        render::Image back;
        REQUIRE_MESSAGE(render::ReadPng(path, &back, &error), error);
        CHECK(back.width == image.width);
        CHECK(back.height == image.height);
        CHECK(back.rgba == image.rgba);
    }
    // No temporary files are left beside the targets.
    int files = 0;
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++files;
    CHECK(files == 2);
}

TEST_CASE("PNG: errors name the path") {
    const auto dir = ScratchDir("png_errors");
    std::string error;
    const std::string nowhere = (dir / "no-such-folder" / "shot.png").string();
    CHECK_FALSE(render::WritePng(nowhere, PatternImage(4, 4), &error));
    CHECK(error.find(nowhere) != std::string::npos);

    render::Image broken = PatternImage(4, 4);
    broken.rgba.pop_back();
    CHECK_FALSE(render::WritePng((dir / "broken.png").string(), broken, &error));

    render::Image image;
    const std::string missing = (dir / "missing.png").string();
    CHECK_FALSE(render::ReadPng(missing, &image, &error));
    CHECK(error.find(missing) != std::string::npos);

    const std::string not_png = (dir / "text.png").string();
    {
        std::FILE* file = std::fopen(not_png.c_str(), "w");
        REQUIRE(file);
        std::fputs("not a picture", file);
        std::fclose(file);
    }
    CHECK_FALSE(render::ReadPng(not_png, &image, &error));
    CHECK(error.find(not_png) != std::string::npos);
}

TEST_CASE("fonts: required characters become drawable, nothing above U+FFFF") {
    ImGuiScope imgui;
    render::FontSet fonts;
    CHECK_MESSAGE(fonts.MissingFonts().empty(), fonts.MissingFonts());
    CHECK(fonts.Regular() != nullptr);
    CHECK(fonts.Mono() != nullptr);
    CHECK(fonts.Regular() != fonts.Mono());

    fonts.Require("慶Chromebook+#");
    CHECK(fonts.NeedsRebuild());
    CHECK(fonts.RebuildIfNeeded(nullptr));
    CHECK_FALSE(fonts.NeedsRebuild());
    CHECK_FALSE(fonts.RebuildIfNeeded(nullptr));
    CHECK(fonts.CanDraw(U'慶'));
    CHECK(fonts.CanDraw(U'+'));
    CHECK(fonts.CanDraw(U'C'));
    CHECK(fonts.CanDraw(U'→'));
    CHECK(fonts.CanDraw(U'✓'));
    CHECK_FALSE(fonts.CanDraw(U'\U0001F600'));
    CHECK_FALSE(fonts.CanDraw(U'語'));  // not required, so not in the atlas
    CHECK(ImGui::GetIO().FontDefault == fonts.Regular());

    // Characters already in the atlas, and ones no font can have, need no rebuild.
    fonts.Require("Chromebook 慶 \U0001F600");
    CHECK_FALSE(fonts.NeedsRebuild());
    // Malformed UTF-8 turns into U+FFFD, which is always there.
    fonts.Require("\xC3(\xFF");
    CHECK_FALSE(fonts.NeedsRebuild());

    // Kana and Hangul come from WenQuanYi; Tibetan only from Unifont.
    fonts.Require("かカ한ཀ");
    CHECK(fonts.RebuildIfNeeded(nullptr));
    CHECK(fonts.CanDraw(U'か'));
    CHECK(fonts.CanDraw(U'한'));
    CHECK(fonts.CanDraw(U'ཀ'));
}

TEST_CASE("fonts: the FontSet and the ImGui context may go in either order") {
    ImGuiContext* context = ImGui::CreateContext();
    {
        render::FontSet fonts;
        fonts.Require("慶");
        CHECK(fonts.RebuildIfNeeded(nullptr));
        ImGui::DestroyContext(context);  // the atlas goes first; it must not free font files
    }
    ImGuiScope imgui;  // a new context reuses the mapped files
    render::FontSet fonts;
    fonts.Require("慶");
    CHECK(fonts.RebuildIfNeeded(nullptr));
    CHECK(fonts.CanDraw(U'慶'));
}

TEST_CASE("fonts: a rebuilt atlas is re-uploaded and draws") {
    ImGuiScope imgui;
    render::FontSet fonts;
    std::string error;
    auto backend = render::CreateOffscreenBackend({320, 200}, &error);
    REQUIRE_MESSAGE(backend, error);
    fonts.RebuildIfNeeded(backend.get());
    RenderTestFrame(*backend, "ASCII only");

    // A rebuild after frames have been drawn goes through ReloadFontTexture.
    fonts.Require("慶應義塾");
    CHECK(fonts.RebuildIfNeeded(backend.get()));
    RenderTestFrame(*backend, "慶應義塾");
    const render::Image image = RenderTestFrame(*backend, "慶應義塾");
    CheckTestFrame(image);
}

TEST_CASE("window backend (needs a display; run under xvfb-run -a)") {
    if (!render::WindowSystemAvailable())
        return gpm::test::Skip("a window system ($DISPLAY, or GLFW cannot initialise)", "run under xvfb-run -a");
    CHECK(render::WindowSystemAvailable());  // cached, and GLFW was left clean
    ImGuiScope imgui;
    std::string error;
    {
        auto window = render::CreateWindowBackend({320, 200}, "gpm test_render", &error);
        REQUIRE_MESSAGE(window, error);
        CHECK(std::string(window->Name()) == "glfw");
        CHECK(window->IsWindow());
        MESSAGE("window context: ", window->ContextDescription());
        RenderTestFrame(*window);
        const render::Image image = RenderTestFrame(*window);
        const render::Size size = window->FramebufferSize();
        CHECK(image.width == size.width);
        CHECK(image.height == size.height);
        REQUIRE(image.width >= 320);
        REQUIRE(image.height >= 200);
        CheckTestFrame(image);
    }
    // A second window, then an offscreen backend, in the same process.
    {
        auto window = render::CreateWindowBackend({320, 200}, "gpm test_render again", &error);
        REQUIRE_MESSAGE(window, error);
        CheckTestFrame(RenderTestFrame(*window));
    }
    auto offscreen = render::CreateOffscreenBackend({320, 200}, &error);
    REQUIRE_MESSAGE(offscreen, error);
    CheckTestFrame(RenderTestFrame(*offscreen));
}

// Runs in the `ui` test, which CMakeLists.txt starts with DISPLAY and WAYLAND_DISPLAY empty.
TEST_CASE("no display: the window backend fails with GLFW's reason") {
    if (render::WindowSystemAvailable())
        return gpm::test::Skip("a machine without a display", "run with DISPLAY= WAYLAND_DISPLAY=, as CTest's ui test does");
    ImGuiScope imgui;
    std::string error;
    CHECK(render::CreateWindowBackend({320, 200}, "gpm", &error) == nullptr);
    CHECK_FALSE(error.empty());
    MESSAGE("window backend error: ", error);
}
