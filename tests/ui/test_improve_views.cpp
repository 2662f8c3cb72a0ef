// The sequence-improvement views driven offscreen: a drag in the context list
// reorders the prompt shown at once; a run started by Step is paused and advances
// one environment step per Step; scene fields are refused naming the field.
#include <doctest/doctest.h>

#include <chrono>
#include <string>
#include <thread>

#include "app/scene.h"
#include "app/views/improve/improve_view.h"
#include "tasks/core/error.h"
#include "tests/ui/ui_driver.h"

using gpm::testing::UiDriver;

namespace {

gpm::ImproveView* Find(UiDriver& ui, const std::string& name) {
    for (const auto& view : ui.wb->Views())
        if (view->Name() == name) return dynamic_cast<gpm::ImproveView*>(view.get());
    return nullptr;
}

gpm::AppState State(const std::string& view, nlohmann::json section) {
    gpm::AppState s;
    s.view = view;
    s.model.name = "builtin:nearest";
    s.layout.prompt_height = 320;
    s.views[view] = std::move(section);
    return s;
}

// The prompt's lines without the query (the last line).
std::vector<std::string> ContextLines(const std::string& prompt) {
    std::vector<std::string> lines;
    size_t start = 0;
    for (size_t end; (end = prompt.find('\n', start)) != std::string::npos; start = end + 1)
        lines.push_back(prompt.substr(start, end - start));
    return lines;
}

}  // namespace

TEST_CASE("improve views: registered under their scene names") {
    for (const char* name : {"cartpole", "grid", "marker"})
        CHECK(std::find(gpm::ViewNames().begin(), gpm::ViewNames().end(), name) != gpm::ViewNames().end());
}

TEST_CASE("improve views: dragging a context entry moves its line in the prompt shown") {
    UiDriver ui(State("marker", {{"run", true}, {"episodes", 2}, {"trials", 1}, {"budget", 8192}}));
    gpm::ImproveView* view = Find(ui, "marker");
    REQUIRE(view);
    REQUIRE(view->Run().has_value());
    ui.Frame();
    const std::vector<std::string> before = ContextLines(view->Prompt());
    const std::vector<int> layout = view->PromptLayout();
    REQUIRE(before.size() >= 3);
    REQUIRE(layout.size() == before.size());
    // Drag row 0 onto row 2.
    ui.Drag("context/entry/0", "context/entry/2");
    const std::vector<std::string> after = ContextLines(view->Prompt());
    REQUIRE(after.size() == before.size());
    CHECK(after != before);
    // The first line went to the third place; the two after it moved up.
    CHECK(after[0] == before[1]);
    CHECK(after[1] == before[2]);
    CHECK(after[2] == before[0]);
    CHECK(view->PromptLayout()[2] == layout[0]);
}

TEST_CASE("improve views: Step starts a run paused, each Step is one environment step, Stop cancels") {
    const std::string store = gpm::testing::FreshStore("improve_views_step");
    UiDriver ui(State("cartpole", {{"random_episodes", 3}, {"episodes", 3}}));
    gpm::ImproveView* view = Find(ui, "cartpole");
    REQUIRE(view);
    const auto wait_steps = [&](int n) {
        ui.FramesWhile([&] { return view->StepsSeen() < n; });
        // Give an extra step the chance to show, were the worker not paused.
        for (int i = 0; i < 20; ++i) {
            ui.Frame();
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
    };
    ui.Click("cartpole/step");
    REQUIRE(view->Running());
    CHECK(view->Paused());
    wait_steps(1);
    CHECK(view->StepsSeen() == 1);
    ui.Click("cartpole/step");
    wait_steps(2);
    CHECK(view->StepsSeen() == 2);
    ui.Click("cartpole/step");
    ui.Click("cartpole/step");
    wait_steps(4);
    CHECK(view->StepsSeen() == 4);
    CHECK(view->Paused());
    ui.Click("cartpole/stop");
    ui.FramesWhile([&] { return view->Running(); });
    CHECK_FALSE(view->Running());
    REQUIRE(view->Run().has_value());
    CHECK(view->Run()->status == gpm::kRunCancelled);
    CHECK(view->Run()->stored);
}

TEST_CASE("improve views: a started run stores every episode") {
    gpm::testing::FreshStore("improve_views_start");
    UiDriver ui(State("grid", {{"random_episodes", 2}, {"episodes", 2}}));
    gpm::ImproveView* view = Find(ui, "grid");
    REQUIRE(view);
    ui.Click("grid/start");
    ui.FramesWhile([&] { return view->Running(); });
    REQUIRE(view->Run().has_value());
    CHECK(view->Run()->status == gpm::kRunFinished);
    CHECK(view->Run()->episodes[0].size() == 4);
    gpm::ExperimentStore store(std::getenv("GPM_STORE"));
    CHECK(store.Results(view->Run()->run.run.id).size() == 4);
}

TEST_CASE("improve views: bad scene fields are refused naming the field, leaving the view unchanged") {
    UiDriver ui(State("cartpole", {{"episodes", 7}}));
    gpm::ImproveView* view = Find(ui, "cartpole");
    REQUIRE(view);
    REQUIRE(view->Params().episodes == 7);
    const std::pair<nlohmann::json, const char*> bad[] = {
        {{{"ordering", "sideways"}}, "cartpole.ordering"},
        {{{"trials", 0}}, "cartpole.trials"},
        {{{"trials", 2}, {"trial", 5}}, "cartpole.trial"},
        {{{"target", "high"}}, "cartpole.target"},
        {{{"compare", {"random"}}}, "cartpole.compare"},
        {{{"model", "gpt"}}, "cartpole.model"},
        {{{"episodes", 3}, {"frame", -4}}, "cartpole.frame"},
    };
    for (const auto& [json, field] : bad) {
        CAPTURE(json.dump());
        gpm::JsonFields fields(json, "scene: cartpole");
        try {
            view->LoadState(fields);
            FAIL("accepted");
        } catch (const gpm::InputError& e) {
            CHECK(std::string(e.what()).find(field) != std::string::npos);
        }
        CHECK(view->Params().episodes == 7);
    }
}
