// The software rasteriser with vertices from the bytes: any float (huge, tiny, NaN,
// infinite), any colour and texture coordinate, any clip rectangle. It must never
// write outside the frame nor overflow (ASan + UBSan), and leave every pixel opaque.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "render/software_raster.h"

namespace raster = gpm::render::detail;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    constexpr int kWidth = 48, kHeight = 32;
    if (size < 16) return 0;
    float clip[4];
    std::memcpy(clip, data, sizeof clip);
    data += sizeof clip, size -= sizeof clip;

    std::vector<ImDrawVert> vertices(size / sizeof(ImDrawVert));
    if (vertices.empty()) return 0;
    std::memcpy(vertices.data(), data, vertices.size() * sizeof(ImDrawVert));
    std::vector<ImDrawIdx> indices;
    for (std::size_t i = 0; i < vertices.size() * 3; ++i) indices.push_back(static_cast<ImDrawIdx>((i * 7 + i / 3) % vertices.size()));

    static const raster::RasterTexture texture = [] {
        raster::RasterTexture t;
        t.width = 8, t.height = 4;
        for (int i = 0; i < t.width * t.height * 4; ++i) t.rgba.push_back(static_cast<std::uint8_t>(i * 37));
        return t;
    }();
    gpm::render::Image frame;
    frame.width = kWidth, frame.height = kHeight;
    frame.rgba.assign(static_cast<std::size_t>(kWidth) * kHeight * 4, 255);
    const raster::PixelRect rect = raster::ScissorFromClipRect(clip[0], clip[1], clip[2], clip[3], kWidth, kHeight);
    if (rect.x0 < 0 || rect.y0 < 0 || rect.x1 > kWidth || rect.y1 > kHeight) __builtin_trap();
    raster::RasterizeTriangles(vertices.data(), indices.data(), static_cast<unsigned>(indices.size()), texture, rect, &frame);
    for (std::size_t i = 3; i < frame.rgba.size(); i += 4)
        if (frame.rgba[i] != 255) __builtin_trap();
    if (frame.rgba.size() != static_cast<std::size_t>(kWidth) * kHeight * 4) __builtin_trap();
    return 0;
}
