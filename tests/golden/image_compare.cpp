#include "tests/golden/image_compare.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "render/png.h"

namespace gpm::testing {

namespace {

// Groups the marked pixels into 8-connected clusters (an explicit stack: a cluster
// can cover the whole image).
std::vector<DiffCluster> Clusters(const std::vector<char>& marked, int width, int height) {
    std::vector<DiffCluster> clusters;
    std::vector<char> seen(marked.size(), 0);
    std::vector<int> stack;
    for (int start = 0; start < width * height; ++start) {
        if (!marked[static_cast<size_t>(start)] || seen[static_cast<size_t>(start)]) continue;
        DiffCluster c{0, width, height, -1, -1};
        stack.push_back(start);
        seen[static_cast<size_t>(start)] = 1;
        while (!stack.empty()) {
            const int at = stack.back();
            stack.pop_back();
            const int x = at % width, y = at / width;
            ++c.pixels;
            c.x0 = std::min(c.x0, x), c.y0 = std::min(c.y0, y), c.x1 = std::max(c.x1, x), c.y1 = std::max(c.y1, y);
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int nx = x + dx, ny = y + dy;
                    if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
                    const auto n = static_cast<size_t>(ny * width + nx);
                    if (marked[n] && !seen[n]) seen[n] = 1, stack.push_back(static_cast<int>(n));
                }
        }
        clusters.push_back(c);
    }
    std::stable_sort(clusters.begin(), clusters.end(),
                     [](const DiffCluster& a, const DiffCluster& b) { return a.pixels > b.pixels; });
    return clusters;
}

}  // namespace

ImageDiff CompareImages(const render::Image& a, const render::Image& g, int tolerance) {
    ImageDiff d;
    d.same_size = a.width == g.width && a.height == g.height;
    if (!d.same_size) return d;
    d.pixels = static_cast<long long>(a.width) * a.height;
    d.diff = g;
    std::vector<char> marked(static_cast<size_t>(d.pixels), 0);
    for (long long i = 0; i < d.pixels; ++i) {
        int delta = 0;
        for (int c = 0; c < 3; ++c) delta = std::max(delta, std::abs(int(a.rgba[i * 4 + c]) - int(g.rgba[i * 4 + c])));
        d.max_delta = std::max(d.max_delta, delta);
        std::uint8_t* px = &d.diff.rgba[i * 4];
        if (delta > tolerance) {
            ++d.pixels_over;
            marked[static_cast<size_t>(i)] = 1;
            px[0] = 255, px[1] = 0, px[2] = 0;
        } else {
            for (int c = 0; c < 3; ++c) px[c] = static_cast<std::uint8_t>(px[c] / 4);
        }
    }
    if (d.pixels_over > 0) d.clusters = Clusters(marked, a.width, a.height);
    return d;
}

bool WithinGoldenTolerance(const ImageDiff& d) {
    if (!d.same_size || d.pixels_over > kMaxIsolatedPixels) return false;
    return d.clusters.empty() || d.clusters.front().pixels == 1;
}

std::string DescribeDiff(const ImageDiff& d) {
    std::string text = std::to_string(d.pixels_over) + " pixels differ by more than " +
                       std::to_string(kChannelTolerance) + " (max " + std::to_string(d.max_delta) + ") in " +
                       std::to_string(d.clusters.size()) + " clusters";
    const size_t shown = std::min<size_t>(d.clusters.size(), 5);
    for (size_t i = 0; i < shown; ++i) {
        const DiffCluster& c = d.clusters[i];
        text += std::string(i == 0 ? ": " : ", ") + std::to_string(c.pixels) + " px at (" + std::to_string(c.x0) + "," +
                std::to_string(c.y0) + ")-(" + std::to_string(c.x1) + "," + std::to_string(c.y1) + ")";
    }
    if (d.clusters.size() > shown) text += ", ...";
    return text;
}

std::string CheckGolden(const std::string& name, const render::Image& actual, const GoldenCheck& check) {
    const std::string golden_path = std::string(GPM_SOURCE_DIR) + "/screenshots/" + name + ".png";
    const std::string out_dir = std::string(GPM_BINARY_DIR) + "/golden-failures";
    const char* update = std::getenv("UPDATE_GOLDENS");
    std::string error;
    if (check.may_update && update && std::string(update) == "1") {
        if (!render::WritePng(golden_path, actual, &error, render::PngSpeed::Smallest)) return error;
        return "";
    }
    render::Image golden;
    if (!render::ReadPng(golden_path, &golden, &error))
        return "no golden " + golden_path + " (" + error + "); run with UPDATE_GOLDENS=1 to create it";
    const ImageDiff d = CompareImages(actual, golden);
    if (WithinGoldenTolerance(d)) return "";
    std::filesystem::create_directories(out_dir);
    const std::string stem = out_dir + "/" + name + "." + check.renderer;
    render::WritePng(stem + ".actual.png", actual, &error);
    if (d.same_size) render::WritePng(stem + ".diff.png", d.diff, &error);
    if (!d.same_size)
        return name + ": size " + std::to_string(actual.width) + "x" + std::to_string(actual.height) + ", golden is " +
               std::to_string(golden.width) + "x" + std::to_string(golden.height) + "; actual written to " + out_dir;
    return name + " (" + check.renderer + "): " + DescribeDiff(d) + "; actual and diff written to " + out_dir;
}

}  // namespace gpm::testing
