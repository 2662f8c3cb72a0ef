// Golden screenshots: every scene in assets/scenes is rendered offscreen exactly as
// `gpm snapshot` does and compared with screenshots/NAME.png (image_compare.h: one
// wrong cell or digit fails). The last cases prove the comparison on real renders.
#include <doctest/doctest.h>
#include <imgui.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "app/scene.h"
#include "app/snapshot.h"
#include "app/sources/tokenizer_source.h"
#include "render/fonts.h"
#include "render/backend.h"
#include "tests/golden/image_compare.h"
#include "tests/scoped_env.h"
#include "tests/skip.h"

namespace fs = std::filesystem;
using gpm::testing::CompareImages;
using gpm::testing::WithinGoldenTolerance;

namespace {

std::string SceneDir() { return std::string(GPM_SOURCE_DIR) + "/assets/scenes"; }
std::string DemoDir() { return std::string(GPM_SOURCE_DIR) + "/assets/demo/arc"; }

gpm::render::Image RenderScene(const std::string& name) {
    const gpm::AppState state = gpm::LoadSceneFile(SceneDir() + "/" + name + ".json");
    // The demo tasks, never $GPM_ARC_DIR: goldens must not depend on the machine.
    return gpm::RenderSceneOffscreen(state, DemoDir());
}

// The rule the goldens had before: at most 0.1% of the pixels over the tolerance.
bool WithinOldTolerance(const gpm::testing::ImageDiff& d) { return d.same_size && d.pixels_over * 1000 <= d.pixels; }

// Recolours the uniform block of `from` (an ARC cell) that holds the first pixel of
// that colour found at or below row `min_y`; returns the pixels changed.
int RecolourCell(gpm::render::Image& image, std::array<std::uint8_t, 3> from, std::array<std::uint8_t, 3> to, int min_y) {
    auto is = [&](int x, int y) {
        const std::uint8_t* p = &image.rgba[(static_cast<size_t>(y) * static_cast<size_t>(image.width) + static_cast<size_t>(x)) * 4];
        return p[0] == from[0] && p[1] == from[1] && p[2] == from[2];
    };
    for (int y = min_y; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            if (!is(x, y)) continue;
            int x1 = x, y1 = y;
            while (x1 + 1 < image.width && is(x1 + 1, y)) ++x1;
            while (y1 + 1 < image.height && is(x, y1 + 1)) ++y1;
            int changed = 0;
            for (int yy = y; yy <= y1; ++yy)
                for (int xx = x; xx <= x1; ++xx) {
                    std::uint8_t* p = &image.rgba[(static_cast<size_t>(yy) * static_cast<size_t>(image.width) + static_cast<size_t>(xx)) * 4];
                    p[0] = to[0], p[1] = to[1], p[2] = to[2];
                    ++changed;
                }
            return changed;
        }
    return 0;
}

// A 1280x800 frame with one line of text in the workbench's font, where its status
// line stands.
gpm::render::Image StatusLineFrame(gpm::render::Backend& backend, gpm::render::FontSet& fonts, const char* text) {
    fonts.Require(text);
    fonts.RebuildIfNeeded(&backend);
    REQUIRE(backend.NewFrame());
    ImGui::GetIO().DeltaTime = 1.0f / 60.0f;
    ImGui::NewFrame();
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(1280, 800));
    ImGui::Begin("status", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoSavedSettings);
    ImGui::SetCursorPos(ImVec2(8, 778));
    ImGui::TextUnformatted(text);
    ImGui::End();
    ImGui::Render();
    backend.RenderDrawData(ImGui::GetDrawData());
    gpm::render::Image image = backend.Capture();
    backend.Present();
    return image;
}

}  // namespace

// Every scene drawn by the default offscreen renderer (the software rasteriser: what
// `gpm snapshot` and `gpm export` give) and by OSMesa (the GL renderer the window
// runs, on llvmpipe): both within the tolerance of one golden. UPDATE_GOLDENS=1
// rewrites the goldens from the first; the second is then still compared.
TEST_CASE("every scene matches its golden screenshot, drawn by the software rasteriser and by OSMesa") {
    // Every ARC scene's prompt pane counts tokens: without an encoding they would all
    // differ, so the goldens are compared only with the encodings there.
    if (!gpm::AnyEncodingAvailable())
        return gpm::test::Skip("a tokenizer encoding (the scenes' prompt panes count tokens)", gpm::TokenizerInstallHint());
    std::vector<fs::path> scenes;
    for (const auto& entry : fs::directory_iterator(SceneDir()))
        if (entry.path().extension() == ".json") scenes.push_back(entry.path());
    std::sort(scenes.begin(), scenes.end());
    REQUIRE(scenes.size() >= 4);
    for (const auto& scene : scenes) {
        CAPTURE(scene.filename().string());
        const gpm::AppState state = gpm::LoadSceneFile(scene.string());
        for (const std::string renderer : {"software", "osmesa"}) {
            const gpm::test::ScopedEnv chosen("GPM_OFFSCREEN", renderer.c_str());
            const auto image = gpm::RenderSceneOffscreen(state, DemoDir());
            CHECK(image.width == state.window_width);
            CHECK(image.height == state.window_height);
            const std::string problem =
                gpm::testing::CheckGolden(scene.stem().string(), image, {renderer, renderer == "software"});
            CHECK_MESSAGE(problem.empty(), problem);
        }
    }
}

TEST_CASE("the comparison: same pixels pass, noise of 2 passes, a few lone pixels pass, a block fails") {
    gpm::render::Image a{64, 64, std::vector<std::uint8_t>(64 * 64 * 4, 100)};
    gpm::render::Image b = a;
    b.rgba[0] = 102;  // within the channel tolerance
    CHECK(CompareImages(b, a).pixels_over == 0);
    CHECK(WithinGoldenTolerance(CompareImages(b, a)));
    b.rgba[4 * 10] = 200, b.rgba[4 * 40] = 200;  // two lone pixels, apart
    CHECK(WithinGoldenTolerance(CompareImages(b, a)));
    b.rgba[4 * 11] = 200;  // now touching the first: a cluster of two
    const auto d = CompareImages(b, a);
    CHECK(d.pixels_over == 3);
    REQUIRE(d.clusters.size() == 2);
    CHECK(d.clusters[0].pixels == 2);
    CHECK(d.clusters[0].x0 == 10);
    CHECK(d.clusters[0].x1 == 11);
    CHECK_FALSE(WithinGoldenTolerance(d));
    CHECK(gpm::testing::DescribeDiff(d) ==
          "3 pixels differ by more than 2 (max 100) in 2 clusters: 2 px at (10,0)-(11,0), 1 px at (40,0)-(40,0)");
    gpm::render::Image small{32, 32, std::vector<std::uint8_t>(32 * 32 * 4, 100)};
    CHECK_FALSE(CompareImages(small, a).same_size);
}

TEST_CASE("one recoloured ARC cell of a rendered scene fails the comparison (the old 0.1% rule let it pass)") {
    const gpm::render::Image golden = RenderScene("arc_prediction_diff");
    gpm::render::Image edited = golden;
    // ARC 1 (blue) becomes ARC 2 (red): the palette of widgets/arc_palette.h.
    const int changed = RecolourCell(edited, {0x00, 0x74, 0xD9}, {0xFF, 0x41, 0x36}, 60);
    REQUIRE(changed >= 16);
    MESSAGE("one cell: " << changed << " pixels recoloured");
    const auto d = CompareImages(edited, golden);
    CHECK(d.pixels_over == changed);
    CHECK(WithinOldTolerance(d));
    CHECK_FALSE(WithinGoldenTolerance(d));
}

TEST_CASE("one changed digit of a status line fails the comparison (the old 0.1% rule let it pass)") {
    ImGuiContext* context = ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    {
        std::string error;
        auto backend = gpm::render::CreateOffscreenBackend({1280, 800}, &error);
        REQUIRE_MESSAGE(backend, error);
        gpm::render::FontSet fonts;
        const auto eight = StatusLineFrame(*backend, fonts, "✗ 8 of 16 cells wrong · builtin:ngram · 12 ms");
        const auto again = StatusLineFrame(*backend, fonts, "✗ 8 of 16 cells wrong · builtin:ngram · 12 ms");
        const auto six = StatusLineFrame(*backend, fonts, "✗ 6 of 16 cells wrong · builtin:ngram · 12 ms");
        CHECK(CompareImages(again, eight).pixels_over == 0);
        const auto d = CompareImages(six, eight);
        MESSAGE("one digit: " << gpm::testing::DescribeDiff(d));
        CHECK(d.pixels_over > 0);
        CHECK(WithinOldTolerance(d));
        CHECK_FALSE(WithinGoldenTolerance(d));
    }
    ImGui::DestroyContext(context);
}
