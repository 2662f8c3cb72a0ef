// Benchmarks of the foundation issue, side by side in one run (scripts/bench):
//   - `gpm snapshot` of an ARC scene, process start to PNG on disk, and its parts
//     (OSMesa context, first frame, PNG encoding fast vs smallest);
//   - one frame of the ARC view with the largest ARC task at 1280x800;
//   - encode + decode + score of all 800 ARC tasks with builtin:identity.
// The ARC corpus is found through $GPM_ARC_DIR or ../shared/data/arc beside the
// checkout; benchmarks that need it are skipped with a message when it is absent.
#include <benchmark/benchmark.h>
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

void BM_PngWrite(benchmark::State& state) {
    std::string error;
    auto host = gpm::UiHost::CreateOffscreen({1280, 800}, &error);
    gpm::Workbench wb(gpm::LoadSceneFile(kScene), gpm::RegisteredViews(gpm::LoadArcSource(gpm::DemoArcDir(), "", "all")));
    for (int i = 0; i < 3; ++i) host->Frame(wb);
    const gpm::render::Image image = host->Capture();
    if (state.range(0) == 2) {
        std::size_t bytes = 0;
        for (auto _ : state) bytes = StbFastPng(image);  // encoding only, no file
        state.SetLabel("before: stb, filter 0, level 1 (encoding only)");
        state.counters["bytes"] = static_cast<double>(bytes);
        return;
    }
    const auto speed = state.range(0) == 0 ? gpm::render::PngSpeed::Fast : gpm::render::PngSpeed::Smallest;
    for (auto _ : state) gpm::render::WritePng(kOut, image, &error, speed);
    state.SetLabel(state.range(0) == 0 ? "fast: zlib level 1, filter 0 (file, fsync)" : "smallest: stb adaptive filters (file, fsync)");
    state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(kOut));
}
BENCHMARK(BM_PngWrite)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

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
