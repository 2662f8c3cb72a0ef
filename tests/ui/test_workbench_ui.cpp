// The workbench driven through injected input, offscreen.
#include <doctest/doctest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <imgui_internal.h>

#include "app/ui/keys.h"
#include "app/ui/text.h"
#include "widgets/file_browser.h"
#include "app/store/experiment_store.h"
#include "app/views/arc/arc_state.h"
#include "app/views/arc/task_budget.h"
#include "app/sources/tokenizer_source.h"
#include "app/scene.h"
#include "tasks/prompt/grid_format.h"
#include "tests/ui/ui_driver.h"
#include "tests/skip.h"

using gpm::testing::FreshStore;
using gpm::testing::UiDriver;

TEST_CASE("clicking a task in the navigator shows it on the canvas") {
    UiDriver ui;
    REQUIRE(ui.Arc().SelectedTask()->id == "corners");
    ui.Click("nav/task/mirror");
    CHECK(ui.Arc().SelectedTask()->id == "mirror");
    CHECK(ui.Arc().State().task == "mirror");
    CHECK(ui.Arc().CurrentPrompt().find("input:\n") == 0);
}

TEST_CASE("clicking Predict runs the model and scores the answer") {
    UiDriver ui;
    ui.Click("nav/task/mirror_symmetric");
    REQUIRE(ui.Arc().ResultFor("mirror_symmetric") == nullptr);
    ui.Click("arc/predict");
    const gpm::ArcTaskResult* result = ui.Arc().ResultFor("mirror_symmetric");
    REQUIRE(result != nullptr);
    REQUIRE(result->tests.size() == 1);
    CHECK(result->tests[0].prediction.has_value());
    CHECK(result->Solved());  // identity is right on a task whose test grid is symmetric
}

TEST_CASE("keyboard: Down selects the next task, F5 predicts, T shows the answer") {
    UiDriver ui;
    ui.Key(gpm::keys::kDown);
    CHECK(ui.Arc().SelectedTask()->id == "fill_rows");
    ui.Key(gpm::keys::kUp);
    CHECK(ui.Arc().SelectedTask()->id == "corners");
    ui.Key(gpm::keys::kF5);
    CHECK(ui.Arc().ResultFor("corners") != nullptr);
    CHECK_FALSE(ui.Arc().State().show_truth);
    ui.Key('T');
    CHECK(ui.Arc().State().show_truth);
}

TEST_CASE("typing in the filter box narrows the navigator") {
    UiDriver ui;
    ui.Type("nav/filter", "mirror");
    CHECK(ui.Arc().State().filter == "mirror");
    CHECK(ui.Arc().FilteredTasks().size() == 2);
}

TEST_CASE("unticking an example removes it from the prompt") {
    UiDriver ui;
    const std::string before = ui.Arc().CurrentPrompt();
    ui.Click("examples/include/0");
    REQUIRE(ui.Arc().State().order.size() == 3);
    CHECK_FALSE(ui.Arc().State().order[0].included);
    const std::string after = ui.Arc().CurrentPrompt();
    CHECK(after.size() < before.size());
    CHECK(after.find("---") != std::string::npos);  // two examples remain
}

TEST_CASE("dragging a train pair in the examples list moves it in the prompt; sorting puts the largest first") {
    UiDriver ui({}, {1280, 1100});  // tall enough for the whole inspector
    ui.Click("nav/task/grow");
    const gpm::ArcTask* task = ui.Arc().SelectedTask();
    REQUIRE(task);
    REQUIRE(task->train.size() == 3);
    ui.Frame();
    // Row 0 (pair 1) dropped on row 2: the order becomes 2, 3, 1.
    ui.Drag("examples/entry/0", "examples/entry/2");
    const std::vector<gpm::ExampleSlot> dragged{{1, true}, {2, true}, {0, true}};
    CHECK(ui.Arc().State().order == dragged);
    const std::string prompt = ui.Arc().CurrentPrompt();
    const gpm::GridFormat& format = *gpm::FindGridFormat(ui.Arc().State().format);
    const gpm::Alphabet digits = gpm::Alphabet::Digits();
    const std::string first = gpm::EncodeGrid(task->train[1].input, format, digits);
    const std::string last = gpm::EncodeGrid(task->train[0].input, format, digits);
    REQUIRE(prompt.find(last) != std::string::npos);
    CHECK(prompt.find(first) < prompt.find(last));

    // Descending by the output's cells: the largest output first.
    ui.Click("examples/sort_down");
    const auto& order = ui.Arc().State().order;
    auto cells = [&](const gpm::ExampleSlot& slot) {
        const gpm::Grid& out = *task->train[static_cast<size_t>(slot.index)].output;
        return out.rows * out.cols;
    };
    const std::vector<gpm::ExampleSlot> shown =
        order.empty() ? std::vector<gpm::ExampleSlot>{{0, true}, {1, true}, {2, true}} : order;
    for (size_t i = 1; i < shown.size(); ++i) CHECK(cells(shown[i - 1]) >= cells(shown[i]));

    // Reset: file order again, stored as no order.
    ui.Click("inspector/reset_order");
    CHECK(ui.Arc().State().order.empty());
}

TEST_CASE("a token typed in the alphabet editor appears in the prompt; a duplicate is refused") {
    UiDriver ui;
    ui.Click("inspector/token/1");
    ui.IO().KeysDown[gpm::keys::kBackspace] = true;  // erase "1"
    ui.Frame();
    ui.IO().KeysDown[gpm::keys::kBackspace] = false;
    ui.IO().AddInputCharactersUTF8("\xE6\x85\xB6");  // 慶
    ui.Frame();
    ui.Frame();
    CHECK(ui.Arc().CurrentAlphabet().Token(1) == "\xE6\x85\xB6");
    CHECK(ui.Arc().State().alphabet.size() == 10);

    CHECK_FALSE(ui.Arc().SetToken(2, "0").empty());  // "0" is symbol 0's token
    CHECK(ui.Arc().CurrentAlphabet().Token(2) == "2");
    CHECK_FALSE(ui.Arc().SetToken(2, "").empty());
}

TEST_CASE("opening a bad scene shows the error and keeps the state") {
    UiDriver ui;
    ui.Click("nav/task/grow");
    gpm::AppState bad = ui.wb->StateForSaving();
    gpm::ArcViewState arc = gpm::ArcStateOf(bad);
    arc.task = "no_such_task";
    gpm::SetArcState(bad, arc);
    const std::string error = ui.wb->ApplyScene(bad);
    REQUIRE_FALSE(error.empty());
    CHECK(error.find("no_such_task") != std::string::npos);
    CHECK(ui.Arc().SelectedTask()->id == "grow");
}

TEST_CASE("Evaluate runs every task shown on a worker, marks them and stores the run") {
    const std::string store_path = FreshStore("ui-evaluate");
    UiDriver ui;
    ui.Click("nav/evaluate");
    ui.WaitForJob();
    for (const auto& task : ui.Arc().Source().set.tasks) CHECK(ui.Arc().ResultFor(task.id) != nullptr);
    CHECK(ui.Arc().ResultFor("mirror_symmetric")->Solved());
    CHECK_FALSE(ui.Arc().ResultFor("corners")->Solved());
    CHECK(ui.Arc().ResultFor("fill_rows")->tests.size() == 2);  // both test inputs, merged

    REQUIRE_FALSE(ui.Arc().LastRunId().empty());
    gpm::ExperimentStore store(store_path);
    const auto run = store.FindRun("last", "arc");
    REQUIRE(run.has_value());
    CHECK(run->id == ui.Arc().LastRunId());
    CHECK(run->status == gpm::kRunFinished);
    CHECK(store.Results(run->id).size() == 8);  // 7 tasks, fill_rows has 2 test inputs
    CHECK(ui.wb->Log().Size() == 8);             // every request reached the request log
}

TEST_CASE("Evaluate again: greedy answers come from the cache and are marked") {
    FreshStore("ui-evaluate-cache");
    UiDriver ui;
    ui.Click("nav/evaluate");
    ui.WaitForJob();
    const std::string first = ui.Arc().LastRunId();
    ui.Click("nav/evaluate");
    ui.WaitForJob();
    CHECK(ui.Arc().LastRunId() != first);
    INFO(ui.wb->Status());
    CHECK(ui.wb->Status().find("8 from the cache") != std::string::npos);
    CHECK(ui.Arc().ResultFor("corners")->tests[0].completion.cached);
}

TEST_CASE("Evaluate takes only the tasks the filter shows") {
    const std::string store_path = FreshStore("ui-evaluate-filter");
    UiDriver ui;
    ui.Type("nav/filter", "mirror");
    ui.Click("nav/evaluate");
    ui.WaitForJob();
    CHECK(ui.Arc().ResultFor("mirror") != nullptr);
    CHECK(ui.Arc().ResultFor("corners") == nullptr);
    gpm::ExperimentStore store(store_path);
    CHECK(store.Results(ui.Arc().LastRunId()).size() == 2);
}

TEST_CASE("Resume with no earlier run says so and changes nothing") {
    FreshStore("ui-resume-empty");
    UiDriver ui;
    ui.Arc().ResumeLastRun(*ui.wb);
    CHECK(ui.wb->Error().find("no ARC run") != std::string::npos);
    CHECK_FALSE(ui.Arc().JobRunning());
}

TEST_CASE("a small window keeps every panel on screen") {
    UiDriver ui({}, {700, 450});
    const auto& layout = ui.wb->State().layout;
    CHECK(layout.navigator_width + layout.inspector_width <= 700 - 200);
    ui.Click("nav/task/corners");
    CHECK(ui.Arc().SelectedTask()->id == "corners");
    // The last tasks are below the fold at this height: the wheel brings them up.
    ui.IO().MousePos = ui.Where("nav/task/corners");
    ui.IO().MouseWheel = -10.0f;
    ui.Frame();
    ui.IO().MouseWheel = 0.0f;
    ui.Frame();
    ui.Click("nav/task/recolor");
    CHECK(ui.Arc().SelectedTask()->id == "recolor");
    ui.Click("nav/task/fill_rows");
    CHECK(ui.Arc().SelectedTask()->id == "fill_rows");
}

TEST_CASE("every prediction is listed in the request log") {
    UiDriver ui;
    CHECK(ui.wb->Log().Size() == 0);
    ui.Click("arc/predict");
    REQUIRE(ui.wb->Log().Size() == 1);
    const auto records = ui.wb->Log().Snapshot();
    CHECK(records[0].model == "builtin:identity");
    CHECK(records[0].prompt == ui.Arc().CurrentPrompt());
    CHECK(records[0].ok);
    ui.Click("pane/requests");  // the tab opens without trouble
    ui.Frame();
}

TEST_CASE("the API key appears in no scene, session, request log or text on screen") {
    const std::string secret = "sk-ui-SECRET-77d0c4";
    setenv("GPM_UI_TEST_KEY", secret.c_str(), 1);
    gpm::AppState state;
    state.model.name = "openai:test-model";
    state.model.preset = "custom";
    state.model.base_url = "http://127.0.0.1:1/v1";  // nothing listens: the request fails at once
    state.model.api_key_env = "GPM_UI_TEST_KEY";
    UiDriver ui(state);
    ui.Click("arc/predict");
    ui.WaitForJob();
    const gpm::ArcTaskResult* result = ui.Arc().ResultFor("corners");
    REQUIRE(result != nullptr);
    CHECK_FALSE(result->tests[0].completion.error.empty());  // connection refused, said so
    for (int i = 0; i < 3; ++i) ui.Frame();

    CHECK(gpm::SceneToJson(ui.wb->StateForSaving()).find(secret) == std::string::npos);
    CHECK(gpm::SceneToJson(ui.wb->State()).find("GPM_UI_TEST_KEY") != std::string::npos);  // the name is kept
    REQUIRE(ui.wb->Log().Size() >= 1);
    for (const auto& record : ui.wb->Log().Snapshot()) {
        CHECK(record.prompt.find(secret) == std::string::npos);
        for (const auto& c : record.completions) CHECK(c.error.find(secret) == std::string::npos);
    }
    CHECK(ui.wb->TextToDraw().find(secret) == std::string::npos);
    CHECK(ui.wb->Error().find(secret) == std::string::npos);
    unsetenv("GPM_UI_TEST_KEY");
}

TEST_CASE("a token budget made synchronous while its count runs waits for that count") {
    // A snapshot's first frames may start the count on a worker before the view is told
    // to be synchronous; the next Poll must then wait for it, not show "counting...".
    if (!gpm::AnyEncodingAvailable()) return gpm::test::Skip("a tokenizer encoding", gpm::TokenizerInstallHint());
    const gpm::ArcSource source = gpm::LoadArcSource(gpm::DemoArcDir(), "", "all");
    gpm::BudgetSettings settings;
    settings.format = "listing";
    settings.alphabet = gpm::Alphabet::Digits();
    settings.encoding = gpm::AvailableEncodings().front();
    settings.context = 300;
    gpm::TaskBudget budget;
    budget.Update(source.set.tasks, settings);  // on a worker
    budget.synchronous = true;
    budget.Poll();
    CHECK(budget.Ready());
    CHECK_FALSE(budget.Busy());
    CHECK(budget.Tokens(0).has_value());
}

TEST_CASE("with the token view on, the navigator counts each task's prompt and filters those over budget") {
    if (!gpm::AnyEncodingAvailable()) return gpm::test::Skip("a tokenizer encoding", gpm::TokenizerInstallHint());
    gpm::AppState state;
    gpm::ArcViewState arc;
    arc.tokens.show = true;
    gpm::SetArcState(state, arc);
    state.model.context = 300;  // the demo prompts take 174..254 p50k tokens
    state.model.reserve = 100;
    UiDriver ui(state);
    ui.wb->SetSynchronous(true);
    ui.Frame();
    const gpm::TaskBudget& budget = ui.Arc().Budget();
    REQUIRE(budget.Ready());
    CHECK(budget.Error().empty());
    const auto corners = budget.Tokens(static_cast<size_t>(0));
    REQUIRE(corners.has_value());
    CHECK(*corners == 254);  // the same count `gpm stats arc` gives
    CHECK(budget.OverCount() == 3);
    ui.Type("nav/filter", "over");
    CHECK(ui.Arc().FilteredTasks().size() == 3);

    // More room: nothing is over, without counting again.
    ui.wb->State().model.context = 4097;
    ui.Frame();
    CHECK(budget.OverCount() == 0);
    CHECK(ui.Arc().FilteredTasks().empty());
}

TEST_CASE("merge marks: dense cells are marked on the grids, spaced ones are not") {
    if (!gpm::AnyEncodingAvailable()) return gpm::test::Skip("a tokenizer encoding", gpm::TokenizerInstallHint());
    gpm::AppState state;
    gpm::ArcViewState arc;
    arc.tokens.show = true;
    arc.format = "dense";
    gpm::SetArcState(state, arc);
    UiDriver ui(state);
    ui.Frame();
    ui.Frame();
    const auto* marks = ui.Arc().CurrentMergeMarks();
    REQUIRE(marks != nullptr);
    const size_t grids = 2 * ui.Arc().SelectedTask()->train.size() + 1;  // every example, then the test input
    CHECK(marks->grids.size() == grids);
    CHECK(std::count(marks->grids[0].begin(), marks->grids[0].end(), 0) < static_cast<long>(marks->grids[0].size()));
    CHECK_FALSE(marks->explanation.empty());

    ui.Arc().State().format = "spaced";
    ui.Frame();
    ui.Frame();
    marks = ui.Arc().CurrentMergeMarks();
    REQUIRE(marks != nullptr);
    for (const auto& grid : marks->grids) CHECK(std::count(grid.begin(), grid.end(), 0) == static_cast<long>(grid.size()));
    CHECK(marks->explanation.empty());
}

TEST_CASE("alphabet editor: a preset, a random alphabet, and a file saved and loaded back") {
    UiDriver ui;
    CHECK(ui.Arc().ApplyAlphabetSpec("paper") == "");
    CHECK(ui.Arc().CurrentAlphabet().Token(9) == "Chromebook");
    CHECK(ui.Arc().CurrentPrompt().find("offence") != std::string::npos);

    const std::string path = std::string(GPM_BINARY_DIR) + "/ui-alphabet.json";
    CHECK(ui.Arc().SaveAlphabet(path) == "");
    CHECK(ui.Arc().ApplyAlphabetSpec("digits") == "");
    CHECK(ui.Arc().State().alphabet.empty());
    CHECK(ui.Arc().ApplyAlphabetSpec(path) == "");
    CHECK(ui.Arc().CurrentAlphabet().Token(0) == "offence");

    // A bad spec or file says why and keeps the alphabet.
    const std::string error = ui.Arc().ApplyAlphabetSpec("random:x");
    REQUIRE_FALSE(error.empty());
    CHECK(error.find("random:x") != std::string::npos);
    CHECK(ui.Arc().CurrentAlphabet().Token(0) == "offence");
    CHECK_FALSE(ui.Arc().ApplyAlphabetSpec(std::string(GPM_BINARY_DIR) + "/no-such-alphabet.txt").empty());
    CHECK(ui.Arc().CurrentAlphabet().Token(0) == "offence");

    // The Random button draws the same words from the same seed.
    ui.Click("inspector/alphabet_random");
    const std::vector<std::string> first = ui.Arc().CurrentAlphabet().Tokens();
    CHECK(first != gpm::Alphabet().Tokens());
    ui.Arc().ApplyAlphabetSpec("digits");
    ui.Click("inspector/alphabet_random");
    CHECK(ui.Arc().CurrentAlphabet().Tokens() == first);
}

TEST_CASE("alphabet editor: Browse opens the file browser at the typed file, and Choose loads it") {
    UiDriver ui({}, {1280, 1000});
    const std::string path = std::string(GPM_BINARY_DIR) + "/ui-browse-alphabet.json";
    CHECK(ui.Arc().ApplyAlphabetSpec("paper") == "");
    CHECK(ui.Arc().SaveAlphabet(path) == "");
    CHECK(ui.Arc().ApplyAlphabetSpec("digits") == "");
    ui.Type("inspector/alphabet_file", path);
    ui.Click("alphabet/browse");
    CHECK(ui.Shows("alphabet/browser/entry/ui-browse-alphabet.json"));  // listed in its folder
    CHECK(ui.Arc().CurrentAlphabet().Token(0) == "0");                   // nothing loaded yet
    ui.Click("alphabet/choose");
    CHECK(ui.Arc().CurrentAlphabet().Token(0) == "offence");
    CHECK_FALSE(ui.Shows("alphabet/choose"));  // the dialog closed
}

TEST_CASE("alphabet editor: a file that is not an alphabet is refused and the digits stay") {
    UiDriver ui;
    const std::string error = ui.Arc().ApplyAlphabetSpec(std::string(GPM_SOURCE_DIR) + "/assets/demo/arc/corners.json");
    CHECK_FALSE(error.empty());  // an ARC task, not an alphabet file: says so, keeps the digits
    CHECK(ui.Arc().State().alphabet.empty());
}

TEST_CASE("alphabet editor: a token holding the listing separator is refused by the format") {
    UiDriver ui;
    REQUIRE(ui.Arc().State().format == "listing");
    const auto file = std::filesystem::path(GPM_BINARY_DIR) / "test-scratch" / "comma_alphabet.txt";
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file) << "a\nb, c\nd\ne\nf\ng\nh\ni\nj\n";  // "b, c" holds the listing's ", "
    const std::string error = ui.Arc().ApplyAlphabetSpec(file.string());
    REQUIRE_FALSE(error.empty());
    CHECK(error.find("b, c") != std::string::npos);
    CHECK(ui.Arc().State().alphabet.empty());  // the digits stay
}

TEST_CASE("a tokenizer file in place of an encoding name counts the same") {
    const auto file = gpm::FindEncodingFile("p50k_base");
    if (!file) return gpm::test::Skip("the p50k_base encoding", gpm::TokenizerInstallHint());
    gpm::AppState state;
    gpm::ArcViewState arc;
    arc.tokens.show = true;
    arc.tokens.encoding = std::filesystem::absolute(*file).string();
    gpm::SetArcState(state, arc);
    UiDriver ui(state);
    ui.wb->SetSynchronous(true);
    ui.Frame();
    REQUIRE(ui.Arc().Budget().Ready());
    CHECK(ui.Arc().Budget().Tokens(0) == 254);  // corners, as with the name p50k_base

    ui.Arc().State().tokens.encoding = "/no/such/tokenizer.json";
    ui.Frame();
    CHECK_FALSE(ui.Arc().Budget().Error().empty());
}

TEST_CASE("in a small window a long task name ends in an ellipsis and its tooltip wraps inside the window") {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("gpm-long-names-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    const std::string id = "a_task_whose_file_name_is_much_longer_than_any_navigator_shows_in_a_small_window_"
                           "of_the_workbench_and_then_some_more_characters";
    std::filesystem::copy_file(gpm::testing::DemoDir() + "/corners.json", dir / (id + ".json"),
                               std::filesystem::copy_options::overwrite_existing);
    UiDriver ui({}, {640, 400});
    REQUIRE(ui.Arc().OpenTaskFolder(*ui.wb, dir.string(), "all").empty());
    ui.Frame();
    ui.IO().MousePos = ui.Where("nav/task/" + id);
    for (int i = 0; i < 3; ++i) ui.Frame();  // hovered long enough for the tooltip
    ImGuiWindow* tooltip = ImGui::FindWindowByName("##Tooltip_00");
    REQUIRE(tooltip);
    CHECK(tooltip->Active);
    CHECK(tooltip->Pos.x >= 0);
    CHECK(tooltip->Pos.x + tooltip->Size.x <= 640.0f);
    // Wrapped at about 32 characters of the font (widgets/tooltip.h), not one long line.
    CHECK(tooltip->Size.x <= ImGui::GetFontSize() * 32.0f + 2.0f * ImGui::GetStyle().WindowPadding.x + 1.0f);
    CHECK(tooltip->Size.y > 2.0f * ImGui::GetFontSize());

    CHECK(gpm::ui::FitText(id, 120.0f).find("\u2026") != std::string::npos);
    CHECK(ImGui::CalcTextSize(gpm::ui::FitText(id, 120.0f).c_str()).x <= 120.0f);
    CHECK(gpm::ui::FitText("short", 120.0f) == "short");
    CHECK(gpm::ui::FitText("one long first line of text\nok", 60.0f).find("\u2026\nok") != std::string::npos);
    std::filesystem::remove_all(dir);
}

TEST_CASE("a user without the npm cache finds the encodings in the folder setup fills for every user") {
    if (!std::filesystem::exists(std::string(gpm::kSystemEncodingsDir) + "/p50k_base.json"))
        return gpm::test::Skip("the encodings for every user", "run scripts/setup as root");
    const std::string empty = std::string(GPM_BINARY_DIR) + "/empty-cache-" + std::to_string(getpid());
    std::filesystem::create_directories(empty);
    const char* xdg = std::getenv("XDG_CACHE_HOME");
    const char* dir = std::getenv("GPM_TOKENIZER_DIR");
    const std::string saved_xdg = xdg ? xdg : "", saved_dir = dir ? dir : "";
    setenv("XDG_CACHE_HOME", empty.c_str(), 1);
    unsetenv("GPM_TOKENIZER_DIR");
    const auto file = gpm::FindEncodingFile("p50k_base");
    const std::vector<std::string> dirs = gpm::TokenizerSearchDirs();
    if (xdg) setenv("XDG_CACHE_HOME", saved_xdg.c_str(), 1);
    else unsetenv("XDG_CACHE_HOME");
    if (dir) setenv("GPM_TOKENIZER_DIR", saved_dir.c_str(), 1);
    std::filesystem::remove_all(empty);
    REQUIRE(file.has_value());
    CHECK(*file == std::string(gpm::kSystemEncodingsDir) + "/p50k_base.json");
    REQUIRE(dirs.size() == 2);
    CHECK(dirs.front().find(empty) == 0);  // the user's cache first
    CHECK(dirs.back() == gpm::kSystemEncodingsDir);
}

TEST_CASE("Open scene: Enter after a click on a folder opens the folder; on a scene file opens the scene") {
    // Before: only a double click opened a folder; Enter after a click did nothing.
    const auto root = std::filesystem::path(GPM_BINARY_DIR) / "test-scratch" / "enter-browser";
    std::filesystem::remove_all(root);
    std::filesystem::create_directories(root / "scenes");
    std::filesystem::copy_file(std::filesystem::path(GPM_SOURCE_DIR) / "assets/scenes/pcfg_small.json",
                               root / "scenes" / "pcfg.json");
    UiDriver ui;
    ui.Key('O', true);
    ui.Frame();
    gpm::widgets::FileBrowserState& browser = ui.wb->SceneBrowser();
    gpm::widgets::OpenFolder(browser, root.string());
    ui.Frame();
    ui.Click("scene/entry/scenes");
    ui.Key(gpm::keys::kEnter);
    CHECK(browser.folder == (root / "scenes").string());
    ui.Click("scene/entry/pcfg.json");
    ui.Key(gpm::keys::kEnter);
    ui.Frame();
    CHECK(ui.wb->ActiveView()->Name() == "pcfg");
    CHECK_FALSE(ui.Shows("scene/ok"));  // the dialog closed
}
