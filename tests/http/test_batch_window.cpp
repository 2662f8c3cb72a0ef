// File > Import batch results in the window: a run exported with `gpm batch export`,
// answered by a fake run-batch, imported from the dialog on a job, and shown by the
// ARC view with its marks; a file of another run is refused and nothing is stored;
// the PCFG sweep view lists a batch run as such and imports its results from its menu.
#include <doctest/doctest.h>

#include "app/batch/batch_run.h"
#include "app/store/experiment_store.h"
#include "app/views/pcfg_sweep_view.h"
#include "tests/http/batch_runner.h"
#include "tests/store/store_test_support.h"
#include "tests/ui/ui_driver.h"

using gpm::test::RunGpm;
using gpm::test::RunIdOf;
using gpm::test::TempDir;
using nlohmann::json;

namespace {

// Every request answered with the same 2x2 grid.
gpm::testing::FakeAnswer GridAnswer(const json&, bool chat) {
    json choice = {{"index", 0}, {"finish_reason", "stop"}};
    if (chat) choice["message"] = {{"role", "assistant"}, {"content", "1, 2\n3, 4\n"}};
    else choice["text"] = "1, 2\n3, 4\n";
    return {200, {{"id", "cmpl-x"}, {"object", "text_completion"}, {"choices", json::array({choice})}}};
}

// A batch ARC run of the demo tasks in `store`: its id.
std::string ExportedRun(TempDir& dir, const std::string& store, const std::string& requests) {
    const auto r = RunGpm({"batch", "export", "arc", "--arc-dir", gpm::test::DemoArcDir(), "--model", "openai:test-model",
                           "--base-url", "http://127.0.0.1:9/v1", "--server", "vllm", "--store", store, "--out", requests,
                           "--quiet"},
                          dir.Path(), {{"GPM_STORE", store}});
    INFO(r.err);
    REQUIRE(r.code == 0);
    return RunIdOf(r.out);
}

}  // namespace

TEST_CASE("window: Import batch results imports a run's results file on a job and the ARC view shows the run") {
    TempDir dir;
    const std::string store_path = gpm::testing::FreshStore("batch-window");
    const std::string id = ExportedRun(dir, store_path, dir / "requests.jsonl");
    const int lines = gpm::testing::RunFakeBatch(dir / "requests.jsonl", dir / "results.jsonl", GridAnswer);
    REQUIRE(lines == 8);

    gpm::testing::UiDriver ui;
    gpm::BatchImportDialog& dialog = ui.wb->BatchImport();
    dialog.Open("");
    ui.Frame();
    CHECK(dialog.RunId() == id);  // the newest batch run is chosen
    dialog.Path() = dir / "results.jsonl";
    ui.Frame();
    ui.Click("batch_import/import");
    ui.FramesWhile([&] { return dialog.Running(); });
    REQUIRE_FALSE(dialog.Running());
    CHECK(dialog.Report().find("imported 8 items (8 answers, 0 model errors)") != std::string::npos);
    CHECK(ui.wb->Status().find("run " + id + ": finished") != std::string::npos);
    CHECK(ui.Arc().ShownRunId() == id);  // the navigator's marks are the imported run's
    gpm::ExperimentStore store(store_path);
    CHECK(store.Results(id).size() == 8);

    // The same file again changes nothing.
    ui.Click("batch_import/import");
    ui.FramesWhile([&] { return dialog.Running(); });
    CHECK(dialog.Report().find("imported 0 items") != std::string::npos);
    CHECK(store.Results(id).size() == 8);
}

TEST_CASE("window: a results file of another run is refused, naming both runs, and nothing is imported") {
    TempDir dir;
    const std::string store_path = gpm::testing::FreshStore("batch-window-other");
    const std::string first = ExportedRun(dir, store_path, dir / "first.jsonl");
    gpm::testing::RunFakeBatch(dir / "first.jsonl", dir / "first-results.jsonl", GridAnswer);
    const std::string second = ExportedRun(dir, store_path, dir / "second.jsonl");
    REQUIRE(first != second);

    gpm::testing::UiDriver ui;
    gpm::BatchImportDialog& dialog = ui.wb->BatchImport();
    dialog.Open(second);
    ui.Frame();
    dialog.Path() = dir / "first-results.jsonl";
    ui.Frame();
    const std::string error = dialog.Start(*ui.wb);
    CHECK(error.find("results of run " + first + ", not of run " + second) != std::string::npos);
    gpm::ExperimentStore store(store_path);
    CHECK(store.Results(second).empty());
}

TEST_CASE("a batch ARC run records what counts its prompts, and the import checks truncation with that counter") {
    TempDir dir;
    const std::string store_path = dir / "store.sqlite";
    const auto r = RunGpm({"batch", "export", "arc", "--arc-dir", gpm::test::DemoArcDir(), "--model", "openai:test-model",
                           "--base-url", "http://127.0.0.1:9/v1", "--server", "vllm", "--encoding", "cl100k_base",
                           "--store", store_path, "--out", dir / "requests.jsonl", "--quiet"},
                          dir.Path(), {{"GPM_STORE", store_path}});
    INFO(r.err);
    REQUIRE(r.code == 0);
    gpm::ExperimentStore store(store_path);
    const gpm::BatchPlan plan = gpm::OpenBatchPlan(store, RunIdOf(r.out));
    CHECK(plan.truncation_check);
    CHECK(plan.counter == "cl100k_base");
    CHECK(json::parse(plan.run.parameters).at("counter") == "cl100k_base");
}

// The task's answer, where the prompt ends "...;INPUT,": the input itself.
gpm::testing::FakeAnswer EchoAnswer(const json& body, bool) {
    const std::string prompt = body.at("prompt").get<std::string>();
    const std::string last = prompt.substr(prompt.rfind(';') + 1);
    json choice = {{"index", 0}, {"finish_reason", "stop"}, {"text", last.substr(0, last.find(','))}};
    return {200, {{"id", "cmpl-x"}, {"object", "text_completion"}, {"choices", json::array({choice})}}};
}

TEST_CASE("window: the PCFG sweep view lists a batch run as one, and its menu imports the results") {
    TempDir dir;
    const std::string store_path = gpm::testing::FreshStore("batch-window-pcfg");
    const auto r = RunGpm({"batch", "export", "pcfg", "--k", "2", "--w", "1", "--runs", "3", "--model", "openai:m",
                           "--base-url", "http://127.0.0.1:9/v1", "--server", "vllm", "--store", store_path, "--out",
                           dir / "p.jsonl", "--quiet"},
                          dir.Path(), {{"GPM_STORE", store_path}});
    REQUIRE_MESSAGE(r.code == 0, r.err);
    const std::string id = RunIdOf(r.out);
    REQUIRE(gpm::testing::RunFakeBatch(dir / "p.jsonl", dir / "r.jsonl", EchoAnswer) == 3);

    gpm::AppState state;
    state.view = "pcfg-sweep";
    gpm::testing::UiDriver ui(state);
    auto* view = dynamic_cast<gpm::PcfgSweepView*>(ui.wb->FindView("pcfg-sweep"));
    REQUIRE(view);
    ui.Frame();
    REQUIRE(view->Runs().size() == 1);
    // Before: listed as "(cancelled)", with no way to import from the view.
    CHECK(view->Runs()[0].status == gpm::kRunExported);

    ui.RightClick("pcfg-sweep/run/0");
    ui.Click("pcfg-sweep/import");
    ui.Frame();
    gpm::BatchImportDialog& dialog = ui.wb->BatchImport();
    CHECK(dialog.RunId() == id);
    dialog.Path() = dir / "r.jsonl";
    ui.Frame();
    ui.Click("batch_import/import");
    ui.FramesWhile([&] { return dialog.Running(); });
    REQUIRE_FALSE(dialog.Running());
    CHECK(dialog.Report().find("imported 3 items (3 answers, 0 model errors)") != std::string::npos);
    // The view reads its runs again and shows the imported one, finished.
    REQUIRE(view->Runs().size() == 1);
    CHECK(view->Runs()[0].status == gpm::kRunFinished);
    CHECK(view->Runs()[0].results.size() == 3);
    CHECK(view->ShownRunId() == id);
}
