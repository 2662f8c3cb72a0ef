#include "render/png.h"

#include <fcntl.h>
#include <stb_image.h>
#include <stb_image_write.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>
#include <mutex>

namespace gpm::render {
namespace {

// stb's filter choice is a global; encodings that set it take turns.
std::mutex g_encode_mutex;

struct EncodeTarget {
    std::vector<unsigned char> bytes;
};

void AppendBytes(void* context, void* data, int size) {
    auto* target = static_cast<EncodeTarget*>(context);
    const auto* begin = static_cast<const unsigned char*>(data);
    target->bytes.insert(target->bytes.end(), begin, begin + size);
}

void AppendBigEndian(std::vector<unsigned char>& out, std::uint32_t value) {
    for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<unsigned char>(value >> shift));
}

void AppendChunk(std::vector<unsigned char>& out, const char* type, const unsigned char* data, std::size_t size) {
    AppendBigEndian(out, static_cast<std::uint32_t>(size));
    const std::size_t start = out.size();
    out.insert(out.end(), type, type + 4);
    if (size) out.insert(out.end(), data, data + size);
    AppendBigEndian(out, static_cast<std::uint32_t>(
                             crc32(0, out.data() + start, static_cast<uInt>(out.size() - start))));
}

// RGB, filter 0 on every row, zlib's deflate at level 1: 6-11 ms at 1280x800 where
// stb's encoder with the same settings takes 28-33 ms, and the file is a little
// smaller (BENCHMARKS.md, BM_PngWrite). Rows go to deflate a strip at a time, so that
// no frame-sized copy of the pixels is made (memory, and the page faults of touching it).
bool EncodeFast(const Image& image, std::vector<unsigned char>* out) {
    const std::size_t row = static_cast<std::size_t>(image.width) * 3 + 1;
    const int strip_rows = std::max(1, static_cast<int>((64u << 10) / row));
    std::vector<unsigned char> strip(row * static_cast<std::size_t>(strip_rows));
    z_stream z{};
    if (deflateInit2(&z, 1, Z_DEFLATED, 15, 8, Z_DEFAULT_STRATEGY) != Z_OK) return false;
    static const unsigned char kSignature[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    out->assign(kSignature, kSignature + sizeof kSignature);
    std::vector<unsigned char> header;
    AppendBigEndian(header, static_cast<std::uint32_t>(image.width));
    AppendBigEndian(header, static_cast<std::uint32_t>(image.height));
    header.insert(header.end(), {8, 2, 0, 0, 0});  // 8 bits, RGB, deflate, filter set 0, no interlace
    AppendChunk(*out, "IHDR", header.data(), header.size());
    // The IDAT chunk is written in place: its length and CRC once deflate is done.
    const std::size_t idat = out->size();
    AppendBigEndian(*out, 0);
    out->insert(out->end(), {'I', 'D', 'A', 'T'});
    unsigned char chunk[64u << 10];
    int status = Z_OK;
    for (int y = 0; y < image.height; y += strip_rows) {
        const int rows = std::min(strip_rows, image.height - y);
        unsigned char* dst = strip.data();
        for (int r = 0; r < rows; ++r) {
            const std::uint8_t* src = &image.rgba[static_cast<std::size_t>(y + r) * image.width * 4];
            *dst++ = 0;  // filter: none
            for (int x = 0; x < image.width; ++x, src += 4, dst += 3) std::memcpy(dst, src, 3);
        }
        const bool last = y + rows >= image.height;
        z.next_in = strip.data();
        z.avail_in = static_cast<uInt>(row * static_cast<std::size_t>(rows));
        // Until deflate has taken the strip (output space left over) and, at the end,
        // written the stream's end. Z_BUF_ERROR (no progress possible) is not an error.
        do {
            z.next_out = chunk;
            z.avail_out = sizeof chunk;
            status = deflate(&z, last ? Z_FINISH : Z_NO_FLUSH);
            if (status == Z_STREAM_ERROR) break;
            out->insert(out->end(), chunk, chunk + (sizeof chunk - z.avail_out));
        } while (z.avail_out == 0 || (last && status == Z_OK));
        if (status == Z_STREAM_ERROR) break;
    }
    deflateEnd(&z);
    if (status != Z_STREAM_END) return false;
    const std::size_t size = out->size() - idat - 8;
    for (int i = 0; i < 4; ++i) (*out)[idat + static_cast<std::size_t>(i)] = static_cast<unsigned char>(size >> (24 - 8 * i));
    AppendBigEndian(*out, static_cast<std::uint32_t>(crc32(0, out->data() + idat + 4, static_cast<uInt>(size + 4))));
    AppendChunk(*out, "IEND", nullptr, 0);
    return true;
}

std::string ErrnoText() {
    return std::strerror(errno);
}

// Writes all bytes to a new file at `path`, fsyncs (with `sync`) and closes it.
bool WriteFileDurably(const std::string& path, const std::vector<unsigned char>& bytes, bool sync, std::string* error) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) {
        *error = "cannot create " + path + ": " + ErrnoText();
        return false;
    }
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            *error = "cannot write " + path + ": " + ErrnoText();
            ::close(fd);
            return false;
        }
        done += static_cast<std::size_t>(n);
    }
    if (sync && ::fsync(fd) != 0) {
        *error = "cannot flush " + path + ": " + ErrnoText();
        ::close(fd);
        return false;
    }
    if (::close(fd) != 0) {
        *error = "cannot close " + path + ": " + ErrnoText();
        return false;
    }
    return true;
}

}  // namespace

bool WritePng(const std::string& path, const Image& image, std::string* error, PngSpeed speed, bool sync) {
    std::string scratch;
    if (!error) error = &scratch;
    const std::size_t expected = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4;
    if (image.width <= 0 || image.height <= 0 || image.rgba.size() != expected) {
        *error = "cannot write " + path + ": the image is empty or its pixel buffer does not match " +
                 std::to_string(image.width) + "x" + std::to_string(image.height);
        return false;
    }

    EncodeTarget encoded;
    if (speed == PngSpeed::Fast) {
        if (!EncodeFast(image, &encoded.bytes)) {
            *error = "cannot encode " + path + " as PNG (out of memory?)";
            return false;
        }
    } else {
        std::lock_guard<std::mutex> lock(g_encode_mutex);
        // Captures are opaque, so the file holds RGB: a quarter less to compress.
        std::vector<unsigned char> rgb(static_cast<std::size_t>(image.width) * image.height * 3);
        for (std::size_t i = 0, n = rgb.size() / 3; i < n; ++i) std::memcpy(&rgb[i * 3], &image.rgba[i * 4], 3);
        const int saved_filter = stbi_write_force_png_filter;
        const int saved_level = stbi_write_png_compression_level;
        // stb's adaptive filters at its default level.
        stbi_write_force_png_filter = -1;
        stbi_write_png_compression_level = 8;
        const int ok = stbi_write_png_to_func(AppendBytes, &encoded, image.width, image.height, 3, rgb.data(),
                                              image.width * 3);
        stbi_write_force_png_filter = saved_filter;
        stbi_write_png_compression_level = saved_level;
        if (!ok) {
            *error = "cannot encode " + path + " as PNG (out of memory?)";
            return false;
        }
    }

    // Beside the target, so that the rename stays on one file system.
    static std::atomic<unsigned> counter{0};
    const std::string temporary =
        path + ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));
    if (!WriteFileDurably(temporary, encoded.bytes, sync, error)) {
        ::unlink(temporary.c_str());
        return false;
    }
    if (std::rename(temporary.c_str(), path.c_str()) != 0) {
        *error = "cannot rename " + temporary + " to " + path + ": " + ErrnoText();
        ::unlink(temporary.c_str());
        return false;
    }
    return true;
}

bool ReadPng(const std::string& path, Image* image, std::string* error) {
    std::string scratch;
    if (!error) error = &scratch;
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (!file) {
        *error = "cannot open " + path + ": " + ErrnoText();
        return false;
    }
    int width = 0;
    int height = 0;
    int channels = 0;
    stbi_uc* pixels = stbi_load_from_file(file, &width, &height, &channels, 4);
    std::fclose(file);
    if (!pixels) {
        const char* why = stbi_failure_reason();
        *error = "cannot read " + path + " as an image: " + (why ? why : "unknown error");
        return false;
    }
    image->width = width;
    image->height = height;
    image->rgba.assign(pixels, pixels + static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
    stbi_image_free(pixels);
    return true;
}

}  // namespace gpm::render
