// The real GLFW window (under Xvfb in CI) draws the same pixels as the offscreen
// backend for the same scene, within the golden tolerance: the window through the
// ImGui OpenGL 3 renderer on llvmpipe, offscreen the software rasteriser that follows
// it (or OSMesa, with GPM_OFFSCREEN=osmesa).
#include <doctest/doctest.h>

#include "app/scene.h"
#include "app/snapshot.h"
#include <filesystem>

#include "render/backend.h"
#include "render/png.h"
#include "tests/golden/image_compare.h"
#include "tests/ui/ui_driver.h"
#include "tests/skip.h"

TEST_CASE("window smoke: a scene in the GLFW window matches its offscreen rendering") {
    if (!gpm::render::WindowSystemAvailable())
        return gpm::test::Skip("a display", "the `window` test runs this under xvfb-run -a");
    gpm::AppState state = gpm::LoadSceneFile(std::string(GPM_SOURCE_DIR) + "/assets/scenes/arc_prediction_diff.json");
    // As many frames as the window draws below: a scrollbar sizes itself from the
    // frame before, so the two must have settled alike.
    const gpm::render::Image offscreen = gpm::RenderSceneOffscreen(state, gpm::testing::DemoDir(), 5);

    std::string error;
    auto host = gpm::UiHost::CreateWindow({state.window_width, state.window_height}, &error);
    REQUIRE_MESSAGE(host, error);
    gpm::Workbench wb(state, gpm::RegisteredViews(gpm::LoadArcSource(gpm::testing::DemoDir(), "", "all")));
    gpm::render::Image shown;
    for (int i = 0; i < 5; ++i) {
        // The window's clock and pointer are real; pin them so the frames are comparable.
        REQUIRE(host->Frame(wb));
        shown = host->Capture();
        host->Present();
        host->IO().DeltaTime = 1.0f / 60.0f;
    }
    REQUIRE(shown.width == offscreen.width);
    REQUIRE(shown.height == offscreen.height);
    const auto diff = gpm::testing::CompareImages(shown, offscreen);
    MESSAGE("window vs offscreen: " << gpm::testing::DescribeDiff(diff));
    if (!gpm::testing::WithinGoldenTolerance(diff)) {
        const std::string dir = std::string(GPM_BINARY_DIR) + "/golden-failures";
        std::filesystem::create_directories(dir);
        gpm::render::WritePng(dir + "/window_smoke.window.png", shown, &error);
        gpm::render::WritePng(dir + "/window_smoke.offscreen.png", offscreen, &error);
        gpm::render::WritePng(dir + "/window_smoke.diff.png", diff.diff, &error);
        FAIL_CHECK("the window and offscreen frames differ; both and a diff are in " << dir);
    }
}

TEST_CASE("window export at another size: drawn offscreen in the window's GL context as a snapshot draws it") {
    if (!gpm::render::WindowSystemAvailable())
        return gpm::test::Skip("a display", "the `window` test runs this under xvfb-run -a");
    gpm::AppState state = gpm::LoadSceneFile(std::string(GPM_SOURCE_DIR) + "/assets/scenes/arc_prediction_diff.json");
    gpm::AppState small = state;
    small.window_width = 640;
    small.window_height = 400;
    const gpm::render::Image offscreen = gpm::RenderSceneOffscreen(small, gpm::testing::DemoDir(), 3);

    std::string error;
    auto host = gpm::UiHost::CreateWindow({state.window_width, state.window_height}, &error);
    REQUIRE_MESSAGE(host, error);
    gpm::Workbench wb(state, gpm::RegisteredViews(gpm::LoadArcSource(gpm::testing::DemoDir(), "", "all")));
    gpm::render::Image before, after;
    for (int i = 0; i < 5; ++i) {
        REQUIRE(host->Frame(wb));
        before = host->Capture();
        host->Present();
        host->IO().DeltaTime = 1.0f / 60.0f;
    }
    const gpm::render::Image exported = host->CaptureAt(wb, {640, 400}, 3, &error);
    REQUIRE_MESSAGE(error.empty(), error);
    REQUIRE(exported.width == 640);
    REQUIRE(exported.height == 400);
    CHECK(gpm::testing::WithinGoldenTolerance(gpm::testing::CompareImages(exported, offscreen)));
    host->IO().DeltaTime = 1.0f / 60.0f;
    REQUIRE(host->Frame(wb));
    after = host->Capture();  // the window draws on as before: its fonts, texture and layout
    CHECK(gpm::testing::WithinGoldenTolerance(gpm::testing::CompareImages(after, before)));
}
