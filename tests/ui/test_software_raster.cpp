// The software rasteriser (render/software_raster.h) draws what Mesa's llvmpipe draws
// through the ImGui OpenGL 3 renderer: each case below draws the same primitives with
// both and allows at most a level of difference in a channel, in a few pixels. The
// goldens (tests/golden) check whole scenes the same way.
#include <doctest/doctest.h>
#include <imgui.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "render/backend.h"
#include "tests/ui/imgui_scope.h"
#include "render/osmesa_backend.h"
#include "render/software_backend.h"
#include "render/software_raster.h"

namespace render = gpm::render;
using render::detail::PixelRect;
using render::detail::ScissorFromClipRect;

namespace {

using gpm::test::ImGuiScope;

using Drawing = std::function<void(ImDrawList*)>;

render::Image Draw(render::Backend& backend, const Drawing& draw) {
    REQUIRE(backend.NewFrame());
    ImGui::NewFrame();
    draw(ImGui::GetBackgroundDrawList());
    ImGui::Render();
    backend.RenderDrawData(ImGui::GetDrawData());
    render::Image image = backend.Capture();
    backend.Present();
    return image;
}

struct Difference {
    int max_delta = 0;
    int pixels = 0;  // pixels with any channel off
};

// The drawing by OSMesa and by the software rasteriser, in one ImGui context each.
Difference SoftwareAgainstOsMesa(const Drawing& draw, render::Size size = {256, 256}) {
    std::string error;
    render::Image gl, sw;
    {
        ImGuiScope scope;
        auto backend = render::detail::CreateOsMesaBackend(size, render::detail::kOsMesaLibrary, &error);
        REQUIRE_MESSAGE(backend, error);
        gl = Draw(*backend, draw);
    }
    {
        ImGuiScope scope;
        auto backend = render::detail::CreateSoftwareBackend(size, &error);
        REQUIRE_MESSAGE(backend, error);
        sw = Draw(*backend, draw);
    }
    REQUIRE(gl.rgba.size() == sw.rgba.size());
    Difference d;
    for (std::size_t i = 0; i < gl.rgba.size(); i += 4) {
        int worst = 0;
        for (std::size_t c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(gl.rgba[i + c]) - int(sw.rgba[i + c])));
        d.max_delta = std::max(d.max_delta, worst);
        d.pixels += worst > 0;
    }
    return d;
}

void CheckClose(const Drawing& draw, int most_pixels_off) {
    const Difference d = SoftwareAgainstOsMesa(draw);
    CHECK(d.max_delta <= 1);
    CHECK(d.pixels <= most_pixels_off);
}

}  // namespace

TEST_CASE("software rasteriser: blending every colour level at every alpha, as llvmpipe rounds") {
    // 256x256 one-pixel squares: alpha by column, colour by row, over grey rows.
    const Difference d = SoftwareAgainstOsMesa([](ImDrawList* draw) {
        for (int y = 0; y < 256; ++y)
            draw->AddRectFilled(ImVec2(0, float(y)), ImVec2(256, float(y + 1)), IM_COL32(255 - y, y, y / 2, 255));
        for (int y = 0; y < 256; ++y)
            for (int x = 0; x < 256; ++x)
                draw->AddRectFilled(ImVec2(float(x), float(y)), ImVec2(float(x + 1), float(y + 1)),
                                    IM_COL32((x * 3 + y) & 255, 255 - y, (y * 7) & 255, x));
    });
    CHECK(d.max_delta == 0);
}

TEST_CASE("software rasteriser: text at fractional positions and alphas") {
    const Difference d = SoftwareAgainstOsMesa([](ImDrawList* draw) {
        for (int i = 0; i < 16; ++i)
            draw->AddText(ImVec2(1.0f + float(i) * 0.37f, float(i) * 15.3f), IM_COL32(255, 200 - i * 10, 100 + i * 9, 255 - i * 8),
                          "The quick brown fox 0123456789 jumps");
    });
    CHECK(d.max_delta == 0);
}

TEST_CASE("software rasteriser: colour gradients, circles, rounded rectangles") {
    CheckClose(
        [](ImDrawList* draw) {
            draw->AddRectFilledMultiColor(ImVec2(3.3f, 2.7f), ImVec2(250.6f, 120.1f), IM_COL32(255, 0, 10, 255),
                                          IM_COL32(0, 255, 30, 128), IM_COL32(20, 40, 255, 7), IM_COL32(200, 200, 200, 250));
            draw->AddCircleFilled(ImVec2(60.3f, 180.7f), 40.2f, IM_COL32(200, 100, 50, 255));
            draw->AddCircle(ImVec2(160.5f, 180.5f), 40.0f, IM_COL32(50, 200, 50, 200), 0, 2.5f);
            draw->AddRectFilled(ImVec2(130, 200), ImVec2(250, 250), IM_COL32(255, 0, 255, 180), 8.0f);
            draw->AddRect(ImVec2(20.5f, 200.2f), ImVec2(120, 240), IM_COL32(0, 255, 255, 255), 6.0f, 0, 1.0f);
        },
        4);
}

TEST_CASE("software rasteriser: lines thin (from the atlas' baked lines) and thick (geometry), polylines") {
    CheckClose(
        [](ImDrawList* draw) {
            draw->AddLine(ImVec2(10, 10), ImVec2(240, 70), IM_COL32(255, 255, 255, 255), 1.0f);
            draw->AddLine(ImVec2(10, 20), ImVec2(240, 130), IM_COL32(255, 255, 0, 255), 3.3f);
            for (int i = 0; i < 10; ++i)
                draw->AddLine(ImVec2(5 + float(i) * 20.25f, 5), ImVec2(15 + float(i) * 20.5f, 125.5f), IM_COL32(255, 128, 0, 90), 1.5f);
            ImVec2 points[200];
            for (int i = 0; i < 200; ++i) points[i] = ImVec2(10 + float(i) * 1.2f, 190 + 50 * std::sin(float(i) * 0.1f));
            draw->AddPolyline(points, 200, IM_COL32(120, 200, 255, 255), 0, 1.5f);
        },
        6);
}

TEST_CASE("software rasteriser: edges through pixel centres belong to one triangle, as in GL") {
    // Translucent shapes that share edges running exactly through pixel centres: a
    // centre drawn by both (or by neither) would be tens of levels off.
    CheckClose(
        [](ImDrawList* draw) {
            draw->AddRectFilled(ImVec2(10.5f, 10.5f), ImVec2(50.5f, 50.5f), IM_COL32(255, 0, 0, 128));
            draw->AddRectFilled(ImVec2(50.5f, 10.5f), ImVec2(90.5f, 50.5f), IM_COL32(0, 255, 0, 128));
            draw->AddRectFilled(ImVec2(10.5f, 50.5f), ImVec2(50.5f, 90.5f), IM_COL32(0, 0, 255, 128));
            draw->AddTriangleFilled(ImVec2(100.5f, 10.5f), ImVec2(140.5f, 50.5f), ImVec2(100.5f, 50.5f), IM_COL32(255, 255, 0, 128));
            draw->AddTriangleFilled(ImVec2(100.5f, 10.5f), ImVec2(140.5f, 10.5f), ImVec2(140.5f, 50.5f), IM_COL32(0, 255, 255, 128));
            draw->AddTriangleFilled(ImVec2(150.5f, 10.5f), ImVec2(160.5f, 50.5f), ImVec2(200.5f, 12.5f), IM_COL32(255, 255, 255, 100));
            draw->AddTriangleFilled(ImVec2(150.5f, 10.5f), ImVec2(200.5f, 12.5f), ImVec2(190.5f, 0.5f), IM_COL32(255, 0, 255, 100));
        },
        4);
}

TEST_CASE("software rasteriser: clip rectangles, fractional ones included, cut as glScissor does") {
    CheckClose(
        [](ImDrawList* draw) {
            draw->PushClipRect(ImVec2(20.7f, 30.2f), ImVec2(120.4f, 99.9f));
            draw->AddRectFilled(ImVec2(0, 0), ImVec2(256, 256), IM_COL32(0, 200, 100, 255));
            draw->PopClipRect();
            draw->PushClipRect(ImVec2(130.5f, 130.5f), ImVec2(131.2f, 250.0f));  // less than a pixel wide
            draw->AddRectFilled(ImVec2(0, 0), ImVec2(256, 256), IM_COL32(250, 20, 100, 255));
            draw->PopClipRect();
            draw->PushClipRect(ImVec2(-50, 200), ImVec2(400, 400));  // beyond the frame
            draw->AddRectFilled(ImVec2(-100, 180), ImVec2(500, 300), IM_COL32(20, 20, 250, 255));
            draw->PopClipRect();
        },
        0);
    const PixelRect r = ScissorFromClipRect(20.7f, 30.2f, 120.4f, 99.9f, 256, 256);
    CHECK(r.x0 == 20);
    // glScissor(20, int(256 - 99.9) = 156, int(99.7) = 99, int(69.7) = 69): GL rows
    // 156..224, our rows 31..99.
    CHECK(r.x1 == 119);
    CHECK(r.y0 == 31);
    CHECK(r.y1 == 100);
    const PixelRect none = ScissorFromClipRect(10, 10, 10, 50, 256, 256);
    CHECK(none.x0 >= none.x1);
}

TEST_CASE("software rasteriser: far, huge and broken vertices") {
    // A triangle reaching two million pixels away is cut to the guard band first and
    // draws the part in the frame as GL does; one with a NaN or infinite corner draws
    // nothing and breaks nothing.
    CheckClose(
        [](ImDrawList* draw) {
            draw->AddTriangleFilled(ImVec2(20, 120), ImVec2(2e6f, 160), ImVec2(30, 200), IM_COL32(255, 0, 0, 200));
            draw->AddTriangleFilled(ImVec2(-3e6f, -3e6f), ImVec2(3e6f, 10), ImVec2(10, 3e6f), IM_COL32(0, 0, 255, 60));
        },
        2);
    ImGuiScope scope;
    std::string error;
    auto backend = render::detail::CreateSoftwareBackend({64, 64}, &error);
    REQUIRE(backend);
    const render::Image image = Draw(*backend, [](ImDrawList* draw) {
        draw->AddTriangleFilled(ImVec2(NAN, 1), ImVec2(60, 10), ImVec2(10, 60), IM_COL32(255, 255, 255, 255));
        draw->AddTriangleFilled(ImVec2(INFINITY, 1), ImVec2(60, 10), ImVec2(10, 60), IM_COL32(255, 255, 255, 255));
    });
    REQUIRE(image.rgba.size() == 64u * 64u * 4u);
    CHECK(image.rgba[(20 * 64 + 20) * 4] == render::kBackground.r);
    // A triangle with corners 1e30 pixels away holding the whole frame covers it all
    // (llvmpipe draws only part of it, its float precision spent: no comparison here).
    const render::Image huge = Draw(*backend, [](ImDrawList* draw) {
        draw->AddTriangleFilled(ImVec2(1e30f, 1e30f), ImVec2(-1e30f, 10), ImVec2(10, -1e30f), IM_COL32(0, 255, 0, 255));
    });
    int green = 0;
    for (std::size_t i = 0; i < huge.rgba.size(); i += 4) green += huge.rgba[i] == 0 && huge.rgba[i + 1] == 255;
    CHECK(green == 64 * 64);
}

TEST_CASE("software backend: a frame at another size is the frame a backend of that size draws") {
    const Drawing scene = [](ImDrawList* draw) {
        draw->AddRectFilled(ImVec2(10, 10), ImVec2(300, 100), IM_COL32(0, 116, 217, 255), 6.0f);
        draw->AddText(ImVec2(20, 120), IM_COL32(255, 255, 255, 255), "exported at 320x240");
    };
    std::string error;
    render::Image direct;
    {
        ImGuiScope scope;
        auto backend = render::detail::CreateSoftwareBackend({320, 240}, &error);
        REQUIRE(backend);
        direct = Draw(*backend, scene);
    }
    ImGuiScope scope;
    auto backend = render::detail::CreateSoftwareBackend({640, 400}, &error);
    REQUIRE(backend);
    const render::Image own = Draw(*backend, scene);
    REQUIRE(backend->BeginTarget({320, 240}, &error));
    CHECK_FALSE(backend->BeginTarget({320, 240}, &error));
    CHECK(error.find("already") != std::string::npos);
    REQUIRE(backend->NewFrame());
    CHECK(ImGui::GetIO().DisplaySize.x == 320.0f);
    ImGui::NewFrame();
    scene(ImGui::GetBackgroundDrawList());
    ImGui::Render();
    backend->RenderDrawData(ImGui::GetDrawData());
    const render::Image exported = backend->EndTarget();
    CHECK(exported.width == 320);
    CHECK(exported.height == 240);
    CHECK(exported.rgba == direct.rgba);
    // The backend's own frame is as it was before the export (as a GL framebuffer is),
    // and its next frames are of its own size again.
    const render::Image after = backend->Capture();
    CHECK(after.width == 640);
    CHECK(after.rgba == own.rgba);
    CHECK(Draw(*backend, scene).rgba == own.rgba);
    CHECK_FALSE(backend->BeginTarget({0, 240}, &error));
}

TEST_CASE("software backend: a frame is drawn when captured, from the draw lists of its own frame") {
    ImGuiScope scope;
    std::string error;
    auto backend = render::detail::CreateSoftwareBackend({64, 64}, &error);
    REQUIRE(backend);
    REQUIRE(backend->NewFrame());
    ImGui::NewFrame();
    ImGui::GetBackgroundDrawList()->AddRectFilled(ImVec2(0, 0), ImVec2(64, 64), IM_COL32(255, 0, 0, 255));
    ImGui::Render();
    backend->RenderDrawData(ImGui::GetDrawData());
    // ImGui starts the next frame (its lists are cleared) before the capture.
    ImGui::NewFrame();
    ImGui::GetBackgroundDrawList()->AddRectFilled(ImVec2(0, 0), ImVec2(64, 64), IM_COL32(0, 255, 0, 255));
    const render::Image image = backend->Capture();
    ImGui::EndFrame();
    CHECK(image.rgba[0] == 255);
    CHECK(image.rgba[1] == 0);
    CHECK(image.rgba[3] == 255);
}

TEST_CASE("software rasteriser: a white texture filters only alpha, to the same pixels as the general path") {
    std::vector<std::uint8_t> texels;
    for (int i = 0; i < 16 * 8; ++i) texels.insert(texels.end(), {255, 255, 255, static_cast<std::uint8_t>(i * 29)});
    render::detail::RasterTexture white = render::detail::MakeRasterTexture(texels.data(), 16, 8);
    CHECK(white.white);
    render::detail::RasterTexture general = white;
    general.white = false;
    const ImDrawVert vertices[] = {{ImVec2(1.3f, 2.1f), ImVec2(0.01f, 0.02f), IM_COL32(250, 120, 30, 255)},
                                   {ImVec2(60.7f, 5.5f), ImVec2(0.97f, 0.1f), IM_COL32(10, 220, 90, 200)},
                                   {ImVec2(20.2f, 47.9f), ImVec2(0.4f, 0.99f), IM_COL32(90, 40, 255, 120)}};
    const ImDrawIdx indices[] = {0, 1, 2};
    const auto draw = [&](const render::detail::RasterTexture& texture) {
        render::Image frame{64, 48, std::vector<std::uint8_t>(64 * 48 * 4, 40)};
        render::detail::RasterizeTriangles(vertices, 3, indices, 3, texture, {0, 0, 64, 48}, &frame);
        return frame;
    };
    const render::Image a = draw(white), b = draw(general);
    CHECK(a.rgba == b.rgba);
    CHECK(a.rgba != std::vector<std::uint8_t>(64 * 48 * 4, 40));
    texels[0] = 254;  // one texel not white: the general path
    CHECK_FALSE(render::detail::MakeRasterTexture(texels.data(), 16, 8).white);
}
