// `gpm snapshot` and `gpm tour`: render views offscreen to PNG files.
#include "app/cli/command_snapshot.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>

#include "app/app_state.h"
#include "app/sources/arc_source.h"
#include "app/cli/exit_codes.h"
#include "app/cli/options.h"
#include "app/cli/open_store.h"
#include "app/cli/output_guard.h"
#include "app/scene.h"
#include "app/snapshot.h"
#include "app/views/arc/arc_state.h"
#include "app/ui_host.h"
#include "app/workbench.h"
#include "render/backend.h"
#include "render/png.h"
#include "tasks/core/error.h"

namespace gpm {
namespace {

const CLI::Validator kView(
    [](std::string& value) -> std::string {
        for (const auto& name : ViewNames())
            if (value == name) return "";
        return "unknown view \"" + value + "\" (views: " + ViewNameList() + ")";
    },
    "VIEW");

}  // namespace

ReadPaths SnapshotReadPaths(const SnapshotOptions& o, const AppState& state) {
    ReadPaths read;
    std::error_code ec;
    for (const std::string& path : {o.scene, o.alphabet, o.arc_dir, state.data.arc_dir}) {
        if (path.empty() || !std::filesystem::exists(path, ec)) continue;
        if (std::filesystem::is_directory(path, ec)) read.folders.push_back({path, ".json"});
        else read.files.push_back(path);
    }
    if (!o.run.empty()) read.store = ResolveStorePath(o.store);
    return read;
}

AppState SnapshotScene(const SnapshotOptions& o, const std::optional<StoredArcRun>& run) {
    AppState state;
    if (!o.scene.empty()) state = LoadSceneFile(o.scene);
    else state.view = o.view;
    ArcViewState arc = ArcStateOf(state);
    if (!o.task.empty()) {
        arc.task = o.task;
        arc.order.clear();
    }
    if (o.test_index) arc.test_index = *o.test_index;
    if (!o.split.empty()) state.data.split = o.split;
    if (run) {
        // The prompt the run sent: its format and alphabet ({} stands for the digits).
        arc.format = run->spec.format;
        arc.alphabet = run->spec.alphabet.Tokens() == Alphabet::Digits().Tokens() ? std::vector<std::string>{}
                                                                                : run->spec.alphabet.Tokens();
        if (o.arc_dir.empty()) state.data.arc_dir = run->spec.arc_dir;
        // The completion pane names the model that answered.
        state.model.name = run->spec.model.name;
        if (!run->spec.model.base_url.empty()) state.model.base_url = run->spec.model.base_url;
    }
    if (!o.format.empty()) arc.format = o.format;
    if (!o.alphabet.empty()) arc.alphabet = ArcAlphabetTokens(o.alphabet, arc.format);
    if (!o.model.empty()) state.model.name = o.model;
    if (o.predict) arc.predict = true;
    if (o.show_truth) arc.show_truth = true;
    SetArcState(state, arc);
    if (o.size) {
        state.window_width = o.size->width;
        state.window_height = o.size->height;
    }
    return state;
}

int OpenSnapshotRun(const SnapshotOptions& o, std::unique_ptr<ExperimentStore>* store,
                    std::optional<StoredArcRun>* run) {
    if (o.run.empty()) return kExitOk;
    OpenedStore opened = OpenStore(o.store, StoreUse::ExistingToRead, "gpm " + o.command);
    if (!opened.store) return opened.exit_code;
    *store = std::move(opened.store);
    *run = ReadArcRun(**store, o.run);
    return kExitOk;
}

SnapshotData LoadSnapshotData(const SnapshotOptions& o, const AppState& scene, ExperimentStore* store,
                              const std::optional<StoredArcRun>& run, int threads) {
    SnapshotData data;
    data.arc = std::make_shared<const ArcSource>(LoadArcSource(o.arc_dir, scene.data.arc_dir, scene.data.split, threads));
    if (run && store) {
        data.run = run;
        data.shown.arc = ArcResultsOver(store->Results(run->run.id), *data.arc, &data.warning);
        data.shown.run = run->run;
    }
    return data;
}

int RunSnapshot(const SnapshotOptions& o) {
    const std::string command = "gpm " + o.command;
    try {
        // The run first: its folder, format and alphabet shape the scene.
        std::unique_ptr<ExperimentStore> store;
        std::optional<StoredArcRun> run;
        if (const int code = OpenSnapshotRun(o, &store, &run); code != kExitOk) return code;
        const AppState state = SnapshotScene(o, run);
        if (const std::string conflict = OutputConflict("--out", o.out, SnapshotReadPaths(o, state)); !conflict.empty())
            throw InputError(conflict);
        // The host (with GL: Mesa and LLVM loaded, most of its cost) is made on a thread
        // while the tasks are read; a failure is left to Render, which says why.
        const render::Size size{state.window_width, state.window_height};
        std::unique_ptr<UiHost> host;
        double host_ms = 0;
        std::jthread make_host([&host, &host_ms, size] {  // joined also when the data throw
            const auto start = std::chrono::steady_clock::now();
            std::string ignored;
            host = UiHost::CreateOffscreen(size, &ignored);
            if (host) host->HandToAnotherThread();
            host_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        });
        const auto data_start = std::chrono::steady_clock::now();
        // With GL one thread (the other core makes the context meanwhile: 0.01 s less);
        // the software rasteriser's host is made in ~10 ms, so the tasks take the cores.
        const SnapshotData data = LoadSnapshotData(o, state, store.get(), run, render::OffscreenIsSoftware() ? 0 : 1);
        const double data_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - data_start).count();
        make_host.join();
        for (const auto& e : data.arc->set.errors) std::fprintf(stderr, "gpm: skipped %s\n", e.c_str());
        if (!data.warning.empty()) std::fprintf(stderr, "%s: %s\n", command.c_str(), data.warning.c_str());
        SnapshotTimings t;
        // Without one, Render makes the host (and says why it cannot).
        const std::string backend_name = host ? host->Backend().Name() : "failed; made again after the data";
        OffscreenRenderer renderer;
        if (host) renderer.Adopt(std::move(host), size);
        const render::Image image = renderer.Render(state, data.arc, data.shown, o.frames, &t);
        std::string error;
        const auto png_start = std::chrono::steady_clock::now();
        if (!render::WritePng(o.out, image, &error)) {
            std::fprintf(stderr, "%s: %s\n", command.c_str(), error.c_str());
            return kExitFailure;
        }
        if (o.timings)
            std::fprintf(stderr,
                         "timings: tasks and run %.1f ms beside the renderer %.1f ms (a thread, %s), views %.1f ms, "
                         "first frame %.1f ms, %d more frames %.1f ms (only the last drawn), capture %.1f ms, PNG %.1f ms\n",
                         data_ms, host_ms + t.context_ms, backend_name.c_str(), t.load_ms, t.first_frame_ms, t.frames - 1, t.frames_ms, t.capture_ms,
                         std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - png_start).count());
        return kExitOk;
    } catch (const InputError& e) {
        std::fprintf(stderr, "%s: %s\n", command.c_str(), e.what());
        return kExitBadInput;
    } catch (const std::runtime_error& e) {  // StoreError, no GL context
        std::fprintf(stderr, "%s: %s\n", command.c_str(), e.what());
        return kExitFailure;
    }
}

int RunTour(const std::string& out_dir, const std::string& arc_dir) {
    namespace fs = std::filesystem;
    std::vector<fs::path> scenes;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(AssetDir() + "/scenes", ec))
        if (entry.path().extension() == ".json") scenes.push_back(entry.path());
    if (scenes.empty()) {
        std::fprintf(stderr, "gpm tour: no scenes in %s/scenes\n", AssetDir().c_str());
        return kExitFailure;
    }
    std::sort(scenes.begin(), scenes.end());
    ReadPaths read;
    read.folders.push_back({AssetDir() + "/scenes", ".json"});
    if (!arc_dir.empty()) read.folders.push_back({arc_dir, ".json"});
    std::string conflict = OutputConflict("--out", out_dir, read);
    if (conflict.empty() && fs::exists(out_dir, ec) && !fs::is_directory(out_dir, ec))
        conflict = "--out: " + out_dir + " is a file, expected a folder for the PNG files";
    if (!conflict.empty()) {
        std::fprintf(stderr, "gpm tour: %s\n", conflict.c_str());
        return kExitBadInput;
    }
    fs::create_directories(out_dir, ec);
    int failures = 0;
    for (const auto& scene : scenes) {
        SnapshotOptions o;
        o.scene = scene.string();
        o.arc_dir = arc_dir;
        o.out = (fs::path(out_dir) / scene.stem()).string() + ".png";
        const auto start = std::chrono::steady_clock::now();
        const int rc = RunSnapshot(o);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        if (rc == kExitOk) std::printf("  %-40s %6.0f ms\n", o.out.c_str(), ms);
        failures += rc != kExitOk;
    }
    std::printf("The tour is in %s (%zu views rendered offscreen)\n", fs::absolute(out_dir).string().c_str(),
                scenes.size() - static_cast<size_t>(failures));
    return failures ? kExitFailure : kExitOk;
}

void AddSnapshotCommands(CliRegistry& cli) {
    struct Given {
        SnapshotOptions snapshot;
        std::string size;  // WxH
        std::string tour_out = "out/tour", tour_arc_dir;
    };
    auto o = std::make_shared<Given>();
    SnapshotOptions& snap = o->snapshot;
    CLI::App* cmd = cli.root.add_subcommand("snapshot", "Render a view offscreen to a PNG file");
    AddVersionFlag(cmd);
    auto* scene = cmd->add_option("--scene", snap.scene, "Scene file to render")->check(CLI::ExistingFile);
    auto* view = cmd->add_option("--view", snap.view, "View to render: " + ViewNameList())->check(kView);
    scene->excludes(view);
    cmd->add_option("--task", snap.task, "Task id to show");
    cmd->add_option("--test", snap.test_index, "Test input index (0-based)")->check(CLI::Range(0, 100));
    cmd->add_option("--arc-dir", snap.arc_dir, "ARC task file or folder");
    AddSplitOption(cmd, snap.split);
    AddPromptFormatOption(cmd, snap.format);
    AddAlphabetOption(cmd, snap.alphabet);
    AddBuiltinModelOption(cmd, snap.model, "Model for --predict");
    cmd->add_flag("--predict", snap.predict, "Run the model before rendering");
    cmd->add_flag("--show-truth", snap.show_truth, "Show the expected answer");
    AddStoredRunOption(cmd, snap.run, "Show the answers of this stored ARC run (id or last); no model is asked")
        ->excludes("--predict");
    AddStoreOption(cmd, snap.store);
    cmd->add_flag("--timings", snap.timings, "Print how long each phase took");
    cmd->add_option("--frames", snap.frames, "Frames to draw before the capture")->check(CLI::Range(1, 100));
    cmd->add_option("--out", snap.out, "PNG file to write")->required();
    AddSizeOption(cmd, o->size, "Image size (default: the scene's window, else 1280x800)");
    cli.OnRun(cmd, [o] {
        if (o->snapshot.scene.empty() && o->snapshot.view.empty()) {
            std::fprintf(stderr, "gpm snapshot: give --scene FILE or --view NAME\n");
            return kExitBadInput;
        }
        if (!o->size.empty()) o->snapshot.size = ParseSize(o->size);
        return RunSnapshot(o->snapshot);
    });

    CLI::App* tour = cli.root.add_subcommand("tour", "Render every demo scene to PNG files");
    AddVersionFlag(tour);
    tour->add_option("--out", o->tour_out, "Folder for the PNG files")->capture_default_str();
    tour->add_option("--arc-dir", o->tour_arc_dir, "ARC tasks for the scenes (default: the demo tasks)");
    cli.OnRun(tour, [o] { return RunTour(o->tour_out, o->tour_arc_dir); });
}

}  // namespace gpm
