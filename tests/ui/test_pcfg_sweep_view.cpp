// The PCFG sweep view driven offscreen: Run sweep stores a run task by task on a
// worker, Cancel and Resume, the run found again after a restart, two runs side by
// side, a cell's tasks in the prompt pane and "Open in PCFG view", scene runs that
// are kept nowhere, and bad grid values refused in the inspector and in scenes.
#include <doctest/doctest.h>

#include <cstdlib>
#include <string>

#include "app/ui/keys.h"
#include "app/scene.h"
#include "app/models/model_factory.h"
#include "app/sweep/pcfg_sweep.h"
#include "app/views/pcfg_sweep_view.h"
#include "app/views/pcfg_view.h"
#include "tasks/core/error.h"
#include "tests/ui/ui_driver.h"

using gpm::testing::FreshStore;
using gpm::testing::UiDriver;

namespace {

template <typename T>
T* FindView(UiDriver& ui, const std::string& name) {
    for (const auto& view : ui.wb->Views())
        if (view->Name() == name) return dynamic_cast<T*>(view.get());
    return nullptr;
}

gpm::PcfgSweepView* FindSweep(UiDriver& ui) { return FindView<gpm::PcfgSweepView>(ui, "pcfg-sweep"); }

// A 3 x 2 grid (5 cells) with 4 tasks a cell: 20 tasks.
nlohmann::json SmallGrid() { return {{"k", {1, 2, 4}}, {"w", {0, 1}}, {"tasks_per_cell", 4}}; }

gpm::AppState SweepState(nlohmann::json state, const std::string& model = "builtin:induction") {
    gpm::AppState s;
    s.view = "pcfg-sweep";
    s.model.name = model;
    s.views["pcfg-sweep"] = std::move(state);
    return s;
}

void WaitForSweep(UiDriver& ui, gpm::PcfgSweepView& view) {
    ui.FramesWhile([&] { return view.Running(); });
    REQUIRE_FALSE(view.Running());
}

}  // namespace

TEST_CASE("pcfg sweep: Run sweep stores every task, and a restart finds the run again") {
    const std::string store_path = FreshStore("ui-pcfg-sweep");
    std::string id;
    double average = 0;
    {
        UiDriver ui(SweepState(SmallGrid()));
        gpm::PcfgSweepView* view = FindSweep(ui);
        REQUIRE(view);
        CHECK(view->Runs().empty());
        ui.Click("pcfg-sweep/run");
        WaitForSweep(ui, *view);
        REQUIRE(view->Runs().size() == 1);
        const gpm::PcfgSweepView::Shown& run = view->Runs()[0];
        CHECK(run.status == gpm::kRunFinished);
        CHECK(run.results.size() == 20);
        CHECK(run.run->spec.model.name == "builtin:induction");
        REQUIRE(run.summaries.size() == 1);
        CHECK(run.summaries[0].Tasks() == 20);
        average = run.summaries[0].MeanAccuracy();
        CHECK(average > 50.0);  // induction learns most of these small programs
        id = run.run->run.id;
        CHECK(view->Primary() == 0);
        CHECK(ui.wb->Status().find("PCFG run " + id) != std::string::npos);
        ui.Frame();
        CHECK(gpm::widgets::FindRecordedItem("pcfg-sweep/heatmap/A"));
        CHECK(gpm::widgets::FindRecordedItem("pcfg-sweep/table/A"));
        gpm::ExperimentStore store(store_path);
        CHECK(store.Results(id).size() == 20);
        CHECK(ui.wb->Log().Size() == 20);  // every request reached the request log
    }
    // A new window over the same store: the run is listed with the same numbers.
    UiDriver ui(SweepState(SmallGrid()));
    gpm::PcfgSweepView* view = FindSweep(ui);
    REQUIRE(view);
    REQUIRE(view->Runs().size() == 1);
    CHECK(view->Runs()[0].run->run.id == id);
    CHECK(view->Runs()[0].status == gpm::kRunFinished);
    CHECK(view->Runs()[0].summaries[0].MeanAccuracy() == doctest::Approx(average));
}

TEST_CASE("pcfg sweep: Esc cancels part way, and Resume finishes the run without repeating a task") {
    FreshStore("ui-pcfg-sweep-cancel");
    setenv("GPM_TEST_MODEL_DELAY_MS", "15", 1);
    UiDriver ui(SweepState(SmallGrid(), "builtin:identity"));
    gpm::PcfgSweepView* view = FindSweep(ui);
    REQUIRE(view);
    ui.Click("pcfg-sweep/run");
    REQUIRE(view->Running());
    ui.Frame();
    CHECK(gpm::widgets::FindRecordedItem("pcfg-sweep/progress"));
    ui.Key(gpm::keys::kEscape);
    WaitForSweep(ui, *view);
    unsetenv("GPM_TEST_MODEL_DELAY_MS");
    REQUIRE(view->Runs().size() == 1);
    const size_t part = view->Runs()[0].results.size();
    CHECK(view->Runs()[0].status == gpm::kRunCancelled);
    CHECK(part < 20);

    view->ResumeRun(*ui.wb, 0);
    WaitForSweep(ui, *view);
    REQUIRE(view->Runs().size() == 1);
    const gpm::PcfgSweepView::Shown& run = view->Runs()[0];
    CHECK(run.status == gpm::kRunFinished);
    CHECK(run.results.size() == 20);
    std::set<std::string> keys;
    for (const auto& r : run.results) keys.insert(r.item_key);
    CHECK(keys.size() == 20);
}

TEST_CASE("pcfg sweep: two runs side by side, the prompt pane lists a cell's tasks and opens one") {
    FreshStore("ui-pcfg-sweep-compare");
    UiDriver ui(SweepState(SmallGrid(), "builtin:identity"));
    gpm::PcfgSweepView* view = FindSweep(ui);
    REQUIRE(view);
    ui.Click("pcfg-sweep/run");
    WaitForSweep(ui, *view);
    ui.wb->State().model.name = "builtin:induction";
    ui.Click("pcfg-sweep/run");
    WaitForSweep(ui, *view);
    REQUIRE(view->Runs().size() == 2);
    CHECK(view->Runs()[0].run->spec.model.name == "builtin:induction");
    CHECK(view->Compared() == -1);
    // Ctrl+click in the navigator compares the identity run with the induction one.
    ui.IO().KeyCtrl = true;
    ui.Click("pcfg-sweep/run/1");
    ui.IO().KeyCtrl = false;
    CHECK(view->Primary() == 0);
    CHECK(view->Compared() == 1);
    ui.Frame();
    CHECK(gpm::widgets::FindRecordedItem("pcfg-sweep/heatmap/B"));
    CHECK(gpm::widgets::FindRecordedItem("pcfg-sweep/difference"));

    // A scene's cell: its tasks in the prompt pane, the first one opened in the PCFG view.
    nlohmann::json state = SmallGrid();
    state["selected"] = view->Runs()[0].run->run.id;
    state["cell"] = {{"k", 4}, {"w", 1}, {"task", 0}};
    REQUIRE(ui.wb->ApplyScene(SweepState(state)) == "");
    view = FindSweep(ui);
    ui.Frame();
    ui.Frame();
    CHECK(gpm::widgets::FindRecordedItem("pcfg-sweep/cell_tasks"));
    ui.Click("pcfg-sweep/open_task");
    CHECK(ui.wb->State().view == "pcfg");
    auto* pcfg = FindView<gpm::PcfgView>(ui, "pcfg");
    REQUIRE(pcfg);
    CHECK(pcfg->Params().k == 4);
    CHECK(pcfg->Params().w == 1);
    CHECK(pcfg->Params().seed == 0);
    CHECK(pcfg->Task().k == 4);
}

TEST_CASE("pcfg sweep: a scene's runs are run in place and kept nowhere") {
    const std::string store_path = FreshStore("ui-pcfg-sweep-scene");
    nlohmann::json state = SmallGrid();
    state["runs"] = {{{"model", "builtin:identity"}}, {{"model", "builtin:induction"}, {"alphabet", "random"}, {"alphabets", 2}}};
    state["compare"] = true;
    UiDriver ui(SweepState(state));
    ui.wb->ActiveView()->OnSceneOpened(*ui.wb);
    gpm::PcfgSweepView* view = FindSweep(ui);
    REQUIRE(view);
    REQUIRE(view->Runs().size() == 2);
    CHECK_FALSE(view->Runs()[0].stored);
    CHECK(view->Runs()[0].results.size() == 20);
    CHECK(view->Runs()[1].summaries.size() == 2);  // one per random alphabet
    CHECK(view->Runs()[1].run->spec.alphabets == std::vector<std::string>{"random:0", "random:1"});
    CHECK(view->Compared() == 1);
    gpm::ExperimentStore store(store_path);
    CHECK(gpm::ListPcfgRuns(store).empty());
    // Saved and read back, the scene says the same.
    const nlohmann::json saved = view->SaveState();
    CHECK(saved["runs"].size() == 2);
    CHECK(saved["compare"] == true);
}

TEST_CASE("pcfg sweep: a bad k list is refused in place and the last grid stays") {
    FreshStore("ui-pcfg-sweep-bad");
    UiDriver ui(SweepState(SmallGrid()));
    gpm::PcfgSweepView* view = FindSweep(ui);
    REQUIRE(view);
    ui.Type("pcfg-sweep/ks", ",x");
    CHECK(view->Params().ks == std::vector<int>{1, 2, 4});
    view->StartRun(*ui.wb);
    CHECK(ui.wb->Error().find("k values: expected whole numbers") != std::string::npos);
    CHECK_FALSE(view->Running());
    CHECK(view->Runs().empty());
}

TEST_CASE("pcfg sweep: bad scene fields name the field and change nothing") {
    FreshStore("ui-pcfg-sweep-scene-bad");
    UiDriver ui(SweepState(SmallGrid()));
    gpm::PcfgSweepView* view = FindSweep(ui);
    REQUIRE(view);
    const std::vector<int> ks = view->Params().ks;
    struct Bad {
        nlohmann::json state;
        std::string names;
    };
    for (const Bad& bad : {Bad{{{"k", {1, 1}}}, "scene: pcfg-sweep.k[1]: 1 is given twice"},
                           Bad{{{"k", "1,2"}}, "scene: pcfg-sweep.k: expected an array of whole numbers"},
                           Bad{{{"k", {1}}, {"w", {3}}}, "scene: pcfg-sweep.w: expected at least one w below a k"},
                           Bad{{{"tasks_per_cell", 0}}, "scene: pcfg-sweep.tasks_per_cell"},
                           Bad{{{"alphabet", "emoji"}}, "scene: pcfg-sweep.alphabet: expected digits"},
                           Bad{{{"runs", {{{"model", "openai:gpt-4o"}}}}}, "pcfg-sweep.runs[0].model: expected a built-in model"},
                           Bad{{{"runs", {{{"model", "builtin:identity"}, {"colour", 1}}}}}, "colour"},
                           Bad{{{"cell", {{"k", 2}, {"w", 2}}}}, "scene: pcfg-sweep.cell.w: expected w below k (2)"}}) {
        CAPTURE(bad.state.dump());
        const std::string error = ui.wb->ApplyScene(SweepState(bad.state));
        REQUIRE_FALSE(error.empty());
        CHECK(error.find(bad.names) != std::string::npos);
        CHECK(FindSweep(ui) == view);
        CHECK(view->Params().ks == ks);
    }
}

TEST_CASE("pcfg sweep: closing the window during a run stops it and leaves it resumable") {
    const std::string store_path = FreshStore("ui-pcfg-sweep-close");
    setenv("GPM_TEST_MODEL_DELAY_MS", "15", 1);
    {
        UiDriver ui(SweepState(SmallGrid(), "builtin:identity"));
        gpm::PcfgSweepView* view = FindSweep(ui);
        REQUIRE(view);
        ui.Click("pcfg-sweep/run");
        REQUIRE(view->Running());
    }  // the workbench goes while the worker still asks the model
    unsetenv("GPM_TEST_MODEL_DELAY_MS");
    gpm::ExperimentStore store(store_path);
    const std::vector<gpm::RunListing> runs = gpm::ListPcfgRuns(store);
    REQUIRE(runs.size() == 1);
    CHECK(runs[0].run.status == gpm::kRunCancelled);
    CHECK(runs[0].stats.done < 20);
}

TEST_CASE("pcfg sweep: a server model without a URL is refused before a run is stored") {
    const std::string store_path = FreshStore("ui-pcfg-sweep-no-url");
    UiDriver ui(SweepState(SmallGrid(), "openai:some-model"));
    gpm::PcfgSweepView* view = FindSweep(ui);
    REQUIRE(view);
    ui.Click("pcfg-sweep/run");
    CHECK_FALSE(view->Running());
    INFO(ui.wb->Error());
    CHECK(ui.wb->Error().find("cannot run: ") == 0);
    gpm::ExperimentStore store(store_path);
    CHECK(gpm::ListPcfgRuns(store).empty());
}

TEST_CASE("pcfg sweep: a resume whose model cannot be made keeps the run listed and shown") {
    const std::string store_path = FreshStore("ui-pcfg-sweep-resume-fail");
    {
        gpm::ExperimentStore store(store_path);
        gpm::PcfgRunSpec spec;
        spec.model.name = "openai:gone";  // no base URL: the model cannot be made
        spec.grid.ks = {1, 2};
        spec.grid.ws = {0};
        spec.grid.tasks_per_cell = 2;
        gpm::CreatePcfgRun(store, spec);
    }
    UiDriver ui(SweepState(SmallGrid()));
    gpm::PcfgSweepView* view = FindSweep(ui);
    REQUIRE(view);
    REQUIRE(view->Runs().size() == 1);
    CHECK(view->Runs()[0].status == gpm::kRunCancelled);  // marked running by a process that is gone
    view->ResumeRun(*ui.wb, 0);
    CHECK_FALSE(view->Running());
    CHECK_FALSE(ui.wb->Error().empty());
    REQUIRE(view->Runs().size() == 1);
    CHECK(view->Primary() == 0);
    ui.Frame();
    CHECK(gpm::widgets::FindRecordedItem("pcfg-sweep/heatmap/A"));
}

TEST_CASE("pcfg sweep: deleting a run removes it from the store and the list; the selection follows") {
    const std::string store_path = FreshStore("ui-pcfg-sweep-delete");
    UiDriver ui(SweepState(SmallGrid(), "builtin:identity"));
    gpm::PcfgSweepView* view = FindSweep(ui);
    REQUIRE(view);
    ui.Click("pcfg-sweep/run");
    WaitForSweep(ui, *view);
    ui.Click("pcfg-sweep/run");
    WaitForSweep(ui, *view);
    REQUIRE(view->Runs().size() == 2);
    const std::string kept = view->Runs()[1].run->run.id, gone = view->Runs()[0].run->run.id;
    view->DeleteRun(*ui.wb, 0);  // the one shown
    REQUIRE(view->Runs().size() == 1);
    CHECK(view->Runs()[0].run->run.id == kept);
    CHECK(view->Primary() == 0);
    ui.Frame();
    gpm::ExperimentStore store(store_path);
    CHECK_FALSE(store.FindRun(gone).has_value());
    CHECK(store.Results(gone).empty());
    CHECK(gpm::ListPcfgRuns(store).size() == 1);
}

TEST_CASE("pcfg sweep: right-click > Delete run... asks first; Delete removes the run") {
    const std::string store_path = FreshStore("ui-pcfg-sweep-delete-menu");
    UiDriver ui(SweepState(SmallGrid(), "builtin:identity"));
    gpm::PcfgSweepView* view = FindSweep(ui);
    REQUIRE(view);
    ui.Click("pcfg-sweep/run");
    WaitForSweep(ui, *view);
    REQUIRE(view->Runs().size() == 1);
    ui.RightClick("pcfg-sweep/run/0");
    ui.Click("pcfg-sweep/delete");
    ui.Frame();
    CHECK(view->Runs().size() == 1);  // not before the answer
    ui.Click("pcfg-sweep/delete/confirm");
    CHECK(view->Runs().empty());
    gpm::ExperimentStore store(store_path);
    CHECK(gpm::ListPcfgRuns(store).empty());
}

TEST_CASE("pcfg sweep: a CLI run with 70 w values shows no table (ImGui holds 64 columns), and Use its settings refuses it") {
    const std::string store_path = FreshStore("ui-pcfg-sweep-wide");
    std::string id;
    {
        // As `gpm eval pcfg --k 71 --w 0..69` stores it: more w values than a table holds.
        gpm::ExperimentStore store(store_path);
        gpm::PcfgRunSpec spec;
        spec.model.name = "builtin:identity";
        spec.grid.ks = {71};
        for (int w = 0; w < 70; ++w) spec.grid.ws.push_back(w);
        spec.grid.tasks_per_cell = 1;
        gpm::PcfgRun run = gpm::CreatePcfgRun(store, spec);
        std::string error;
        auto model = gpm::CreateModel(spec.model, &error);
        REQUIRE(model);
        REQUIRE(gpm::RunPcfgRun(run, *model, &store, gpm::SweepControl{}) == gpm::kRunFinished);
        id = run.run.id;
    }
    UiDriver ui(SweepState(SmallGrid(), "builtin:identity"));
    gpm::PcfgSweepView* view = FindSweep(ui);
    REQUIRE(view);
    REQUIRE(view->Runs().size() == 1);
    CHECK(view->Runs()[0].run->run.id == id);
    ui.Click("pcfg-sweep/run/0");
    ui.Frame();
    CHECK(view->Primary() == 0);
    CHECK(gpm::widgets::FindRecordedItem("pcfg-sweep/heatmap/A"));
    CHECK_FALSE(gpm::widgets::FindRecordedItem("pcfg-sweep/table/A"));  // the text instead of a table

    const gpm::PcfgSweepParams before = view->Params();
    ui.RightClick("pcfg-sweep/run/0");
    ui.Click("pcfg-sweep/use_settings");
    ui.Frame();
    CHECK(ui.wb->Error().find("this run's grid is larger than the inspector edits") == 0);
    CHECK(view->Params().ks == before.ks);  // the inspector keeps its grid
    CHECK(view->Params().ws == before.ws);
}
