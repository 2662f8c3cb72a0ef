#pragma once
// Comparing a rendered image with a golden PNG. On the same Mesa llvmpipe a scene's
// pixels are the same on every run, so the comparison is strict: a pixel "differs"
// when a channel is off by more than 2, and an image passes only when at most
// kMaxIsolatedPixels pixels differ, each alone (no two differing pixels touch). One
// recoloured ARC cell, one changed digit or a one-pixel shift of a line of text is
// a cluster of tens to hundreds of pixels and fails. A failure reports the clusters
// with their bounding boxes, and writes the actual image and a diff next to the build.
#include <string>
#include <vector>

#include "render/backend.h"

namespace gpm::testing {

inline constexpr int kChannelTolerance = 2;
inline constexpr long long kMaxIsolatedPixels = 8;

// 8-connected differing pixels.
struct DiffCluster {
    int pixels = 0;
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // bounding box, inclusive
};

struct ImageDiff {
    bool same_size = false;
    long long pixels_over = 0;  // pixels with a channel differing by more than the tolerance
    long long pixels = 0;
    int max_delta = 0;
    std::vector<DiffCluster> clusters;  // largest first
    render::Image diff;                 // differing pixels red over a dimmed copy of the golden
};

ImageDiff CompareImages(const render::Image& actual, const render::Image& golden, int tolerance = kChannelTolerance);
// Same size, no cluster larger than one pixel, at most kMaxIsolatedPixels in all.
bool WithinGoldenTolerance(const ImageDiff& d);
// "3 pixels in 1 cluster: 3 px at (10,20)-(11,21)", the largest clusters first.
std::string DescribeDiff(const ImageDiff& d);

// Compares `actual` with screenshots/NAME.png. With UPDATE_GOLDENS=1 and `may_update`
// rewrites the golden instead. On failure writes NAME.RENDERER.actual.png and
// NAME.RENDERER.diff.png under the build folder and returns a message saying where and
// what differs; returns "" on success.
struct GoldenCheck {
    std::string renderer = "software";  // the offscreen backend that drew `actual`
    bool may_update = true;
};
std::string CheckGolden(const std::string& name, const render::Image& actual, const GoldenCheck& check = {});

}  // namespace gpm::testing
