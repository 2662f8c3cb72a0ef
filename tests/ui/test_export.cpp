// `gpm export arc | pcfg | sinusoid` end to end: images named per test input and equal to `gpm snapshot`
// of the same state, the contact sheet's layout and its index, Ctrl+C mid-export, a bad
// task file, more jobs than work, and bad option values.
#include <doctest/doctest.h>

#include <signal.h>

#include <array>
#include <cstdio>
#include <set>

#include "app/cli/command_export.h"
#include "app/scene.h"
#include "app/store/experiment_store.h"
#include "app/sweep/sinusoid_run.h"
#include "tasks/model/builtin_models.h"
#include "render/contact_sheet.h"
#include "render/png.h"
#include "tests/golden/image_compare.h"
#include "tests/store/store_test_support.h"

namespace {

namespace fs = std::filesystem;
using gpm::test::RunGpm;
using gpm::test::TempDir;

std::set<std::string> Files(const fs::path& dir) {
    std::set<std::string> names;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) names.insert(entry.path().filename().string());
    return names;
}

gpm::render::Image Read(const fs::path& file) {
    gpm::render::Image image;
    std::string error;
    REQUIRE_MESSAGE(gpm::render::ReadPng(file.string(), &image, &error), error);
    return image;
}

// The demo tasks' test inputs: 7 tasks, fill_rows has two.
const std::set<std::string> kDemoImages = {"corners_0.png", "fill_rows_0.png", "fill_rows_1.png",
                                           "gravity_no_answer_0.png", "grow_0.png", "mirror_0.png",
                                           "mirror_symmetric_0.png", "recolor_0.png"};

// A stored run over the demo tasks: builtin:identity solves some and misses others.
std::string StoreDemoRun(const TempDir& dir) {
    const std::string store = dir / "runs.sqlite";
    const auto r = RunGpm({"eval", "arc", "--arc-dir", gpm::test::DemoArcDir(), "--model", "builtin:identity",
                           "--store", store, "--quiet"},
                          dir.Path());
    REQUIRE_MESSAGE(r.code != 2, r.err);
    return store;
}

}  // namespace

TEST_CASE("export arc: one PNG per test input, each equal to gpm snapshot of the same state; sheet and index") {
    TempDir dir;
    const std::string store = StoreDemoRun(dir);
    const std::string out = dir / "images";
    const std::string sheet = (dir.Path() / "sheet" / "sheet.png").string();
    const auto r = RunGpm({"export", "arc", "--arc-dir", gpm::test::DemoArcDir(), "--run", "last", "--store", store,
                           "--out-dir", out, "--jobs", "2", "--sheet", sheet, "--quiet"},
                          dir.Path());
    REQUIRE_MESSAGE(r.code == 0, r.err);
    CHECK(r.out.find("8 of 8 images") != std::string::npos);
    CHECK(Files(out) == kDemoImages);  // nothing else: no temporary file is left

    // A sample, drawn again one process per image by gpm snapshot.
    for (const auto& [task, test] : std::vector<std::pair<std::string, int>>{{"corners", 0}, {"fill_rows", 1}, {"recolor", 0}}) {
        CAPTURE(task);
        const std::string single = dir / (task + "-single.png");
        const auto s = RunGpm({"snapshot", "--view", "arc", "--arc-dir", gpm::test::DemoArcDir(), "--task", task, "--test",
                               std::to_string(test), "--run", "last", "--store", store, "--out", single},
                              dir.Path());
        REQUIRE_MESSAGE(s.code == 0, s.err);
        const auto diff = gpm::testing::CompareImages(Read(fs::path(out) / gpm::ExportImageName(task, test)), Read(single));
        CHECK_MESSAGE(gpm::testing::WithinGoldenTolerance(diff), gpm::testing::DescribeDiff(diff));
    }
    // The run's answers are shown: the images differ from those without the run.
    const std::string plain = dir / "plain.png";
    REQUIRE(RunGpm({"snapshot", "--view", "arc", "--arc-dir", gpm::test::DemoArcDir(), "--task", "corners", "--out", plain},
                   dir.Path())
                .code == 0);
    CHECK_FALSE(gpm::testing::WithinGoldenTolerance(
        gpm::testing::CompareImages(Read(fs::path(out) / "corners_0.png"), Read(plain))));

    // The sheet: every image in the layout's grid, framed in its verdict's colour.
    const gpm::render::Image picture = Read(sheet);
    const gpm::render::SheetGeometry g = gpm::render::LayoutSheet(8, 1280, 800, {}, 2);  // a run: two title lines
    CHECK(picture.width == g.width);
    CHECK(picture.height == g.height);
    CHECK(g.columns == 6);
    CHECK(g.rows == 2);
    const auto pixel = [&](int x, int y) {
        const auto* p = &picture.rgba[(static_cast<size_t>(y) * picture.width + x) * 4];
        return std::array<int, 3>{p[0], p[1], p[2]};
    };
    // Sorted by name: corners, fill_rows x2, gravity_no_answer (no expected output), grow, mirror, ...
    int green = 0, red = 0, grey = 0;
    for (int i = 0; i < 8; ++i) {
        const auto c = pixel(g.CellX(i) - 2, g.CellY(i) - 2);
        green += c == std::array<int, 3>{0x4C, 0xC3, 0x5A};
        red += c == std::array<int, 3>{0xE5, 0x48, 0x4D};
        grey += c == std::array<int, 3>{0x8A, 0x8F, 0x98};
    }
    CHECK(grey == 1);  // gravity_no_answer
    CHECK(green + red == 7);
    CHECK(green >= 1);  // identity solves mirror_symmetric
    CHECK(red >= 1);
    const std::string html = gpm::test::ReadText(dir.Path() / "sheet" / "sheet.html");
    int images = 0;
    for (size_t at = 0; (at = html.find("<img ", at)) != std::string::npos; ++at) ++images;
    CHECK(images == 8);
    CHECK(html.find("../images/corners_0.png") != std::string::npos);
    int ticks = 0;
    for (size_t at = 0; (at = html.find("\u2713 solved</figcaption>", at)) != std::string::npos; ++at) ++ticks;
    CHECK(ticks == green);
}

TEST_CASE("contact sheet layout: columns, rows and cell positions") {
    const gpm::render::SheetLayout layout;
    const auto one = gpm::render::LayoutSheet(1, 1280, 800, layout);
    CHECK(one.columns == 1);
    CHECK(one.thumb_height == 200);
    CHECK(one.width == 320 + 2 * layout.padding);
    const auto many = gpm::render::LayoutSheet(13, 1280, 800, layout);
    CHECK(many.columns == 6);
    CHECK(many.rows == 3);
    CHECK(many.CellX(7) == many.CellX(1));
    CHECK(many.CellY(7) == many.CellY(0) + many.row_height);
    CHECK(many.CellY(12) == many.CellY(0) + 2 * many.row_height);
    CHECK(many.CellX(5) + many.thumb_width + layout.padding == many.width);
    // A label longer than the thumbnail is cut, not spilled into the next cell.
    gpm::render::SheetCell a{gpm::render::Image{}, std::string(200, 'x'), gpm::render::SheetVerdict::Wrong};
    gpm::render::SheetCell b{gpm::render::Image{}, "", gpm::render::SheetVerdict::None};
    const gpm::render::Image sheet = gpm::render::ComposeSheet({a, b}, "title", layout);
    const auto g = gpm::render::LayoutSheet(2, 16, 10, layout);
    REQUIRE(sheet.width == g.width);
    const int y = g.CellY(0) + g.thumb_height + layout.label_height - 10;
    for (int x = g.CellX(1) - layout.padding + 2; x < g.CellX(1) - 3; ++x) {
        const auto* p = &sheet.rgba[(static_cast<size_t>(y) * sheet.width + x) * 4];
        CHECK(p[0] == gpm::render::kBackground.r);
    }
}

TEST_CASE("export arc: Ctrl+C mid-export stops with exit 130 and leaves only complete images") {
    for (const char* jobs : {"2", "1"}) {
        CAPTURE(jobs);
        TempDir dir;
        gpm::test::WriteGeneratedArcTasks(dir.Path() / "tasks", 60, 7);
        const fs::path out = dir.Path() / "images";
        gpm::test::Child child({"export", "arc", "--arc-dir", dir / "tasks", "--out-dir", out.string(), "--jobs", jobs,
                                "--size", "640x400", "--quiet"},
                               {{"GPM_STORE", dir / "store.sqlite"}}, dir.Path(), "export");
        // Once a few images are there, as a user would press Ctrl+C.
        const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(120);
        while (child.Running() && Files(out).size() < 3 && std::chrono::steady_clock::now() < end)
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        REQUIRE(child.Running());
        child.Signal(SIGINT);
        CHECK(child.Wait() == 130);
        const std::set<std::string> files = Files(out);
        CHECK(files.size() >= 3);
        // "N of M images": stopped before the end, and N counts the files there.
        int written = -1, total = -1;
        REQUIRE(std::sscanf(child.Stdout().c_str(), "%d of %d images", &written, &total) == 2);
        CHECK(written < total);
        CHECK(static_cast<size_t>(written) == files.size());
        for (const std::string& name : files) {
            CAPTURE(name);
            CHECK(fs::path(name).extension() == ".png");
            const gpm::render::Image image = Read(out / name);
            CHECK(image.width == 640);
            CHECK(image.height == 400);
        }
        CHECK(child.Stderr().find("interrupted") != std::string::npos);
    }
}

TEST_CASE("export arc: a bad task file is reported and skipped, the rest are exported") {
    TempDir dir;
    fs::copy(gpm::test::DemoArcDir(), dir.Path() / "tasks");
    gpm::test::WriteText(dir.Path() / "tasks" / "broken.json", "{\"train\": [");
    const auto r = RunGpm({"export", "arc", "--arc-dir", dir / "tasks", "--out-dir", dir / "images", "--quiet"}, dir.Path());
    CHECK(r.code == 1);
    CHECK(r.err.find("skipped") != std::string::npos);
    CHECK(r.err.find("broken.json") != std::string::npos);
    CHECK(r.out.find("1 task file skipped") != std::string::npos);
    CHECK(Files(dir.Path() / "images") == kDemoImages);
}

TEST_CASE("export arc: --jobs above the work uses one worker an image; --tasks picks") {
    TempDir dir;
    const auto r = RunGpm({"export", "arc", "--arc-dir", gpm::test::DemoArcDir(), "--tasks", "fill_rows,grow", "--jobs", "64",
                           "--out-dir", dir / "images", "--size", "320x200", "--quiet"},
                          dir.Path());
    REQUIRE_MESSAGE(r.code == 0, r.err);
    CHECK(r.out.find("3 of 3 images") != std::string::npos);
    CHECK(r.out.find("3 workers") != std::string::npos);
    CHECK(Files(dir.Path() / "images") == std::set<std::string>{"fill_rows_0.png", "fill_rows_1.png", "grow_0.png"});
    CHECK(Read(dir.Path() / "images" / "grow_0.png").width == 320);
}

TEST_CASE("export arc: bad values exit 2 with one line naming the option") {
    TempDir dir;
    const std::string demo = gpm::test::DemoArcDir();
    const std::string out = dir / "images";
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
        {{"--jobs", "0"}, "--jobs"},
        {{"--size", "10x10"}, "--size"},
        {{"--tasks", "nosuch"}, "--tasks: no task \"nosuch\""},
        {{"--sheet", dir / "sheet.txt"}, "--sheet"},
        {{"--run", "nosuch", "--store", dir / "missing.sqlite"}, "missing.sqlite"},
    };
    for (const auto& [extra, expected] : cases) {
        std::vector<std::string> args = {"export", "arc", "--arc-dir", demo, "--out-dir", out, "--quiet"};
        args.insert(args.end(), extra.begin(), extra.end());
        CAPTURE(expected);
        const auto r = RunGpm(args, dir.Path());
        CHECK(r.code == 2);
        CHECK(r.err.find(expected) != std::string::npos);
        CHECK(gpm::test::LineCount(r.err) == 1);
    }
    // The output folder may not be where the tasks are read.
    const auto clobber = RunGpm({"export", "arc", "--arc-dir", demo, "--out-dir", demo, "--quiet"}, dir.Path());
    CHECK(clobber.code == 2);
    CHECK(clobber.err.find("--out-dir") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
}

TEST_CASE("export pcfg: one PNG per cell of a stored run, each equal to gpm snapshot of that scene") {
    TempDir dir;
    const std::string store = dir / "runs.sqlite";
    const auto run = RunGpm({"eval", "pcfg", "--quiet", "--store", store, "--model", "builtin:identity", "--k", "1,2,4",
                             "--w", "0,1", "--runs", "5"},
                            dir.Path());
    REQUIRE_MESSAGE(run.code != 2, run.err);
    const std::string out = dir / "cells";
    const auto r = RunGpm({"export", "pcfg", "--run", "last", "--store", store, "--out-dir", out, "--jobs", "2", "--sheet",
                           dir / "cells.png", "--quiet"},
                          dir.Path());
    REQUIRE_MESSAGE(r.code == 0, r.err);
    // Cells with w < k: (1,0) (2,0) (2,1) (4,0) (4,1).
    CHECK(Files(out) == std::set<std::string>{"pcfg_a0_k01_w00.png", "pcfg_a0_k02_w00.png", "pcfg_a0_k02_w01.png",
                                              "pcfg_a0_k04_w00.png", "pcfg_a0_k04_w01.png"});
    CHECK(r.out.find("5 of 5 images") != std::string::npos);
    // The same cell through a scene file and gpm snapshot, with the store it reads.
    const std::string run_id = r.out.substr(r.out.find("run ") + 4, r.out.find_first_of("\n;:", r.out.find("run ") + 4) -
                                                                        (r.out.find("run ") + 4));
    gpm::AppState scene;
    scene.view = "pcfg-sweep";
    scene.views["pcfg-sweep"] = gpm::PcfgCellSection(run_id, 0, 4, 1);
    gpm::SaveSceneFile(dir / "cell.json", scene);
    const std::string single = dir / "single.png";
    const auto s = RunGpm({"snapshot", "--scene", dir / "cell.json", "--out", single}, dir.Path(), {{"GPM_STORE", store}});
    REQUIRE_MESSAGE(s.code == 0, s.err);
    const auto diff = gpm::testing::CompareImages(Read(fs::path(out) / "pcfg_a0_k04_w01.png"), Read(single));
    CHECK_MESSAGE(gpm::testing::WithinGoldenTolerance(diff), gpm::testing::DescribeDiff(diff));
    // Another cell looks different (the prompt pane lists that cell's tasks).
    CHECK_FALSE(gpm::testing::WithinGoldenTolerance(
        gpm::testing::CompareImages(Read(fs::path(out) / "pcfg_a0_k01_w00.png"), Read(single))));
    CHECK(fs::exists(dir.Path() / "cells.html"));
    // An ARC run is not a PCFG run.
    const auto wrong = RunGpm({"export", "pcfg", "--run", "nosuch", "--store", store, "--out-dir", out, "--quiet"}, dir.Path());
    CHECK(wrong.code == 2);
    CHECK(wrong.err.find("no run \"nosuch\"") != std::string::npos);
}

TEST_CASE("export arc: a worker that dies fails its remaining images; the other worker's go on") {
    TempDir dir;
    gpm::test::WriteGeneratedArcTasks(dir.Path() / "tasks", 40, 3);
    const fs::path out = dir.Path() / "images";
    gpm::test::Child child({"export", "arc", "--arc-dir", dir / "tasks", "--out-dir", out.string(), "--jobs", "2", "--size",
                            "640x400", "--quiet"},
                           {{"GPM_STORE", dir / "store.sqlite"}}, dir.Path(), "export");
    // The workers are the export's children; kill one once images appear.
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (child.Running() && Files(out).size() < 2 && std::chrono::steady_clock::now() < end)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    REQUIRE(child.Running());
    const std::string children = gpm::test::ReadText("/proc/" + std::to_string(child.Pid()) + "/task/" +
                                                     std::to_string(child.Pid()) + "/children");
    const int worker = std::atoi(children.c_str());
    REQUIRE(worker > 0);
    kill(worker, SIGKILL);
    CHECK(child.Wait() == 1);
    int written = -1, total = -1, failed = -1;
    REQUIRE(std::sscanf(child.Stdout().c_str(), "%d of %d images", &written, &total) == 2);
    const size_t at = child.Stdout().find("; ");
    REQUIRE(at != std::string::npos);
    REQUIRE(std::sscanf(child.Stdout().c_str() + at, "; %d failed", &failed) == 1);
    CHECK(failed > 0);
    CHECK(written + failed == total);  // the other worker drew all of its share
    CHECK(static_cast<size_t>(written) == Files(out).size());
    CHECK(child.Stderr().find("its worker ended with signal 9") != std::string::npos);
}

TEST_CASE("export sinusoid: one PNG per stored trial, equal to gpm snapshot of that scene; no model is asked") {
    TempDir dir;
    const std::string store_path = dir / "runs.sqlite";
    // A run whose server is gone: its trials were answered (here by builtin:ngram) and
    // stored, so drawing them must not ask any model.
    std::string run_id;
    {
        gpm::ExperimentStore store(store_path);
        gpm::SinusoidRunSpec spec;
        spec.model.name = "openai:gone";
        spec.model.base_url = "http://127.0.0.1:9";
        spec.model.server = "vllm";
        spec.families = {gpm::SinusoidFamily::Sin, gpm::SinusoidFamily::Decay};
        spec.periods = {3};
        spec.settings.trials = 3;
        spec.settings.seed = 2;
        const gpm::SinusoidRun run = gpm::CreateSinusoidRun(store, spec);
        run_id = run.run.id;
        auto answerer = gpm::CreateBuiltinModel("builtin:ngram");
        for (size_t n = 0; n < static_cast<size_t>(run.Total()); ++n) {
            if (n == 4) continue;  // decay 3, trial 1: not stored
            gpm::ResultRecord r = gpm::RunSinusoidItem(run, n, *answerer);
            r.run_id = run_id;
            REQUIRE(store.InsertResult(r));
        }
        store.SetRunStatus(run_id, gpm::kRunCancelled);
    }
    const std::string out = dir / "trials";
    const auto r = RunGpm({"export", "sinusoid", "--run", run_id, "--store", store_path, "--out-dir", out, "--jobs", "2",
                           "--sheet", dir / "trials.png", "--quiet"},
                          dir.Path());
    REQUIRE_MESSAGE(r.code == 0, r.err);
    CHECK(Files(out) == std::set<std::string>{"sinusoid_sin_p3_t00.png", "sinusoid_sin_p3_t01.png", "sinusoid_sin_p3_t02.png",
                                              "sinusoid_decay_p3_t00.png", "sinusoid_decay_p3_t02.png"});
    CHECK(r.out.find("5 of 5 images") != std::string::npos);
    CHECK(fs::exists(dir.Path() / "trials.html"));

    // The same trial through a scene file and gpm snapshot, with the store it reads.
    gpm::ExperimentStore store(store_path, gpm::ExperimentStore::ReadOnly{});
    const gpm::SinusoidRun run = gpm::ReopenSinusoidRun(*store.FindRun(run_id));
    gpm::AppState scene;
    scene.view = "sinusoid";
    scene.views["sinusoid"] = gpm::SinusoidTrialSection(run, 1, 2);
    gpm::SaveSceneFile(dir / "trial.json", scene);
    const std::string single = dir / "single.png";
    const auto s = RunGpm({"snapshot", "--scene", dir / "trial.json", "--out", single}, dir.Path(), {{"GPM_STORE", store_path}});
    REQUIRE_MESSAGE(s.code == 0, s.err);
    const auto diff = gpm::testing::CompareImages(Read(fs::path(out) / "sinusoid_decay_p3_t02.png"), Read(single));
    CHECK_MESSAGE(gpm::testing::WithinGoldenTolerance(diff), gpm::testing::DescribeDiff(diff));
    // Another trial of the same setting is drawn selected: a different image.
    CHECK_FALSE(gpm::testing::WithinGoldenTolerance(
        gpm::testing::CompareImages(Read(fs::path(out) / "sinusoid_decay_p3_t00.png"), Read(single))));
    // A PCFG run is not a sinusoid run.
    const auto wrong = RunGpm({"export", "sinusoid", "--run", "nosuch", "--store", store_path, "--out-dir", out, "--quiet"},
                              dir.Path());
    CHECK(wrong.code == 2);
    CHECK(wrong.err.find("no run \"nosuch\"") != std::string::npos);
}
