#pragma once
// ImGui's draw data rasterised on the CPU, the way Mesa's llvmpipe draws it through the
// ImGui OpenGL 3 renderer, so that one golden holds for both (tests/golden draws every
// scene with each; tests/ui/test_software_raster.cpp compares primitives). What it takes:
//   - vertices snapped to 1/256 of a pixel, pixel centres at +0.5, and the top-left
//     fill rule in GL's bottom-up rows: a pixel centre on an edge belongs to the
//     triangle whose left edge it is or, in our top-down rows, whose bottom edge;
//   - colour and texture coordinates interpolated in float at pixel centres;
//   - the font atlas sampled bilinearly, GL_REPEAT, with weights rounded to 1/256 and
//     each lerp rounded to 8 bits, as llvmpipe's 8-bit path does, then multiplied by
//     the colour in float;
//   - the result made 8-bit and blended (source alpha, one minus source alpha) in
//     8-bit arithmetic with llvmpipe's rounding, as it blends into an RGBA8 buffer;
//   - the scissor rectangle computed from the clip rectangle as the renderer does
//     (truncated to integers in GL's coordinates).
// Pure computation: no ImGui context is needed, only its draw data.
#include <imgui.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "render/backend.h"

namespace gpm::render::detail {

// RGBA8, top row first. `white` when every texel's colour is (255, 255, 255), as in
// ImGui's font atlas: then only alpha needs filtering (the colour filters to 255).
struct RasterTexture {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba;
    bool white = false;
};
RasterTexture MakeRasterTexture(const std::uint8_t* rgba, int width, int height);

// One frame's draw data, copied out of ImGui's lists (which ImGui reuses the next
// frame): every list's vertices and indices one after another, and its commands with
// offsets into them.
struct RasterCommand {
    ImVec4 clip;  // ImGui coordinates: x0 y0 x1 y1
    unsigned vertex_offset = 0, index_offset = 0, index_count = 0;
};
struct RasterFrame {
    std::vector<ImDrawVert> vertices;
    std::vector<ImDrawIdx> indices;
    std::vector<RasterCommand> commands;
    ImVec2 offset{0, 0}, scale{1, 1};  // DisplayPos, FramebufferScale
};
// Draw callbacks are left out: the program adds none, and ImGui's own (reset render
// state) has nothing to reset here.
RasterFrame CopyDrawData(const ImDrawData& draw_data);

// The whole frame: cleared to kBackground, then every command drawn with `atlas` (the
// program draws no other texture). Alpha ends at 255 (Capture's contract).
void RasterizeFrame(const RasterFrame& frame, const RasterTexture& atlas, Image* image);

// One triangle list into `frame` (exposed for tests): `indices` index `vertices`, every
// three one triangle (one with an index past `vertex_count` is skipped), at
// (position - offset) * scale in pixels, clipped to the pixels [x0,x1) x [y0,y1) of
// the frame.
struct PixelRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};
void RasterizeTriangles(const ImDrawVert* vertices, std::size_t vertex_count, const ImDrawIdx* indices,
                        std::size_t index_count, const RasterTexture& texture, PixelRect clip, Image* frame,
                        ImVec2 offset = ImVec2(0, 0), ImVec2 scale = ImVec2(1, 1));

// The pixels the renderer's glScissor leaves for a clip rectangle (ImGui coordinates,
// x0 y0 x1 y1) in a frame of `frame_height` rows; empty (x0 >= x1) when it draws nothing.
PixelRect ScissorFromClipRect(float x0, float y0, float x1, float y1, int frame_width, int frame_height);

}  // namespace gpm::render::detail
