// What the ARC view shows is what produced it: results carry their model, prompt and
// run, are marked stale when either changed, the navigator counts one run, the model
// panel never picks a model for the user, and the window refuses a prompt over the
// model's context as `gpm eval arc --context` does.
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "app/scene.h"
#include "app/snapshot.h"
#include "app/sources/arc_source.h"
#include "app/sources/tokenizer_source.h"
#include "app/ui/keys.h"
#include "app/store/experiment_store.h"
#include "app/views/arc/arc_state.h"
#include "widgets/item_registry.h"
#include "render/png.h"
#include "tests/skip.h"
#include "tests/ui/ui_driver.h"

using gpm::testing::FreshStore;
using gpm::testing::UiDriver;

TEST_CASE("a prediction is marked stale when the prompt changes, and fresh again after F5") {
    UiDriver ui;
    ui.Click("arc/predict");
    ui.Frame();
    CHECK(ui.Arc().StaleReason(*ui.wb).empty());
    CHECK_FALSE(ui.Shows("arc/stale"));
    CHECK(ui.Shows("arc/origin"));

    gpm::ArcViewState& s = ui.Arc().State();
    s.format = "dense";  // the prediction answered the listing prompt
    ui.Frame();
    CHECK(ui.Arc().StaleReason(*ui.wb) == "answers an earlier prompt");
    CHECK(ui.Shows("arc/stale"));

    ui.Key(gpm::keys::kF5);
    ui.Frame();
    CHECK(ui.Arc().StaleReason(*ui.wb).empty());
    CHECK_FALSE(ui.Shows("arc/stale"));
}

TEST_CASE("after switching the model, the prediction still names the model that made it, marked stale") {
    UiDriver ui;
    ui.Click("arc/predict");
    ui.wb->State().model.name = "builtin:ngram";
    ui.Frame();
    const gpm::ArcShown* shown = ui.Arc().Shown("corners");
    REQUIRE(shown != nullptr);
    CHECK(shown->origin.model == "builtin:identity");
    CHECK(ui.Arc().StaleReason(*ui.wb) == "from builtin:identity, not builtin:ngram");
}

TEST_CASE("switching the model panel between baseline and server goes back to the model chosen before") {
    UiDriver ui({}, {1280, 1600});  // tall enough for the inspector's model panel
    gpm::ModelSettings& m = ui.wb->State().model;
    m.name = "builtin:ngram";
    ui.Frame();
    ui.Click("model/kind/server");
    CHECK(m.name == "openai:");
    m.name = "openai:llama";  // what the user typed
    ui.Click("model/kind/builtin");
    CHECK(m.name == "builtin:ngram");
    ui.Click("model/kind/server");
    CHECK(m.name == "openai:llama");
}

TEST_CASE("a panel that starts on a server and switches to baselines chooses none: Predict asks for one") {
    gpm::AppState state;
    state.model.name = "openai:llama";
    state.model.base_url = "http://127.0.0.1:1/v1";
    UiDriver ui(state, {1280, 1600});
    ui.Click("model/kind/builtin");
    CHECK(ui.wb->State().model.name == gpm::kUnchosenBaseline);
    ui.Click("arc/predict");
    CHECK(ui.wb->Error().find("no built-in baseline chosen") != std::string::npos);
    CHECK(ui.wb->Log().Size() == 0);
    CHECK(ui.Arc().Shown("corners") == nullptr);
}

TEST_CASE("the navigator marks and counts one run; a prediction does not mix into it") {
    FreshStore("ui-arc-one-run");
    UiDriver ui;
    ui.Type("nav/filter", "mirror");
    ui.Click("nav/evaluate");
    ui.WaitForJob();
    const std::string run = ui.Arc().ShownRun().run.id;
    REQUIRE_FALSE(run.empty());
    CHECK(ui.Arc().State().run == run);
    CHECK(ui.Arc().ShownRun().Answered() == 2);

    ui.Arc().State().filter.clear();
    ui.Arc().SelectTask(0);  // corners
    ui.Frame();
    ui.Click("arc/predict");
    CHECK(ui.Arc().ResultFor("corners") != nullptr);      // the canvas shows the prediction
    CHECK(ui.Arc().RunResultFor("corners") == nullptr);   // the navigator does not count it
    CHECK(ui.Arc().RunResultFor("mirror") != nullptr);
    CHECK(ui.Arc().ShownRun().Answered() == 2);
}

TEST_CASE("the run shown comes back from the store at start, and a run of other tasks is refused") {
    FreshStore("ui-arc-restore");
    std::string run;
    gpm::AppState saved;
    {
        UiDriver ui;
        ui.Click("nav/evaluate");
        ui.WaitForJob();
        run = ui.Arc().ShownRun().run.id;
        saved = ui.wb->StateForSession();
    }
    REQUIRE(gpm::ArcStateOf(saved).run == run);
    UiDriver again(saved);
    again.Frame();
    CHECK(again.Arc().ShownRun().run.id == run);
    CHECK(again.Arc().ShownRun().Answered() == 8);
    CHECK(again.Arc().RunResultFor("mirror_symmetric")->Solved());
    // The restored result names its run and model.
    const gpm::ArcShown* shown = again.Arc().Shown("corners");
    REQUIRE(shown != nullptr);
    CHECK(shown->run == run);
    CHECK(shown->origin.model == "builtin:identity");
    CHECK(again.Arc().StaleReason(*again.wb).empty());  // the same prompt and model

    // A run id the store does not have: said, and the marks stay as they were.
    const std::string error = again.Arc().ShowRun(*again.wb, "20000101-000000-dead");
    CHECK(error.find("no ARC run") != std::string::npos);
    CHECK(again.Arc().ShownRun().run.id == run);
}

TEST_CASE("the window refuses a server prompt over the model's context, as the CLI's --context does") {
    if (!gpm::AnyEncodingAvailable()) return gpm::test::Skip("a tokenizer encoding", gpm::TokenizerInstallHint());
    gpm::AppState state;
    state.model.name = "openai:test-model";
    state.model.preset = "custom";
    state.model.base_url = "http://127.0.0.1:1/v1";  // never reached
    state.model.context = 120;
    state.model.reserve = 50;
    UiDriver ui(state);
    ui.Click("arc/predict");
    INFO(ui.wb->Error());
    CHECK(ui.wb->Error().find("not sent: the prompt has") != std::string::npos);
    CHECK(ui.wb->Log().Size() == 0);
    CHECK_FALSE(ui.Arc().JobRunning());
}

// ---- answer yourself ------------------------------------------------------------------

TEST_CASE("the answer editor: strokes are one undo step, fill takes the connected cells, resize keeps the overlap") {
    gpm::GridEditor editor(gpm::GridFromRows({{0, 0, 1}, {0, 1, 1}, {0, 0, 0}}));
    editor.BeginStroke();
    editor.Paint(0, 0, 5);
    editor.Paint(0, 1, 5);
    editor.EndStroke();
    CHECK(editor.Current() == gpm::GridFromRows({{5, 5, 1}, {0, 1, 1}, {0, 0, 0}}));
    editor.Undo();  // the whole stroke
    CHECK(editor.Current() == gpm::GridFromRows({{0, 0, 1}, {0, 1, 1}, {0, 0, 0}}));
    editor.Redo();
    CHECK(editor.Current().At(0, 1) == 5);
    editor.Undo();
    editor.Fill(2, 2, 4);  // the 0s joined to (2, 2), not the one at (0, 1) behind the 1s
    CHECK(editor.Current() == gpm::GridFromRows({{4, 4, 1}, {4, 1, 1}, {4, 4, 4}}));
    CHECK_FALSE(editor.CanRedo());  // a new change forgets what was undone
    editor.Resize(2, 4);
    CHECK(editor.Current() == gpm::GridFromRows({{4, 4, 1, 0}, {4, 1, 1, 0}}));
    editor.Resize(0, 99);  // clamped to ARC's 1..30
    CHECK(editor.Current().rows == 1);
    CHECK(editor.Current().cols == 30);
}

TEST_CASE("the answer editor: a rectangle is filled, moved (what it leaves is 0), copied and pasted, one undo step each") {
    gpm::GridEditor editor(gpm::GridFromRows({{3, 3, 0}, {3, 3, 0}, {0, 0, 1}}));
    const gpm::CellRect block{1, 1, 0, 0};  // corners in any order
    editor.MoveRect(block, 1, 1);
    CHECK(editor.Current() == gpm::GridFromRows({{0, 0, 0}, {0, 3, 3}, {0, 3, 3}}));  // the 1 under it is covered
    editor.Undo();
    CHECK(editor.Current() == gpm::GridFromRows({{3, 3, 0}, {3, 3, 0}, {0, 0, 1}}));
    editor.MoveRect(block, 0, 2);  // half of it off the grid: that half is lost
    CHECK(editor.Current() == gpm::GridFromRows({{0, 0, 3}, {0, 0, 3}, {0, 0, 1}}));
    editor.Undo();
    editor.FillRect({0, 0, 2, 0}, 7);
    CHECK(editor.Current() == gpm::GridFromRows({{7, 3, 0}, {7, 3, 0}, {7, 0, 1}}));
    const gpm::Grid clip = editor.Copy({0, 0, 1, 1});
    CHECK(clip == gpm::GridFromRows({{7, 3}, {7, 3}}));
    editor.Paste(clip, 1, 2);
    CHECK(editor.Current() == gpm::GridFromRows({{7, 3, 0}, {7, 3, 7}, {7, 0, 7}}));
}

TEST_CASE("answer yourself, Select: drag a rectangle, drag it elsewhere, a colour fills it, Ctrl+C / Ctrl+V") {
    UiDriver ui;
    ui.Click("nav/task/mirror_symmetric");
    ui.Click("arc/answer");
    gpm::GridEditor* editor = ui.Arc().AnswerEditor();
    REQUIRE(editor != nullptr);
    editor->Set(gpm::GridFromRows({{4, 4, 0, 0}, {4, 4, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}}));
    ui.Key('S');
    ui.Frame();
    const auto cell = [&](int row, int col) {
        const gpm::widgets::RecordedItem* grid = gpm::widgets::FindRecordedItem("arc/answer/grid");
        REQUIRE(grid != nullptr);
        const float side = (grid->max.x - grid->min.x) / 4.0f;
        return ImVec2(grid->min.x + (static_cast<float>(col) + 0.5f) * side,
                      grid->min.y + (static_cast<float>(row) + 0.5f) * side);
    };
    const auto drag = [&](ImVec2 from, ImVec2 to) {
        ui.IO().MousePos = from;
        ui.Frame();
        ui.IO().MouseDown[0] = true;
        ui.Frame();
        ui.IO().MousePos = to;
        ui.Frame();
        ui.IO().MouseDown[0] = false;
        ui.Frame();
    };
    drag(cell(0, 0), cell(1, 1));  // selects the 4s
    drag(cell(0, 1), cell(2, 3));  // from inside the selection: moves it two rows, two columns
    const gpm::Grid moved = gpm::GridFromRows({{0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 4, 4}, {0, 0, 4, 4}});
    CHECK(editor->Current() == moved);
    ui.Key('Z', /*ctrl=*/true);  // the move is one step
    CHECK(editor->Current().At(0, 0) == 4);
    ui.IO().KeyShift = true;
    ui.Key('Z', /*ctrl=*/true);
    ui.IO().KeyShift = false;
    CHECK(editor->Current() == moved);
    ui.Key('6');  // the selection follows its cells and takes the colour
    CHECK(editor->Current() == gpm::GridFromRows({{0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 6, 6}, {0, 0, 6, 6}}));
    ui.Key('C', /*ctrl=*/true);
    drag(cell(0, 0), cell(0, 0));  // a new selection of one cell
    ui.Key('V', /*ctrl=*/true);
    CHECK(editor->Current() == gpm::GridFromRows({{6, 6, 0, 0}, {6, 6, 0, 0}, {0, 0, 6, 6}, {0, 0, 6, 6}}));
    ui.Key(gpm::keys::kDelete);  // the pasted cells are the selection now
    CHECK(editor->Current() == gpm::GridFromRows({{0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 6, 6}, {0, 0, 6, 6}}));
}

TEST_CASE("answer yourself: paint, undo, submit; scored like a model and stored as a run of \"human\"") {
    const std::string store_path = FreshStore("ui-arc-human");
    UiDriver ui;
    ui.Click("nav/task/mirror_symmetric");
    ui.Click("arc/answer");
    REQUIRE(ui.Arc().Answering());
    const gpm::ArcTask& task = *ui.Arc().SelectedTask();
    gpm::GridEditor* editor = ui.Arc().AnswerEditor();
    REQUIRE(editor != nullptr);
    CHECK(editor->Current() == task.test[0].input);  // it starts as a copy of the input

    ui.Key('2');  // red
    ui.Click("arc/answer/grid");
    const gpm::Grid painted = editor->Current();
    CHECK(painted != task.test[0].input);
    CHECK(painted.At(painted.rows / 2, painted.cols / 2) == 2);
    ui.Key('Z', /*ctrl=*/true);
    CHECK(editor->Current() == task.test[0].input);
    ui.IO().KeyShift = true;
    ui.Key('Z', /*ctrl=*/true);
    ui.IO().KeyShift = false;
    CHECK(editor->Current() == painted);
    ui.Key('Z', /*ctrl=*/true);

    ui.Click("arc/answer/submit");  // the input itself: this task's answer
    INFO(ui.wb->Error());
    CHECK(ui.wb->Status().find("solved by you") != std::string::npos);
    CHECK_FALSE(ui.Arc().Answering());
    const gpm::ArcShown* shown = ui.Arc().Shown("mirror_symmetric");
    REQUIRE(shown != nullptr);
    CHECK(shown->origin.model == "human");
    CHECK(shown->result.Solved());
    CHECK(ui.Arc().StaleReason(*ui.wb).empty());  // a person's answer is not the model panel's

    gpm::ExperimentStore store(store_path);
    const auto run = store.FindRun(shown->run, "arc");
    REQUIRE(run.has_value());
    CHECK(run->model == "human");
    const auto results = store.Results(run->id);
    REQUIRE(results.size() == 1);
    CHECK(results[0].correct == true);
    CHECK(results[0].task_id == "mirror_symmetric");
}

// ---- the window's small honesties ------------------------------------------------------

TEST_CASE("Ctrl+Z undoes a change of format, alphabet or example order; Ctrl+Shift+Z redoes it") {
    UiDriver ui;
    gpm::ArcViewState& s = ui.Arc().State();
    s.format = "dense";
    ui.Frame();
    REQUIRE(ui.Arc().SetToken(1, "b").empty());
    ui.Frame();
    ui.Key('Z', /*ctrl=*/true);
    CHECK(s.format == "dense");
    CHECK(s.alphabet.empty());  // back to digits
    ui.Key('Z', /*ctrl=*/true);
    CHECK(s.format == "listing");
    CHECK_FALSE(ui.Arc().CanUndoPromptEdit());
    ui.IO().KeyShift = true;
    ui.Key('Z', /*ctrl=*/true);
    ui.IO().KeyShift = false;
    CHECK(s.format == "dense");
    // Another task has its own history.
    ui.Click("nav/task/mirror");
    CHECK_FALSE(ui.Arc().CanUndoPromptEdit());
}

TEST_CASE("Copy says in the status line what it copied") {
    UiDriver ui;
    ui.Click("prompt/copy");
    CHECK(ui.wb->Status() == "copied the prompt to the clipboard: " + std::to_string(ui.Arc().CurrentPrompt().size()) + " characters");
}

TEST_CASE("File > Export view as PNG writes the window as drawn, and never replaces a file or the store") {
    FreshStore("ui-export-png");
    const std::string dir = std::string(GPM_BINARY_DIR) + "/ui-export";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    UiDriver ui;
    ui.Click("arc/predict");
    const std::string path = dir + "/arc.png";
    REQUIRE(ui.wb->RequestPngExport(path).empty());
    ui.Frame();
    ui.Frame();
    REQUIRE(std::filesystem::exists(path));
    CHECK(ui.wb->Status() == "exported ARC grids to " + path);
    gpm::render::Image written;
    std::string error;
    REQUIRE_MESSAGE(gpm::render::ReadPng(path, &written, &error), error);
    CHECK(written.width == 1280);
    CHECK(written.height == 800);
    // The same pixels as the window draws them, the status line aside (it now says
    // that the export is done).
    ui.Frame();
    const gpm::render::Image now = ui.host->Capture();
    REQUIRE(now.width == written.width);
    int differing = 0;
    for (int y = 0; y < written.height - 30; ++y)
        for (int x = 0; x < written.width; ++x)
            for (int c = 0; c < 3; ++c) {
                const size_t i = (static_cast<size_t>(y) * written.width + x) * 4 + c;
                differing += std::abs(int(written.rgba[i]) - int(now.rgba[i])) > 2;
            }
    CHECK(differing == 0);

    CHECK(ui.wb->RequestPngExport(path).find("exists") != std::string::npos);
    CHECK(ui.wb->RequestPngExport(dir + "/arc.jpg").find("must end in .png") != std::string::npos);
}

TEST_CASE("File > Export view as PNG at another size draws the view anew at that size; the window is left as it was") {
    FreshStore("ui-export-png-size");
    const std::string dir = std::string(GPM_BINARY_DIR) + "/ui-export-size";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/arc-640.png";
    gpm::render::Image written, window_before, window_after;
    {
        UiDriver ui;
        ui.Frame();
        window_before = ui.host->Capture();
        // Before: the dialog only offered the window's size.
        REQUIRE(ui.wb->RequestPngExport(path, gpm::render::Size{640, 400}).empty());
        ui.Frame();
        ui.Frame();
        REQUIRE(std::filesystem::exists(path));
        CHECK(ui.wb->Status() == "exported ARC grids to " + path);
        std::string error;
        REQUIRE_MESSAGE(gpm::render::ReadPng(path, &written, &error), error);
        CHECK(written.width == 640);
        CHECK(written.height == 400);
        ui.Frame();
        window_after = ui.host->Capture();  // the window's own context, fonts and texture as before
        CHECK(ui.wb->RequestPngExport(dir + "/tiny.png", gpm::render::Size{10, 400}).find("64..8192") !=
              std::string::npos);
    }
    int window_changed = 0;
    for (int y = 0; y < window_before.height - 30; ++y)  // the status line says the export is done
        for (size_t x = 0; x < static_cast<size_t>(window_before.width) * 4; ++x) {
            const size_t i = static_cast<size_t>(y) * window_before.width * 4 + x;
            window_changed += window_before.rgba[i] != window_after.rgba[i];
        }
    CHECK(window_changed == 0);
    // What a new host of that size draws of the same state (gpm snapshot --size 640x400).
    gpm::AppState state;
    state.window_width = 640;
    state.window_height = 400;
    gpm::OffscreenRenderer renderer;
    const gpm::render::Image fresh = renderer.Render(
        state, std::make_shared<const gpm::ArcSource>(gpm::LoadArcSource(gpm::testing::DemoDir(), "", "all")), {});
    REQUIRE(fresh.width == 640);
    int differing = 0;
    for (size_t i = 0; i < fresh.rgba.size(); ++i) differing += std::abs(int(fresh.rgba[i]) - int(written.rgba[i])) > 2;
    CHECK(differing == 0);
}

TEST_CASE("the Export view as PNG dialog: drawn anew at the size typed") {
    FreshStore("ui-export-png-dialog");
    const std::string dir = std::string(GPM_BINARY_DIR) + "/ui-export-dialog";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    UiDriver ui;
    ui.wb->OpenPngExportDialog();
    ui.Frame();
    ui.Frame();
    ui.Click("export/other_size");
    ui.Click("export/width");
    ui.Key('A', /*ctrl=*/true);  // select the digits, then type over them
    ui.IO().AddInputCharactersUTF8("900");
    ui.Frame();
    ui.Click("export/height");
    ui.Key('A', /*ctrl=*/true);
    ui.IO().AddInputCharactersUTF8("600");
    ui.Frame();
    ui.Click("export/path");
    ui.Key('A', /*ctrl=*/true);
    ui.IO().AddInputCharactersUTF8((dir + "/dialog.png").c_str());
    ui.Frame();
    ui.Click("export/ok");
    ui.Frame();
    ui.Frame();
    INFO(ui.wb->Error());
    gpm::render::Image written;
    std::string error;
    REQUIRE_MESSAGE(gpm::render::ReadPng(dir + "/dialog.png", &written, &error), error);
    CHECK(written.width == 900);
    CHECK(written.height == 600);
}

TEST_CASE("File > Export run results writes the shown run's results, as gpm runs export does") {
    FreshStore("ui-export-results");
    const std::string dir = std::string(GPM_BINARY_DIR) + "/ui-export-results";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    UiDriver ui;
    CHECK(ui.wb->ExportRunResults(dir + "/none.jsonl").find("no stored run") != std::string::npos);
    ui.Click("nav/evaluate");
    ui.WaitForJob();
    const std::string path = dir + "/run.jsonl";
    REQUIRE(ui.wb->ExportRunResults(path).empty());
    std::ifstream in(path);
    int lines = 0;
    for (std::string line; std::getline(in, line);) {
        ++lines;
        CHECK(line.find("\"run\":\"" + ui.Arc().ShownRunId() + "\"") != std::string::npos);
    }
    CHECK(lines == 8);
    CHECK(ui.wb->ExportRunResults(path).find("exists") != std::string::npos);
    CHECK(ui.wb->ExportRunResults(dir + "/run.txt").find(".jsonl or .csv") != std::string::npos);
    REQUIRE(ui.wb->ExportRunResults(dir + "/run.csv").empty());
}

TEST_CASE("File > Open task folder shows another folder's tasks, remembers it, and refuses a bad one keeping the tasks") {
    FreshStore("ui-open-folder");
    const std::filesystem::path dir = std::filesystem::path(GPM_BINARY_DIR) / "ui-open-folder";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir / "mine");
    const std::filesystem::path demo = std::filesystem::path(GPM_SOURCE_DIR) / "assets/demo/arc";
    std::filesystem::copy_file(demo / "grow.json", dir / "mine/grow.json");
    std::filesystem::copy_file(demo / "recolor.json", dir / "mine/recolor.json");

    UiDriver ui;
    ui.Click("arc/predict");
    REQUIRE(ui.wb->OpenTaskFolder((dir / "mine").string(), "all").empty());
    ui.Frame();
    CHECK(ui.Arc().Source().set.tasks.size() == 2);
    CHECK(ui.Arc().SelectedTask()->id == "grow");
    CHECK(ui.Arc().Shown("corners") == nullptr);  // what was shown went with the old tasks
    CHECK(ui.wb->State().data.arc_dir == ui.Arc().Source().path);
    REQUIRE_FALSE(ui.wb->State().data.recent.empty());
    CHECK(ui.wb->State().data.recent.front() == ui.Arc().Source().path);
    CHECK(ui.wb->Status().find("2 tasks from") == 0);

    const std::string error = ui.wb->OpenTaskFolder((dir / "nothing-here").string(), "all");
    CHECK_FALSE(error.empty());
    CHECK(ui.Arc().Source().set.tasks.size() == 2);

    // The session remembers the folder and the recent list.
    const gpm::AppState saved = ui.wb->StateForSession();
    const gpm::AppState read = gpm::SceneFromJson(gpm::SceneToJson(saved), "session.json");
    CHECK(read.data.recent == saved.data.recent);
}

TEST_CASE("Ctrl+1 and Ctrl+2 hide and show the side panels") {
    UiDriver ui({}, {900, 600});
    CHECK(ui.Shows("nav/filter"));
    ui.Key('1', /*ctrl=*/true);
    CHECK_FALSE(ui.wb->State().layout.show_navigator);
    CHECK_FALSE(ui.Shows("nav/filter"));
    ui.Key('2', /*ctrl=*/true);
    CHECK_FALSE(ui.Shows("model/kind/builtin"));
    ui.Key('1', /*ctrl=*/true);
    ui.Key('2', /*ctrl=*/true);
    CHECK(ui.Shows("nav/filter"));
    // Kept in scenes and sessions.
    ui.Key('1', /*ctrl=*/true);
    const gpm::AppState read = gpm::SceneFromJson(gpm::SceneToJson(ui.wb->StateForSession()), "session.json");
    CHECK_FALSE(read.layout.show_navigator);
    CHECK(read.layout.show_inspector);
}
