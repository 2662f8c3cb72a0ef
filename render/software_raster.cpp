#include "render/software_raster.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace gpm::render::detail {
namespace {

// llvmpipe's rasteriser works in fixed point with 8 bits below the pixel.
constexpr int kSubpixelBits = 8;
constexpr std::int64_t kSubpixelOne = std::int64_t{1} << kSubpixelBits;

std::int64_t Snap(float coordinate) {
    // Pixel centres at integers, as llvmpipe offsets GL's half-pixel centres.
    return std::llrint((coordinate - 0.5f) * static_cast<float>(kSubpixelOne));
}

std::int64_t FloorDiv(std::int64_t a, std::int64_t b) {  // b > 0
    return a >= 0 ? a / b : -((-a + b - 1) / b);
}

// a * b / 255 as llvmpipe multiplies 8-bit normalised values (lp_build_mul_norm): nearly
// rounded to nearest, one lower for a few products.
unsigned MulNorm(unsigned a, unsigned b) {
    const unsigned ab = a * b;
    return (ab + (ab >> 8) + 0x80) >> 8;
}

unsigned ToUnorm8(float v) {
    if (!(v > 0.0f)) return 0;  // NaN too
    v = std::min(v, 1.0f);
    return static_cast<unsigned>(std::lrintf(v * 255.0f));
}

// Source over destination in 8 bits (GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA on RGB; the
// alpha channel stays 255: Capture makes it opaque anyway).
void Blend(std::uint8_t* dst, unsigned r, unsigned g, unsigned b, unsigned a) {
    if (a == 0) return;  // exact: dst * 255 / 255 is dst
    const unsigned inv = 255 - a;
    dst[0] = static_cast<std::uint8_t>(std::min(255u, MulNorm(r, a) + MulNorm(dst[0], inv)));
    dst[1] = static_cast<std::uint8_t>(std::min(255u, MulNorm(g, a) + MulNorm(dst[1], inv)));
    dst[2] = static_cast<std::uint8_t>(std::min(255u, MulNorm(b, a) + MulNorm(dst[2], inv)));
}

int Wrap(int i, int n) {
    if (i >= 0 && i < n) return i;  // nearly always: no division
    i %= n;
    return i < 0 ? i + n : i;
}

// GL_REPEAT of a whole texel index held in a float, of any size.
int WrapIndex(float index, int n) {
    if (!(std::fabs(index) < 16777216.0f)) index = std::fmod(index, static_cast<float>(n));
    return Wrap(static_cast<int>(index), n);
}

// Bilinear, GL_REPEAT, texel centres at +0.5, as llvmpipe filters an 8-bit texture:
// weights rounded to 1/256, each lerp rounded to 8 bits. The texel in 0..1.
void Sample(const RasterTexture& texture, float u, float v, float out[4]) {
    float s = u * static_cast<float>(texture.width) - 0.5f;
    float t = v * static_cast<float>(texture.height) - 0.5f;
    if (!std::isfinite(s)) s = 0.0f;  // GL leaves the result undefined; we take texel 0
    if (!std::isfinite(t)) t = 0.0f;
    const float fs = std::floor(s), ft = std::floor(t);
    const int wx = static_cast<int>((s - fs) * 256.0f + 0.5f), wy = static_cast<int>((t - ft) * 256.0f + 0.5f);
    const int x0 = WrapIndex(fs, texture.width), x1 = x0 + 1 == texture.width ? 0 : x0 + 1;
    const int y0 = WrapIndex(ft, texture.height), y1 = y0 + 1 == texture.height ? 0 : y0 + 1;
    const auto texel = [&](int x, int y) {
        return texture.rgba.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(texture.width) + static_cast<std::size_t>(x)) * 4;
    };
    const auto lerp = [](int p, int q, int w) { return (p * (256 - w) + q * w + 128) >> 8; };
    const std::uint8_t* a = texel(x0, y0);
    const std::uint8_t* b = texel(x1, y0);
    const std::uint8_t* c = texel(x0, y1);
    const std::uint8_t* d = texel(x1, y1);
    if (texture.white) {  // lerps of 255 give 255: the same result, a quarter of the work
        out[0] = out[1] = out[2] = 1.0f;
        out[3] = static_cast<float>(lerp(lerp(a[3], b[3], wx), lerp(c[3], d[3], wx), wy)) / 255.0f;
        return;
    }
    for (int i = 0; i < 4; ++i)
        out[i] = static_cast<float>(lerp(lerp(a[i], b[i], wx), lerp(c[i], d[i], wx), wy)) / 255.0f;
}

// What a fragment writes: colour times texel (both 0..1), made 8-bit.
struct Fragment {
    unsigned r, g, b, a;
};
Fragment Shade(const float colour[4], const float texel[4]) {
    return {ToUnorm8(colour[0] * texel[0]), ToUnorm8(colour[1] * texel[1]), ToUnorm8(colour[2] * texel[2]),
            ToUnorm8(colour[3] * texel[3])};
}

struct Corner {
    std::int64_t x = 0, y = 0;  // snapped
    float fx = 0, fy = 0;       // in pixels, pixel centres at +0.5
    float attr[6] = {};         // r g b a (0..1), u, v
};

Corner MakeCorner(const ImDrawVert& v, ImVec2 offset, ImVec2 scale) {
    Corner c;
    c.fx = (v.pos.x - offset.x) * scale.x;
    c.fy = (v.pos.y - offset.y) * scale.y;
    for (int i = 0; i < 4; ++i) c.attr[i] = static_cast<float>((v.col >> (8 * i)) & 0xFF) / 255.0f;
    c.attr[4] = v.uv.x;
    c.attr[5] = v.uv.y;
    return c;
}

// Triangles reaching further than this from the frame are cut to it first, so that the
// fixed-point products below stay within 64 bits (GL clips to its guard band alike).
constexpr float kGuardBand = 1 << 20;

void SnapCorner(Corner* c) {
    c->x = Snap(c->fx);
    c->y = Snap(c->fy);
}

// An edge a->b of a triangle whose inside is where E > 0 (or E == 0 on an edge that owns
// its pixel centres): E(px, py) = row_term(py) - dy * 256 * px.
struct Edge {
    std::int64_t dx, dy, xa, ya, bias;
};

Edge MakeEdge(const Corner& a, const Corner& b) {
    Edge e{b.x - a.x, b.y - a.y, a.x, a.y, 0};
    // GL's window rows run bottom up, so llvmpipe's top-left rule owns, in our top-down
    // rows, the left edges and the bottom horizontal ones.
    const bool owns = e.dy < 0 || (e.dy == 0 && e.dx < 0);
    e.bias = owns ? 0 : 1;
    return e;
}

// Narrows [lo, hi] to the pixels of row `py` (in subpixels) where the edge's E >= bias.
// Returns false when no pixel of the row is inside.
bool NarrowSpan(const Edge& e, std::int64_t py, std::int64_t* lo, std::int64_t* hi) {
    const std::int64_t c = e.dx * (py - e.ya) + e.dy * e.xa - e.bias;  // E at px = 0
    const std::int64_t step = e.dy * kSubpixelOne;                      // E falls by it per pixel
    if (step == 0) return c >= 0;
    // E is linear in px: inside at both ends of the span, the edge cuts nothing (no
    // division, which the per-row cost would otherwise be); outside at both, nothing is left.
    const std::int64_t at_lo = c - step * *lo, at_hi = c - step * *hi;
    if (at_lo >= 0 && at_hi >= 0) return true;
    if (at_lo < 0 && at_hi < 0) return false;
    if (step < 0) *lo = std::max(*lo, -FloorDiv(c, -step));             // c - step*px >= 0, px >= -c/-step
    else *hi = std::min(*hi, FloorDiv(c, step));
    return *lo <= *hi;
}

void RasterizeTriangle(Corner v0, Corner v1, Corner v2, const RasterTexture& texture, PixelRect clip, Image* frame) {
    std::int64_t area = (v1.x - v0.x) * (v2.y - v0.y) - (v1.y - v0.y) * (v2.x - v0.x);
    if (area == 0) return;
    if (area < 0) std::swap(v1, v2);
    const Edge edges[3] = {MakeEdge(v0, v1), MakeEdge(v1, v2), MakeEdge(v2, v0)};

    const std::int64_t min_y = std::min({v0.y, v1.y, v2.y}), max_y = std::max({v0.y, v1.y, v2.y});
    const std::int64_t min_x = std::min({v0.x, v1.x, v2.x}), max_x = std::max({v0.x, v1.x, v2.x});
    const std::int64_t row0 = std::max<std::int64_t>(-FloorDiv(-min_y, kSubpixelOne), clip.y0);
    const std::int64_t row1 = std::min<std::int64_t>(FloorDiv(max_y, kSubpixelOne), clip.y1 - 1);
    const std::int64_t col0 = std::max<std::int64_t>(-FloorDiv(-min_x, kSubpixelOne), clip.x0);
    const std::int64_t col1 = std::min<std::int64_t>(FloorDiv(max_x, kSubpixelOne), clip.x1 - 1);
    if (row0 > row1 || col0 > col1) return;

    // Attribute planes in float, from the unsnapped positions, evaluated at pixel centres.
    const float ex1 = v1.fx - v0.fx, ey1 = v1.fy - v0.fy, ex2 = v2.fx - v0.fx, ey2 = v2.fy - v0.fy;
    const float det = ex1 * ey2 - ex2 * ey1;
    float dadx[6], dady[6];
    bool constant = true;
    for (int i = 0; i < 6; ++i) {
        const float d1 = v1.attr[i] - v0.attr[i], d2 = v2.attr[i] - v0.attr[i];
        constant = constant && d1 == 0.0f && d2 == 0.0f;
        dadx[i] = det != 0.0f ? (d1 * ey2 - d2 * ey1) / det : 0.0f;
        dady[i] = det != 0.0f ? (d2 * ex1 - d1 * ex2) / det : 0.0f;
    }
    Fragment flat{};
    if (constant) {
        float texel[4];
        Sample(texture, v0.attr[4], v0.attr[5], texel);
        flat = Shade(v0.attr, texel);
        if (flat.a == 0) return;
    }

    const std::size_t stride = static_cast<std::size_t>(frame->width) * 4;
    for (std::int64_t py = row0; py <= row1; ++py) {
        std::int64_t lo = col0, hi = col1;
        bool inside = true;
        for (const Edge& e : edges) inside = inside && NarrowSpan(e, py * kSubpixelOne, &lo, &hi);
        if (!inside) continue;
        std::uint8_t* dst = frame->rgba.data() + static_cast<std::size_t>(py) * stride + static_cast<std::size_t>(lo) * 4;
        if (constant) {
            if (flat.a == 255) {
                for (std::int64_t px = lo; px <= hi; ++px, dst += 4)
                    dst[0] = static_cast<std::uint8_t>(flat.r), dst[1] = static_cast<std::uint8_t>(flat.g),
                    dst[2] = static_cast<std::uint8_t>(flat.b);
            } else {
                for (std::int64_t px = lo; px <= hi; ++px, dst += 4) Blend(dst, flat.r, flat.g, flat.b, flat.a);
            }
            continue;
        }
        const float cy = static_cast<float>(py) + 0.5f - v0.fy;
        for (std::int64_t px = lo; px <= hi; ++px, dst += 4) {
            const float cx = static_cast<float>(px) + 0.5f - v0.fx;
            float attr[6];
            for (int i = 0; i < 6; ++i) attr[i] = v0.attr[i] + dadx[i] * cx + dady[i] * cy;
            float texel[4];
            Sample(texture, attr[4], attr[5], texel);
            const Fragment f = Shade(attr, texel);
            Blend(dst, f.r, f.g, f.b, f.a);
        }
    }
}

}  // namespace

RasterTexture MakeRasterTexture(const std::uint8_t* rgba, int width, int height) {
    RasterTexture t;
    t.width = width;
    t.height = height;
    t.rgba.assign(rgba, rgba + static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
    t.white = true;
    for (std::size_t i = 0; i < t.rgba.size() && t.white; i += 4)
        t.white = t.rgba[i] == 255 && t.rgba[i + 1] == 255 && t.rgba[i + 2] == 255;
    return t;
}

PixelRect ScissorFromClipRect(float x0, float y0, float x1, float y1, int frame_width, int frame_height) {
    if (!(x1 > x0) || !(y1 > y0)) return {};  // NaN too
    // Far beyond any frame, so that the integer casts below stay defined.
    constexpr float kFar = 1 << 28;
    x0 = std::clamp(x0, -kFar, kFar), x1 = std::clamp(x1, -kFar, kFar);
    y0 = std::clamp(y0, -kFar, kFar), y1 = std::clamp(y1, -kFar, kFar);
    // As ImGui's OpenGL 3 renderer calls glScissor, in GL's bottom-up rows.
    const int sx = static_cast<int>(x0);
    const int sy = static_cast<int>(static_cast<float>(frame_height) - y1);
    const int sw = static_cast<int>(x1 - x0);
    const int sh = static_cast<int>(y1 - y0);
    PixelRect r{sx, frame_height - sy - sh, sx + sw, frame_height - sy};
    r.x0 = std::clamp(r.x0, 0, frame_width);
    r.x1 = std::clamp(r.x1, 0, frame_width);
    r.y0 = std::clamp(r.y0, 0, frame_height);
    r.y1 = std::clamp(r.y1, 0, frame_height);
    return r;
}

namespace {

bool Inside(const Corner& c, int axis, float limit, bool below) {
    const float v = axis == 0 ? c.fx : c.fy;
    return below ? v <= limit : v >= limit;
}

// Sutherland-Hodgman against one side of the guard band; attributes are linear on screen.
std::vector<Corner> ClipSide(const std::vector<Corner>& polygon, int axis, float limit, bool below) {
    std::vector<Corner> out;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        const Corner& a = polygon[i];
        const Corner& b = polygon[(i + 1) % polygon.size()];
        const bool in_a = Inside(a, axis, limit, below), in_b = Inside(b, axis, limit, below);
        if (in_a) out.push_back(a);
        if (in_a == in_b) continue;
        const double va = axis == 0 ? a.fx : a.fy, vb = axis == 0 ? b.fx : b.fy;
        const double t = (limit - va) / (vb - va);
        Corner c;
        // In double: the difference of two floats near FLT_MAX overflows a float.
        c.fx = static_cast<float>(a.fx + (static_cast<double>(b.fx) - a.fx) * t);
        c.fy = static_cast<float>(a.fy + (static_cast<double>(b.fy) - a.fy) * t);
        if (axis == 0) c.fx = limit;
        else c.fy = limit;
        for (int k = 0; k < 6; ++k) c.attr[k] = static_cast<float>(a.attr[k] + (static_cast<double>(b.attr[k]) - a.attr[k]) * t);
        out.push_back(c);
    }
    return out;
}

void RasterizeCorners(Corner v0, Corner v1, Corner v2, const RasterTexture& texture, PixelRect clip, Image* frame) {
    const float xs[3] = {v0.fx, v1.fx, v2.fx}, ys[3] = {v0.fy, v1.fy, v2.fy};
    bool in_band = true;
    for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(xs[i]) || !std::isfinite(ys[i])) return;  // GL draws nothing of it either
        in_band = in_band && std::fabs(xs[i]) <= kGuardBand && std::fabs(ys[i]) <= kGuardBand;
    }
    if (in_band) {
        SnapCorner(&v0), SnapCorner(&v1), SnapCorner(&v2);
        return RasterizeTriangle(v0, v1, v2, texture, clip, frame);
    }
    std::vector<Corner> polygon{v0, v1, v2};
    for (int axis = 0; axis < 2 && !polygon.empty(); ++axis) {
        polygon = ClipSide(polygon, axis, -kGuardBand, false);
        if (!polygon.empty()) polygon = ClipSide(polygon, axis, kGuardBand, true);
    }
    for (Corner& c : polygon) {
        // Rounding cannot take a corner out of the band; were it to, skip rather than overflow.
        if (!(std::fabs(c.fx) <= kGuardBand && std::fabs(c.fy) <= kGuardBand)) return;
        SnapCorner(&c);
    }
    for (std::size_t i = 2; i < polygon.size(); ++i) RasterizeTriangle(polygon[0], polygon[i - 1], polygon[i], texture, clip, frame);
}

}  // namespace

void RasterizeTriangles(const ImDrawVert* vertices, std::size_t vertex_count, const ImDrawIdx* indices,
                        std::size_t index_count, const RasterTexture& texture, PixelRect clip, Image* frame,
                        ImVec2 offset, ImVec2 scale) {
    clip.x0 = std::max(clip.x0, 0), clip.y0 = std::max(clip.y0, 0);
    clip.x1 = std::min(clip.x1, frame->width), clip.y1 = std::min(clip.y1, frame->height);
    if (clip.x0 >= clip.x1 || clip.y0 >= clip.y1 || texture.width <= 0 || texture.height <= 0) return;
    if (frame->rgba.size() < static_cast<std::size_t>(frame->width) * static_cast<std::size_t>(frame->height) * 4) return;
    for (std::size_t i = 0; i + 2 < index_count; i += 3) {
        if (indices[i] >= vertex_count || indices[i + 1] >= vertex_count || indices[i + 2] >= vertex_count) continue;
        RasterizeCorners(MakeCorner(vertices[indices[i]], offset, scale), MakeCorner(vertices[indices[i + 1]], offset, scale),
                         MakeCorner(vertices[indices[i + 2]], offset, scale), texture, clip, frame);
    }
}

RasterFrame CopyDrawData(const ImDrawData& draw_data) {
    RasterFrame frame;
    frame.offset = draw_data.DisplayPos;
    frame.scale = draw_data.FramebufferScale;
    for (int n = 0; n < draw_data.CmdListsCount; ++n) {
        const ImDrawList* list = draw_data.CmdLists[n];
        const auto vertex_base = static_cast<unsigned>(frame.vertices.size());
        const auto index_base = static_cast<unsigned>(frame.indices.size());
        frame.vertices.insert(frame.vertices.end(), list->VtxBuffer.begin(), list->VtxBuffer.end());
        frame.indices.insert(frame.indices.end(), list->IdxBuffer.begin(), list->IdxBuffer.end());
        for (const ImDrawCmd& cmd : list->CmdBuffer)
            if (!cmd.UserCallback)
                frame.commands.push_back({cmd.ClipRect, vertex_base + cmd.VtxOffset, index_base + cmd.IdxOffset, cmd.ElemCount});
    }
    return frame;
}

void RasterizeFrame(const RasterFrame& frame, const RasterTexture& atlas, Image* image) {
    const std::size_t pixels = static_cast<std::size_t>(image->width) * static_cast<std::size_t>(image->height);
    image->rgba.resize(pixels * 4);
    for (std::size_t i = 0; i < pixels; ++i) {
        std::uint8_t* p = image->rgba.data() + i * 4;
        p[0] = kBackground.r, p[1] = kBackground.g, p[2] = kBackground.b, p[3] = 255;
    }
    for (const RasterCommand& cmd : frame.commands) {
        // Out of range only for a frame not made by CopyDrawData: nothing is read beyond.
        if (cmd.vertex_offset > frame.vertices.size() ||
            cmd.index_offset + static_cast<std::size_t>(cmd.index_count) > frame.indices.size())
            continue;
        const PixelRect clip = ScissorFromClipRect(
            (cmd.clip.x - frame.offset.x) * frame.scale.x, (cmd.clip.y - frame.offset.y) * frame.scale.y,
            (cmd.clip.z - frame.offset.x) * frame.scale.x, (cmd.clip.w - frame.offset.y) * frame.scale.y, image->width,
            image->height);
        RasterizeTriangles(frame.vertices.data() + cmd.vertex_offset, frame.vertices.size() - cmd.vertex_offset,
                           frame.indices.data() + cmd.index_offset, cmd.index_count, atlas, clip, image, frame.offset,
                           frame.scale);
    }
}

}  // namespace gpm::render::detail
