// The software rasteriser on a frame made from the bytes: commands with any clip
// rectangle and offsets (in range or not), vertices with any float (huge, tiny, NaN,
// infinite), colour and texture coordinate, drawn with a white atlas (the alpha-only
// path) or a coloured one, at any display offset and scale. It must never read or
// write outside its buffers nor overflow (ASan + UBSan), and leave alpha at 255.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "render/software_raster.h"

namespace raster = gpm::render::detail;

namespace {

// Reads the next value from the bytes; zeros once they run out.
class Bytes {
public:
    Bytes(const std::uint8_t* data, std::size_t size) : m_data(data), m_size(size) {}
    template <typename T>
    T Next() {
        T value{};
        const std::size_t n = std::min(sizeof value, m_size);
        std::memcpy(&value, m_data, n);
        m_data += n, m_size -= n;
        return value;
    }
    std::size_t Left() const { return m_size; }

private:
    const std::uint8_t* m_data;
    std::size_t m_size;
};

raster::RasterTexture Texture(bool white) {
    std::vector<std::uint8_t> texels;
    for (int i = 0; i < 8 * 4; ++i)
        texels.insert(texels.end(), {white ? std::uint8_t{255} : static_cast<std::uint8_t>(i * 37), 255, 255,
                                     static_cast<std::uint8_t>(i * 53)});
    return raster::MakeRasterTexture(texels.data(), 8, 4);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const raster::RasterTexture white = Texture(true), coloured = Texture(false);
    Bytes bytes(data, size);
    const auto flags = bytes.Next<std::uint8_t>();
    raster::RasterFrame frame;
    if (flags & 1) frame.offset = ImVec2(bytes.Next<float>(), bytes.Next<float>());
    if (flags & 2) frame.scale = ImVec2(bytes.Next<float>(), bytes.Next<float>());
    const int commands = 1 + (flags >> 5);
    for (int i = 0; i < commands; ++i) {
        raster::RasterCommand cmd;
        cmd.clip = ImVec4(bytes.Next<float>(), bytes.Next<float>(), bytes.Next<float>(), bytes.Next<float>());
        cmd.vertex_offset = bytes.Next<std::uint8_t>();
        cmd.index_offset = bytes.Next<std::uint8_t>();
        cmd.index_count = bytes.Next<std::uint8_t>();
        frame.commands.push_back(cmd);
    }
    const std::size_t vertex_count = std::min<std::size_t>(bytes.Left() / sizeof(ImDrawVert), 64);
    for (std::size_t i = 0; i < vertex_count; ++i) frame.vertices.push_back(bytes.Next<ImDrawVert>());
    while (bytes.Left() > 0 && frame.indices.size() < 192) frame.indices.push_back(bytes.Next<std::uint8_t>());

    gpm::render::Image image;
    image.width = 40 + (flags & 4 ? 9 : 0);
    image.height = 24 + (flags & 8 ? 7 : 0);
    raster::RasterizeFrame(frame, flags & 16 ? coloured : white, &image);
    if (image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4) __builtin_trap();
    for (std::size_t i = 3; i < image.rgba.size(); i += 4)
        if (image.rgba[i] != 255) __builtin_trap();  // blending never touches alpha
    return 0;
}
