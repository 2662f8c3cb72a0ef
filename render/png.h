#pragma once
// PNG files: written with zlib directly (Fast) or stb_image_write (Smallest; libstb.so
// already holds its implementation), read with stb_image. Images are written as RGB:
// captures are opaque (alpha forced to 255).
#include <string>

#include "render/backend.h"

namespace gpm::render {

enum class PngSpeed {
    Fast,     // no filter, zlib's deflate at level 1 (the default): 6-11 ms at 1280x800
    Smallest  // stb's adaptive filters at level 8 (goldens are written so): 85-90 ms, and on
              // UI frames no smaller than Fast (BENCHMARKS.md, BM_PngWrite)
};

// Writes atomically (temporary file PATH.tmpPID-N, then rename): an interrupted or
// crashed writer never leaves a partial file under `path`. With `sync` the file is
// also flushed to disk before the rename (fsync: 15-30 ms here); batch export passes
// false and syncs its folder once at the end. Returns false and sets error.
bool WritePng(const std::string& path, const Image& image, std::string* error,
              PngSpeed speed = PngSpeed::Fast, bool sync = true);
// Reads an RGBA PNG (for golden comparisons). Returns false and sets error.
bool ReadPng(const std::string& path, Image* image, std::string* error);

}  // namespace gpm::render
