// Benchmarks of the foundation issue, side by side in one run (scripts/bench):
//   - `gpm snapshot` of an ARC scene, process start to PNG on disk, and its parts
//     (OSMesa context, first frame, PNG encoding fast vs smallest);
//   - one frame of the ARC view with the largest ARC task at 1280x800;
//   - encode + decode + score of all 800 ARC tasks with builtin:identity.
// The ARC corpus is found through $GPM_ARC_DIR or ../shared/data/arc beside the
// checkout; benchmarks that need it are skipped with a message when it is absent.
#include <benchmark/benchmark.h>
#ifdef GPM_BENCH_OTHER_PNG
#include <png.h>
#include <spng.h>

#include <csetjmp>
#endif
#include <stb_image_write.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <vector>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "app/sources/arc_source.h"
#include "app/scene.h"
#include "app/ui_host.h"
#include "app/views/arc/arc_view.h"
#include "app/workbench.h"
#include "render/png.h"
#include "tasks/model/builtin_models.h"
#include "tasks/transform/arc_eval.h"

namespace {

std::string ArcDir() {
    if (const char* env = std::getenv("GPM_ARC_DIR"); env && *env) return env;
    return std::string(GPM_SOURCE_DIR) + "/../shared/data/arc";
}

const std::string kScene = std::string(GPM_SOURCE_DIR) + "/assets/scenes/arc_prediction_diff.json";
const std::string kOut = "/tmp/gpm_bench_snapshot.png";

int RunProcess(const std::vector<std::string>& args) {
    const pid_t pid = fork();
    if (pid == 0) {
        std::vector<char*> argv;
        for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        execv(argv[0], argv.data());
        _exit(127);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void BM_SnapshotProcess(benchmark::State& state) {
    for (auto _ : state) {
        if (RunProcess({GPM_EXE, "snapshot", "--scene", kScene, "--out", kOut}) != 0) {
            state.SkipWithError("gpm snapshot failed");
            return;
        }
    }
}
BENCHMARK(BM_SnapshotProcess)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(10);

void BM_OffscreenContext(benchmark::State& state) {
    for (auto _ : state) {
        std::string error;
        auto host = gpm::UiHost::CreateOffscreen({1280, 800}, &error);
        if (!host) state.SkipWithError(error.c_str());
    }
}
BENCHMARK(BM_OffscreenContext)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(10);

void BM_FirstFrame(benchmark::State& state) {
    const gpm::AppState scene = gpm::LoadSceneFile(kScene);
    for (auto _ : state) {
        state.PauseTiming();
        std::string error;
        auto host = gpm::UiHost::CreateOffscreen({1280, 800}, &error);
        gpm::Workbench wb(scene, gpm::RegisteredViews(gpm::LoadArcSource(gpm::DemoArcDir(), "", "all")));
        state.ResumeTiming();
        host->Frame(wb);
        host->Capture();
    }
}
BENCHMARK(BM_FirstFrame)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(10);

// stb_image_write with filter 0 at level 1 on RGB: the Fast encoder before zlib replaced it.
std::size_t StbFastPng(const gpm::render::Image& image) {
    std::vector<unsigned char> rgb(static_cast<std::size_t>(image.width) * image.height * 3);
    for (std::size_t i = 0, n = rgb.size() / 3; i < n; ++i) std::memcpy(&rgb[i * 3], &image.rgba[i * 4], 3);
    std::vector<unsigned char> bytes;
    stbi_write_force_png_filter = 0;
    stbi_write_png_compression_level = 1;
    stbi_write_png_to_func(
        [](void* context, void* data, int size) {
            auto* out = static_cast<std::vector<unsigned char>*>(context);
            out->insert(out->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + size);
        },
        &bytes, image.width, image.height, 3, rgb.data(), image.width * 3);
    stbi_write_force_png_filter = -1;
    stbi_write_png_compression_level = 8;
    return bytes.size();
}

#ifdef GPM_BENCH_OTHER_PNG
// libpng and libspng asked for what our writer does: RGB, no filter, zlib level 1, to memory.
std::size_t LibpngFastPng(const gpm::render::Image& image) {
    png_structp write = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(write);
    std::vector<unsigned char> bytes;
    if (setjmp(png_jmpbuf(write))) {
        png_destroy_write_struct(&write, &info);
        return 0;
    }
    png_set_write_fn(
        write, &bytes,
        [](png_structp p, png_bytep data, png_size_t size) {
            auto* out = static_cast<std::vector<unsigned char>*>(png_get_io_ptr(p));
            out->insert(out->end(), data, data + size);
        },
        nullptr);
    png_set_IHDR(write, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_filter(write, 0, PNG_FILTER_NONE);
    png_set_compression_level(write, 1);
    png_write_info(write, info);
    png_set_filler(write, 0, PNG_FILLER_AFTER);  // on write: drop each row's fourth byte
    for (int y = 0; y < image.height; ++y)
        png_write_row(write, const_cast<png_bytep>(image.rgba.data() + static_cast<std::size_t>(y) * image.width * 4));
    png_write_end(write, info);
    png_destroy_write_struct(&write, &info);
    return bytes.size();
}

std::size_t SpngFastPng(const gpm::render::Image& image) {
    spng_ctx* ctx = spng_ctx_new(SPNG_CTX_ENCODER);
    spng_set_option(ctx, SPNG_ENCODE_TO_BUFFER, 1);
    spng_set_option(ctx, SPNG_IMG_COMPRESSION_LEVEL, 1);
    spng_set_option(ctx, SPNG_FILTER_CHOICE, SPNG_DISABLE_FILTERING);
    spng_ihdr ihdr{};
    ihdr.width = static_cast<std::uint32_t>(image.width);
    ihdr.height = static_cast<std::uint32_t>(image.height);
    ihdr.bit_depth = 8;
    ihdr.color_type = SPNG_COLOR_TYPE_TRUECOLOR_ALPHA;  // spng 0.7 cannot drop alpha while encoding
    spng_set_ihdr(ctx, &ihdr);
    std::size_t size = 0;
    if (spng_encode_image(ctx, image.rgba.data(), image.rgba.size(), SPNG_FMT_PNG, SPNG_ENCODE_FINALIZE) == 0) {
        int error = 0;
        void* png = spng_get_png_buffer(ctx, &size, &error);
        std::free(png);
    }
    spng_ctx_free(ctx);
    return size;
}
#endif

void BM_PngWrite(benchmark::State& state) {
    std::string error;
    auto host = gpm::UiHost::CreateOffscreen({1280, 800}, &error);
    gpm::Workbench wb(gpm::LoadSceneFile(kScene), gpm::RegisteredViews(gpm::LoadArcSource(gpm::DemoArcDir(), "", "all")));
    for (int i = 0; i < 3; ++i) host->Frame(wb);
    const gpm::render::Image image = host->Capture();
    if (state.range(0) == 5) {  // ours as the batch writes: the file, no fsync
        for (auto _ : state) gpm::render::WritePng(kOut, image, &error, gpm::render::PngSpeed::Fast, false);
        state.SetLabel("fast: zlib level 1, filter 0 (file, no fsync)");
        state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(kOut));
        return;
    }
    if (state.range(0) >= 2) {
        using Encoder = std::size_t (*)(const gpm::render::Image&);
        Encoder encode = StbFastPng;
        const char* label = "before: stb, filter 0, level 1 (encoding only)";
#ifdef GPM_BENCH_OTHER_PNG
        if (state.range(0) == 3) encode = LibpngFastPng, label = "libpng 1.6, filter 0, level 1, RGB (encoding only)";
        if (state.range(0) == 4) encode = SpngFastPng, label = "libspng 0.7, filter 0, level 1, RGBA (encoding only)";
#else
        if (state.range(0) > 2) return state.SkipWithError("libpng-dev and libspng-dev: scripts/bench installs them");
#endif
        std::size_t bytes = 0;
        for (auto _ : state) bytes = encode(image);  // encoding only, no file
        state.SetLabel(label);
        state.counters["bytes"] = static_cast<double>(bytes);
        return;
    }
    const auto speed = state.range(0) == 0 ? gpm::render::PngSpeed::Fast : gpm::render::PngSpeed::Smallest;
    for (auto _ : state) gpm::render::WritePng(kOut, image, &error, speed);
    state.SetLabel(state.range(0) == 0 ? "fast: zlib level 1, filter 0 (file, fsync)" : "smallest: stb adaptive filters (file, fsync)");
    state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(kOut));
}
BENCHMARK(BM_PngWrite)->DenseRange(0, 5)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ReadPixels(benchmark::State& state) {
    std::string error;
    auto host = gpm::UiHost::CreateOffscreen({1280, 800}, &error);
    gpm::Workbench wb(gpm::LoadSceneFile(kScene), gpm::RegisteredViews(gpm::LoadArcSource(gpm::DemoArcDir(), "", "all")));
    host->Frame(wb);
    for (auto _ : state) benchmark::DoNotOptimize(host->Capture());
}
BENCHMARK(BM_ReadPixels)->Unit(benchmark::kMillisecond)->UseRealTime();

// The task with the most cells: its grids are 30x30 and every pair is shown.
std::string LargestTaskId(const gpm::ArcTaskSet& set) {
    std::string best;
    long most = -1;
    for (const auto& t : set.tasks) {
        long cells = 0;
        for (const auto& p : t.train) cells += p.input.rows * p.input.cols + p.output->rows * p.output->cols;
        for (const auto& p : t.test) cells += p.input.rows * p.input.cols + (p.output ? p.output->rows * p.output->cols : 0);
        if (cells > most) most = cells, best = t.id;
    }
    return best;
}

// The largest ARC task with its answer shown, on a host whose first frames are drawn.
struct LargestTaskFrame {
    std::unique_ptr<gpm::UiHost> host;
    std::unique_ptr<gpm::Workbench> wb;
    std::string task;
};
std::optional<LargestTaskFrame> OpenLargestTask(benchmark::State& state) {
    if (!std::filesystem::exists(ArcDir())) {
        state.SkipWithError("ARC corpus not found: set GPM_ARC_DIR");
        return std::nullopt;
    }
    gpm::ArcSource source = gpm::LoadArcSource(ArcDir(), "", "all");
    gpm::AppState scene;
    gpm::ArcViewState arc;
    arc.task = LargestTaskId(source.set);
    arc.predict = true;
    arc.show_truth = true;
    gpm::SetArcState(scene, arc);
    std::string error;
    LargestTaskFrame f{gpm::UiHost::CreateOffscreen({1280, 800}, &error), nullptr, arc.task};
    f.wb = std::make_unique<gpm::Workbench>(scene, gpm::RegisteredViews(std::move(source)));
    for (int i = 0; i < 5; ++i) f.host->Frame(*f.wb);
    return f;
}

// A frame as the offscreen backend draws it: with GL (GPM_OFFSCREEN=osmesa, as the
// window draws) NewFrame .. RenderDrawData + glFinish; with the software rasteriser
// only ImGui's side, since it rasterises when captured (BM_FrameAndCaptureLargestTask).
void BM_FrameLargestTask(benchmark::State& state) {
    auto f = OpenLargestTask(state);
    if (!f) return;
    for (auto _ : state) f->host->Frame(*f->wb);
    state.SetLabel(std::string(f->host->Backend().Name()) + ", task " + f->task);
}
BENCHMARK(BM_FrameLargestTask)->Unit(benchmark::kMillisecond)->UseRealTime();

// A frame and its pixels in memory: what each exported image costs before its PNG.
void BM_FrameAndCaptureLargestTask(benchmark::State& state) {
    auto f = OpenLargestTask(state);
    if (!f) return;
    for (auto _ : state) {
        f->host->Frame(*f->wb);
        benchmark::DoNotOptimize(f->host->Capture());
    }
    state.SetLabel(std::string(f->host->Backend().Name()) + ", task " + f->task);
}
BENCHMARK(BM_FrameAndCaptureLargestTask)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FrameDemoTask(benchmark::State& state) {
    std::string error;
    auto host = gpm::UiHost::CreateOffscreen({1280, 800}, &error);
    gpm::Workbench wb(gpm::LoadSceneFile(kScene), gpm::RegisteredViews(gpm::LoadArcSource(gpm::DemoArcDir(), "", "all")));
    for (int i = 0; i < 5; ++i) host->Frame(wb);
    for (auto _ : state) host->Frame(wb);
}
BENCHMARK(BM_FrameDemoTask)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_EncodeDecodeScoreAll(benchmark::State& state) {
    if (!std::filesystem::exists(ArcDir())) {
        state.SkipWithError("ARC corpus not found: set GPM_ARC_DIR");
        return;
    }
    const gpm::ArcSource source = gpm::LoadArcSource(ArcDir(), "", "all");
    auto model = gpm::CreateBuiltinModel("builtin:identity");
    gpm::ArcPromptSettings settings;
    settings.format = state.range(0) == 0 ? "listing" : state.range(0) == 1 ? "spaced" : "dense";
    for (auto _ : state) {
        gpm::ArcSummary summary;
        for (const auto& task : source.set.tasks) summary.Add(gpm::RunArcTask(task, settings, *model));
        benchmark::DoNotOptimize(summary);
    }
    state.SetLabel(std::to_string(source.set.tasks.size()) + " tasks, " + settings.format);
}
BENCHMARK(BM_EncodeDecodeScoreAll)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_LoadCorpus(benchmark::State& state) {
    if (!std::filesystem::exists(ArcDir())) {
        state.SkipWithError("ARC corpus not found: set GPM_ARC_DIR");
        return;
    }
    for (auto _ : state) benchmark::DoNotOptimize(gpm::LoadArcTasks(ArcDir(), gpm::ArcSplit::All));
}
BENCHMARK(BM_LoadCorpus)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
