#include "render/contact_sheet.h"

#include <stb_truetype.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <mutex>

namespace gpm::render {
namespace {

constexpr const char* kFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
constexpr Rgb8 kText{0xE6, 0xE6, 0xE6};
constexpr Rgb8 kSolved{0x4C, 0xC3, 0x5A};
constexpr Rgb8 kWrong{0xE5, 0x48, 0x4D};
constexpr Rgb8 kNoAnswer{0x8A, 0x8F, 0x98};

// DejaVu Sans, read once per process; without it labels are left out (the frames and
// thumbnails still say which is which by colour).
const stbtt_fontinfo* Font() {
    static std::once_flag once;
    static std::vector<unsigned char> data;
    static stbtt_fontinfo info;
    static bool ok = false;
    std::call_once(once, [] {
        std::ifstream in(kFontPath, std::ios::binary);
        data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        ok = !data.empty() && stbtt_InitFont(&info, data.data(), stbtt_GetFontOffsetForIndex(data.data(), 0)) != 0;
    });
    return ok ? &info : nullptr;
}

void Blend(Image& image, int x, int y, Rgb8 colour, int coverage) {
    if (x < 0 || y < 0 || x >= image.width || y >= image.height || coverage <= 0) return;
    std::uint8_t* p = &image.rgba[(static_cast<std::size_t>(y) * image.width + x) * 4];
    const int c[3] = {colour.r, colour.g, colour.b};
    for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>((c[k] * coverage + p[k] * (255 - coverage)) / 255);
}

void FillRect(Image& image, int x0, int y0, int w, int h, Rgb8 colour) {
    for (int y = y0; y < y0 + h; ++y)
        for (int x = x0; x < x0 + w; ++x) Blend(image, x, y, colour, 255);
}

// Decodes UTF-8 (invalid bytes as U+FFFD).
std::vector<int> CodePoints(const std::string& text) {
    std::vector<int> out;
    for (size_t i = 0; i < text.size();) {
        const auto b = static_cast<unsigned char>(text[i]);
        int n = b < 0x80 ? 1 : (b >> 5) == 6 ? 2 : (b >> 4) == 14 ? 3 : (b >> 3) == 30 ? 4 : 0;
        if (n == 0 || i + n > text.size()) {
            out.push_back(0xFFFD);
            ++i;
            continue;
        }
        int cp = n == 1 ? b : b & (0x7F >> n);
        for (int k = 1; k < n; ++k) cp = (cp << 6) | (static_cast<unsigned char>(text[i + k]) & 0x3F);
        out.push_back(cp);
        i += n;
    }
    return out;
}

// Draws `text` with its baseline at y, from x, at most `max_width` wide (cut with
// "…"); returns the x after it.
int DrawText(Image& image, int x, int baseline, const std::string& text, float pixels, Rgb8 colour, int max_width) {
    const stbtt_fontinfo* font = Font();
    if (!font) return x;
    const float scale = stbtt_ScaleForPixelHeight(font, pixels);
    std::vector<int> cps = CodePoints(text);
    auto width_of = [&](const std::vector<int>& s) {
        float w = 0;
        for (size_t i = 0; i < s.size(); ++i) {
            int advance = 0, bearing = 0;
            stbtt_GetCodepointHMetrics(font, s[i], &advance, &bearing);
            w += advance * scale;
            if (i + 1 < s.size()) w += scale * stbtt_GetCodepointKernAdvance(font, s[i], s[i + 1]);
        }
        return static_cast<int>(w + 0.5f);
    };
    if (width_of(cps) > max_width) {
        while (!cps.empty() && width_of(cps) + width_of({0x2026}) > max_width) cps.pop_back();
        cps.push_back(0x2026);
    }
    float pen = static_cast<float>(x);
    for (size_t i = 0; i < cps.size(); ++i) {
        int w = 0, h = 0, xoff = 0, yoff = 0;
        unsigned char* bitmap = stbtt_GetCodepointBitmap(font, scale, scale, cps[i], &w, &h, &xoff, &yoff);
        const int left = static_cast<int>(pen + 0.5f) + xoff;
        for (int row = 0; row < h; ++row)
            for (int col = 0; col < w; ++col) Blend(image, left + col, baseline + yoff + row, colour, bitmap[row * w + col]);
        stbtt_FreeBitmap(bitmap, nullptr);
        int advance = 0, bearing = 0;
        stbtt_GetCodepointHMetrics(font, cps[i], &advance, &bearing);
        pen += advance * scale;
        if (i + 1 < cps.size()) pen += scale * stbtt_GetCodepointKernAdvance(font, cps[i], cps[i + 1]);
    }
    return static_cast<int>(pen + 0.5f);
}

Rgb8 VerdictColour(SheetVerdict v) {
    switch (v) {
        case SheetVerdict::Solved: return kSolved;
        case SheetVerdict::Wrong: return kWrong;
        case SheetVerdict::NoAnswer:
        case SheetVerdict::Unscored: return kNoAnswer;
        case SheetVerdict::None: break;
    }
    return {0x3A, 0x3D, 0x44};
}

const char* VerdictMark(SheetVerdict v) {
    switch (v) {
        case SheetVerdict::Solved: return "\u2713";
        case SheetVerdict::Wrong: return "\u2717";
        case SheetVerdict::NoAnswer:
        case SheetVerdict::Unscored: return "\u2013";
        case SheetVerdict::None: break;
    }
    return "";
}

}  // namespace

int SheetGeometry::CellX(int i) const { return padding + (i % std::max(columns, 1)) * (thumb_width + padding); }

int SheetGeometry::CellY(int i) const { return title_height + (i / std::max(columns, 1)) * row_height; }

SheetGeometry LayoutSheet(int cells, int image_width, int image_height, const SheetLayout& layout, int title_lines) {
    SheetGeometry g;
    g.columns = std::max(1, std::min(layout.columns, cells));
    g.rows = cells > 0 ? (cells + g.columns - 1) / g.columns : 0;
    g.thumb_width = layout.thumb_width;
    g.thumb_height = image_width > 0 ? std::max(1, layout.thumb_width * image_height / image_width) : layout.thumb_width;
    g.padding = layout.padding;
    g.title_height = layout.title_line_height * std::max(1, title_lines) + layout.padding;
    g.row_height = g.thumb_height + layout.label_height + layout.padding;
    g.width = g.columns * g.thumb_width + (g.columns + 1) * layout.padding;
    g.height = g.title_height + g.rows * g.row_height + layout.padding;
    return g;
}

Image Thumbnail(const Image& image, int width, int height) {
    Image out;
    out.width = width;
    out.height = height;
    out.rgba.assign(static_cast<std::size_t>(width) * height * 4, 255);
    if (image.width <= 0 || image.height <= 0) return out;
    // Each thumbnail pixel is the mean of the source pixels its box covers (at least one).
    std::vector<int> x0(static_cast<size_t>(width) + 1);
    for (int x = 0; x <= width; ++x) x0[static_cast<size_t>(x)] = static_cast<int>(static_cast<long long>(x) * image.width / width);
    std::vector<unsigned> sum(static_cast<size_t>(width) * 3);
    for (int y = 0; y < height; ++y) {
        const int ya = static_cast<int>(static_cast<long long>(y) * image.height / height);
        const int yb = std::max(ya + 1, static_cast<int>(static_cast<long long>(y + 1) * image.height / height));
        std::fill(sum.begin(), sum.end(), 0u);
        for (int sy = ya; sy < yb; ++sy) {
            const std::uint8_t* row = &image.rgba[static_cast<std::size_t>(sy) * image.width * 4];
            for (int x = 0; x < width; ++x) {
                const int xb = std::max(x0[static_cast<size_t>(x)] + 1, x0[static_cast<size_t>(x) + 1]);
                unsigned* acc = &sum[static_cast<size_t>(x) * 3];
                for (int sx = x0[static_cast<size_t>(x)]; sx < xb; ++sx) {
                    acc[0] += row[sx * 4];
                    acc[1] += row[sx * 4 + 1];
                    acc[2] += row[sx * 4 + 2];
                }
            }
        }
        for (int x = 0; x < width; ++x) {
            const unsigned n = static_cast<unsigned>(
                (yb - ya) * std::max(1, x0[static_cast<size_t>(x) + 1] - x0[static_cast<size_t>(x)]));
            std::uint8_t* dst = &out.rgba[(static_cast<std::size_t>(y) * width + x) * 4];
            for (int k = 0; k < 3; ++k) dst[k] = static_cast<std::uint8_t>((sum[static_cast<size_t>(x) * 3 + k] + n / 2) / n);
        }
    }
    return out;
}

Image ComposeSheet(const std::vector<SheetCell>& cells, const std::string& title, const SheetLayout& layout) {
    // The first image's aspect (16:10 when there is none).
    int iw = 16, ih = 10;
    for (const SheetCell& cell : cells)
        if (cell.image.width > 0 && cell.image.height > 0) {
            iw = cell.image.width;
            ih = cell.image.height;
            break;
        }
    std::vector<std::string> lines;
    for (size_t start = 0;;) {
        const size_t end = title.find('\n', start);
        lines.push_back(title.substr(start, end == std::string::npos ? std::string::npos : end - start));
        if (end == std::string::npos) break;
        start = end + 1;
    }
    const SheetGeometry g = LayoutSheet(static_cast<int>(cells.size()), iw, ih, layout, static_cast<int>(lines.size()));
    Image sheet;
    sheet.width = g.width;
    sheet.height = g.height;
    sheet.rgba.resize(static_cast<std::size_t>(sheet.width) * sheet.height * 4, 255);
    FillRect(sheet, 0, 0, sheet.width, sheet.height, kBackground);
    for (size_t i = 0; i < lines.size(); ++i)
        DrawText(sheet, layout.padding, layout.padding + 18 + static_cast<int>(i) * layout.title_line_height, lines[i],
                 i == 0 ? 20.0f : 17.0f, kText, sheet.width - 2 * layout.padding);
    for (size_t i = 0; i < cells.size(); ++i) {
        const SheetCell& cell = cells[i];
        const int x = g.CellX(static_cast<int>(i));
        const int y = g.CellY(static_cast<int>(i));
        const Rgb8 frame = VerdictColour(cell.verdict);
        FillRect(sheet, x - 3, y - 3, g.thumb_width + 6, g.thumb_height + 6, frame);
        if (cell.image.width > 0 && cell.image.height > 0) {
            const bool fits = cell.image.width == g.thumb_width && cell.image.height == g.thumb_height;
            const Image scaled = fits ? Image{} : Thumbnail(cell.image, g.thumb_width, g.thumb_height);
            const Image& thumb = fits ? cell.image : scaled;
            for (int row = 0; row < thumb.height; ++row)
                std::copy_n(&thumb.rgba[static_cast<std::size_t>(row) * thumb.width * 4], thumb.width * 4,
                            &sheet.rgba[(static_cast<std::size_t>(y + row) * sheet.width + x) * 4]);
        }
        const int baseline = y + g.thumb_height + layout.label_height - 7;
        int pen = x;
        if (const char* mark = VerdictMark(cell.verdict); *mark)
            pen = DrawText(sheet, x, baseline, mark, 19.0f, frame, g.thumb_width) + 6;
        DrawText(sheet, pen, baseline, cell.label, 16.0f, kText, g.thumb_width - (pen - x));
    }
    return sheet;
}

}  // namespace gpm::render
