// The sequence-completion views driven offscreen (clicks, keys, the wheel), their
// scene state, and the `gpm eval sinusoid | loops | sweeping` commands in process.
#include <doctest/doctest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/cli/command_eval_complete.h"
#include "app/cli/registry.h"
#include "app/ui/keys.h"
#include "app/scene.h"
#include "app/store/experiment_store.h"
#include "app/sweep/sinusoid_run.h"
#include "tasks/model/builtin_models.h"
#include "app/views/complete_loops.h"
#include "app/views/complete_sinusoid.h"
#include "app/views/complete_sinusoid_sweep.h"
#include "app/views/complete_sweeping.h"
#include "tasks/core/error.h"
#include "tests/ui/ui_driver.h"

using gpm::testing::UiDriver;

namespace {

template <typename V>
V* Find(UiDriver& ui, const std::string& name) {
    for (const auto& view : ui.wb->Views())
        if (view->Name() == name) return dynamic_cast<V*>(view.get());
    return nullptr;
}

gpm::AppState ViewState(const std::string& view, nlohmann::json state = nlohmann::json::object()) {
    gpm::AppState s;
    s.view = view;
    if (!state.empty()) s.views[view] = state;
    return s;
}

std::string LoadError(const std::string& view, const nlohmann::json& state) {
    try {
        gpm::Workbench wb(ViewState(view, state), gpm::RegisteredViews(gpm::LoadArcSource(gpm::testing::DemoDir(), "", "all")));
    } catch (const gpm::InputError& e) {
        return e.what();
    }
    return "";
}

struct CliResult {
    int code = -1;
    std::string out, err;
};

// Parses and runs like cli.cpp does with the registry, capturing stdout and stderr.
CliResult RunCli(std::vector<std::string> args) {
    CLI::App app{"gpm"};
    gpm::CliRegistry cli{app, app.add_subcommand("eval", "sweeps")};
    gpm::AddEvalCompleteCommands(cli);
    args.insert(args.begin(), "gpm");
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    CliResult r;
    const auto dir = std::filesystem::path(GPM_BINARY_DIR) / "test-scratch" / "complete_cli";
    std::filesystem::create_directories(dir);
    const std::string out_path = (dir / "out.txt").string(), err_path = (dir / "err.txt").string();
    std::fflush(stdout);
    std::fflush(stderr);
    const int saved_out = dup(1), saved_err = dup(2);
    FILE* out = std::fopen(out_path.c_str(), "w");
    FILE* err = std::fopen(err_path.c_str(), "w");
    dup2(fileno(out), 1);
    dup2(fileno(err), 2);
    try {
        app.parse(static_cast<int>(argv.size()), argv.data());
        r.code = cli.Run();
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "gpm: %s\n", e.what());
        r.code = 2;
    }
    std::fflush(stdout);
    std::fflush(stderr);
    dup2(saved_out, 1);
    dup2(saved_err, 2);
    close(saved_out);
    close(saved_err);
    std::fclose(out);
    std::fclose(err);
    auto slurp = [](const std::string& path) {
        std::ifstream in(path);
        std::stringstream s;
        s << in.rdbuf();
        return s.str();
    };
    r.out = slurp(out_path);
    r.err = slurp(err_path);
    return r;
}

int Lines(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

}  // namespace

TEST_CASE("the completion views are registered under their names") {
    for (const char* name : {"sinusoid", "sinusoid-sweep", "loops", "sweeping"}) {
        CAPTURE(name);
        CHECK(std::find(gpm::ViewNames().begin(), gpm::ViewNames().end(), name) != gpm::ViewNames().end());
    }
}

TEST_CASE("sinusoid view: a scene's stored trials come from the store, with the run's settings, and no model is asked") {
    // The ui tests' store ($GPM_STORE): a run whose server does not exist, answered here.
    std::string run_id;
    std::vector<gpm::ResultRecord> stored;
    {
        gpm::ExperimentStore store(gpm::ResolveStorePath(""));
        gpm::SinusoidRunSpec spec;
        spec.model.name = "openai:nowhere";
        spec.model.base_url = "http://127.0.0.1:9";
        spec.model.server = "vllm";
        spec.families = {gpm::SinusoidFamily::XSin};
        spec.periods = {4};
        spec.shape.step = 0.04;
        spec.settings.trials = 4;
        spec.settings.format.step_separator = ";";
        const gpm::SinusoidRun run = gpm::CreateSinusoidRun(store, spec);
        run_id = run.run.id;
        auto answerer = gpm::CreateBuiltinModel("builtin:ngram");
        for (size_t n = 0; n < 4; ++n) {
            gpm::ResultRecord r = gpm::RunSinusoidItem(run, n, *answerer);
            r.run_id = run_id;
            REQUIRE(store.InsertResult(r));
            stored.push_back(r);
        }
    }
    {
        UiDriver ui(ViewState("sinusoid", {{"family", "xsin"}, {"context_periods", 4}, {"stored", {{"run", run_id}, {"trial", 2}}}}));
        auto* view = Find<gpm::SinusoidView>(ui, "sinusoid");
        REQUIRE(view);
        CHECK(view->Params().step == 0.04);
        CHECK(view->Prompt().find(';') != std::string::npos);
        REQUIRE(view->Trials().size() == 4);
        for (size_t i = 0; i < 4; ++i) {
            CHECK(view->Trials()[i].completion.text == stored[i].completion);
            CHECK(view->Trials()[i].dtw == *stored[i].score);
        }
        CHECK(ui.wb->StateForSaving().views.at("sinusoid").at("stored") == nlohmann::json{{"run", run_id}, {"trial", 2}});
    }
    // A run of builtin:sinefit whose stored trials builtin:ngram answered: Run asks
    // sinefit again, and the saved scene no longer names the run.
    {
        gpm::ExperimentStore store(gpm::ResolveStorePath(""));
        gpm::SinusoidRunSpec spec;
        spec.model.name = "builtin:sinefit";
        spec.families = {gpm::SinusoidFamily::XSin};
        spec.periods = {4};
        spec.settings.trials = 2;
        const gpm::SinusoidRun run = gpm::CreateSinusoidRun(store, spec);
        run_id = run.run.id;
        auto answerer = gpm::CreateBuiltinModel("builtin:ngram");
        for (size_t n = 0; n < 2; ++n) {
            gpm::ResultRecord r = gpm::RunSinusoidItem(run, n, *answerer);
            r.run_id = run_id;
            REQUIRE(store.InsertResult(r));
        }
    }
    {
        UiDriver ui(ViewState("sinusoid", {{"family", "xsin"}, {"context_periods", 4}, {"stored", {{"run", run_id}}}}));
        auto* view = Find<gpm::SinusoidView>(ui, "sinusoid");
        REQUIRE(view->Trials().size() == 2);
        CHECK(ui.wb->StateForSaving().views.at("sinusoid").contains("stored"));
        ui.Click("sinusoid/run");
        REQUIRE(view->Trials().size() == 2);
        CHECK_FALSE(ui.wb->StateForSaving().views.at("sinusoid").contains("stored"));
    }
    // A setting the run does not have is said, and nothing is shown.
    UiDriver other(ViewState("sinusoid", {{"family", "sin"}, {"context_periods", 4}, {"stored", {{"run", run_id}}}}));
    CHECK(Find<gpm::SinusoidView>(other, "sinusoid")->Trials().empty());
}

TEST_CASE("sinusoid view: Run gives 11 scored trials, the wheel zooms the plot, F5 runs again") {
    UiDriver ui(ViewState("sinusoid"));
    auto* view = Find<gpm::SinusoidView>(ui, "sinusoid");
    REQUIRE(view);
    CHECK(view->Prompt().rfind("50, 65, 79,", 0) == 0);
    CHECK(view->Trials().empty());
    ui.Click("sinusoid/run");
    REQUIRE(view->Trials().size() == 11);
    for (const auto& t : view->Trials()) {
        CHECK(std::isfinite(t.dtw));
        CHECK(t.decoded.InvalidFraction() == 0.0);
    }
    CHECK(view->Plot().auto_fit);
    ui.IO().MousePos = ui.Where("sinusoid/plot");
    ui.Frame();
    ui.IO().MouseWheel = 1.0f;
    ui.Frame();
    ui.IO().MouseWheel = 0.0f;
    ui.Frame();
    CHECK_FALSE(view->Plot().auto_fit);
    // A double-click fits the data again; a drag pans.
    for (int click = 0; click < 2; ++click) {
        ui.IO().MouseDown[0] = true;
        ui.Frame();
        ui.IO().MouseDown[0] = false;
        ui.Frame();
    }
    CHECK(view->Plot().auto_fit);
    const double x_min = view->Plot().x_min;
    const ImVec2 start = ui.Where("sinusoid/plot");
    ui.IO().MouseDown[0] = true;
    ui.Frame();
    ui.IO().MousePos = ImVec2(start.x - 60, start.y);
    ui.Frame();
    ui.IO().MouseDown[0] = false;
    ui.Frame();
    CHECK_FALSE(view->Plot().auto_fit);
    CHECK(view->Plot().x_min > x_min);  // dragged left: later x comes into view
    ui.Key(gpm::keys::kF5);
    CHECK(view->Trials().size() == 11);

    // Choosing another family in the navigator changes the function and clears trials.
    ui.Click("sinusoid/family/xsin");
    CHECK(view->Params().family == gpm::SinusoidFamily::XSin);
    CHECK(view->Trials().empty());
}

TEST_CASE("loops view draws the third loop; sweeping view says SYNTHETIC") {
    {
        UiDriver ui(ViewState("loops"));
        auto* view = Find<gpm::LoopsView>(ui, "loops");
        REQUIRE(view);
        ui.Click("loops/style/wide");
        ui.Click("loops/run");
        REQUIRE(view->Trials().size() == 3);
        CHECK(view->Trials()[0].mae < 1.0);
    }
    {
        UiDriver ui(ViewState("sweeping"));
        auto* view = Find<gpm::SweepingView>(ui, "sweeping");
        REQUIRE(view);
        CHECK(view->Synthetic());
        CHECK(view->Title().find("synthetic") != std::string::npos);
        ui.Click("sweeping/demo/4");
        ui.Click("sweeping/run");
        CHECK(view->Trials().size() == 3);
    }
}

TEST_CASE("sinusoid sweep runs every cell on the worker with progress") {
    UiDriver ui(ViewState("sinusoid-sweep", {{"periods", {2, 4}}, {"models", {"builtin:sinefit"}}, {"trials", 3}}));
    auto* view = Find<gpm::SinusoidSweepView>(ui, "sinusoid-sweep");
    REQUIRE(view);
    ui.Click("sweep/run");
    ui.FramesWhile([&] { return view->Running(); });
    REQUIRE(view->Cells().size() == 2);
    CHECK(view->Cells()[0].trials.size() == 3);
    CHECK(view->Cells()[1].trials.size() == 3);
}

TEST_CASE("scene state: round trip, and bad values name the field") {
    const nlohmann::json state = {{"family", "decay"}, {"context_periods", 5}, {"model", "builtin:sinefit"},
                                  {"trials", 4},       {"temperature", 0.5},  {"fill", "nan"},
                                  {"format", {{"step_separator", ";"}, {"spaced_digits", true}}}};
    gpm::Workbench wb(ViewState("sinusoid", state), gpm::RegisteredViews(gpm::LoadArcSource(gpm::testing::DemoDir(), "", "all")));
    const gpm::AppState saved = wb.StateForSaving();
    const nlohmann::json& s = saved.views.at("sinusoid");
    CHECK(s["family"] == "decay");
    CHECK(s["context_periods"] == 5);
    CHECK(s["trials"] == 4);
    CHECK(s["fill"] == "nan");
    CHECK(s["format"]["step_separator"] == ";");
    const gpm::AppState back = gpm::SceneFromJson(gpm::SceneToJson(saved), "mem");
    CHECK(back.views.at("sinusoid") == s);
    CHECK(back.views.at("loops") == saved.views.at("loops"));

    CHECK(LoadError("sinusoid", {{"family", "cos"}}).find("scene: sinusoid.family: expected sin, xsin or decay") == 0);
    CHECK(LoadError("sinusoid", {{"b", -1}}).find("scene: sinusoid.b") == 0);
    CHECK(LoadError("sinusoid", {{"step", 2.0}}).find("scene: sinusoid.step") == 0);
    CHECK(LoadError("sinusoid", {{"trials", 0}}).find("scene: sinusoid.trials") == 0);
    CHECK(LoadError("sinusoid", {{"fill", "zero"}}).find("scene: sinusoid.fill") == 0);
    CHECK(LoadError("sinusoid", {{"format", {{"step_separator", "7"}}}}).find("scene: sinusoid.format.step_separator") == 0);
    CHECK(LoadError("sinusoid", {{"tirals", 3}}).find("tirals") != std::string::npos);
    // A stored run's trials (gpm export sinusoid): the run is named, the trial in range.
    CHECK(LoadError("sinusoid", {{"stored", {{"run", ""}}}}).find("sinusoid.stored.run") != std::string::npos);
    CHECK(LoadError("sinusoid", {{"stored", {{"run", "r"}, {"trial", -1}}}}).find("sinusoid.stored.trial") != std::string::npos);
    CHECK(LoadError("sinusoid", {{"stored", {{"run", "r"}, {"tiral", 1}}}}).find("tiral") != std::string::npos);
    CHECK(LoadError("loops", {{"style", "huge"}}).find("scene: loops.style") == 0);
    CHECK(LoadError("loops", {{"format", {{"spaced_digits", true}}}}).find("scene: loops.format.dim_separator") == 0);
    CHECK(LoadError("sweeping", {{"demo", 40}}).find("scene: sweeping.demo") == 0);
    CHECK(LoadError("sweeping", {{"csv", "/nonexistent/demo.csv"}}).find("scene: sweeping.csv") == 0);
    CHECK(LoadError("sinusoid-sweep", {{"periods", {3, -1}}}).find("scene: sinusoid-sweep.periods[1]") == 0);
    CHECK(LoadError("sinusoid-sweep", {{"model", "builtin:sinefit"}}).find("\"models\"") != std::string::npos);
}

TEST_CASE("gpm eval sinusoid prints DTW per model and setting") {
    const CliResult r = RunCli({"eval", "sinusoid", "--family", "sin,xsin", "--periods", "3,5", "--trials", "3",
                                "--model", "builtin:sinefit", "--seed", "4"});
    CHECK(r.code == 0);
    CAPTURE(r.out);
    CHECK(r.out.find("DTW mean") != std::string::npos);
    CHECK(r.out.find("builtin:sinefit    sin    3") != std::string::npos);
    CHECK(r.out.find("builtin:sinefit    xsin   5") != std::string::npos);
    CHECK(r.out.find("3/3") != std::string::npos);
    CHECK(r.out.find("not a language model") != std::string::npos);
}

TEST_CASE("gpm eval loops and sweeping; sweeping says SYNTHETIC") {
    const CliResult loops = RunCli({"eval", "loops", "--style", "narrow,wide", "--trials", "2"});
    CHECK(loops.code == 0);
    CHECK(loops.out.find("narrow") != std::string::npos);
    CHECK(loops.out.find("wide") != std::string::npos);
    const CliResult sweep = RunCli({"eval", "sweeping", "--demos", "3", "--trials", "1", "--seed", "2"});
    CHECK(sweep.code == 0);
    CHECK(sweep.out.find("SYNTHETIC") != std::string::npos);
    CHECK(sweep.out.find("synthetic") != std::string::npos);
}

TEST_CASE("gpm eval loops and sweeping: piped, the progress line ends with the final count; --quiet prints none") {
    // Before: no progress line at all when piped (loops had none anywhere).
    const CliResult loops = RunCli({"eval", "loops", "--style", "narrow,wide", "--trials", "2"});
    REQUIRE(loops.code == 0);
    CAPTURE(loops.err);
    CHECK(loops.err.find("builtin:sinefit: trial 4 of 4, ") != std::string::npos);
    CHECK(loops.out.find("trial 4 of 4") == std::string::npos);  // the table stays on stdout, clean
    const CliResult sweep = RunCli({"eval", "sweeping", "--demos", "3", "--trials", "1", "--seed", "2"});
    REQUIRE(sweep.code == 0);
    CAPTURE(sweep.err);
    CHECK(sweep.err.find("builtin:sinefit: trial 3 of 3, ") != std::string::npos);
    for (const char* command : {"loops", "sweeping"}) {
        const CliResult quiet = RunCli({"eval", command, "--trials", "1", "--quiet"});
        CHECK(quiet.code == 0);
        CHECK(quiet.err.empty());
    }
}

TEST_CASE("gpm eval completion commands refuse bad values with one line and exit 2") {
    for (const std::vector<std::string>& args :
         std::vector<std::vector<std::string>>{{"eval", "sinusoid", "--family", "cos"},
                                               {"eval", "sinusoid", "--periods", "3,x"},
                                               {"eval", "sinusoid", "--periods", "-3"},
                                               {"eval", "sinusoid", "--trials", "0"},
                                               {"eval", "sinusoid", "--model", "builtin:oracle"},
                                               {"eval", "sinusoid", "--separator", "5"},
                                               {"eval", "sinusoid", "--b", "0"},
                                               {"eval", "sinusoid", "--step", "1"},
                                               {"eval", "loops", "--style", "huge"},
                                               {"eval", "sweeping", "--csv", "/nonexistent.csv"},
                                               {"eval", "sweeping", "--fill", "zero"}}) {
        std::string joined;
        for (const auto& a : args) joined += a + " ";
        CAPTURE(joined);
        const CliResult r = RunCli(args);
        CHECK(r.code == 2);
        CHECK(Lines(r.err) == 1);
        CHECK(r.out.empty());
    }
}
