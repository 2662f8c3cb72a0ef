// Every view marks a result stale, and names what made it, when the user changed the
// model or a setting since (the PCFG, completion and improve views; the ARC view has
// its own tests in test_arc_results_ui.cpp). F5 makes a fresh result.
#include <doctest/doctest.h>

#include <chrono>
#include <string>
#include <thread>

#include "app/scene.h"
#include "app/ui/keys.h"
#include "app/views/complete_common.h"
#include "app/views/complete_sinusoid.h"
#include "app/views/complete_sinusoid_sweep.h"
#include "app/views/improve/improve_view.h"
#include "app/views/pcfg_view.h"
#include "app/views/result_origin.h"
#include "tests/ui/ui_driver.h"

using gpm::testing::UiDriver;

namespace {

template <typename V>
V* Find(UiDriver& ui, const std::string& name) {
    auto* view = dynamic_cast<V*>(ui.wb->FindView(name));
    REQUIRE(view);
    return view;
}

gpm::AppState ViewState(const std::string& view, nlohmann::json section = nlohmann::json::object()) {
    gpm::AppState s;
    s.view = view;
    s.layout.prompt_height = 320;
    if (!section.empty()) s.views[view] = std::move(section);
    return s;
}

}  // namespace

TEST_CASE("the words of a stale mark: which model, which server, which settings") {
    CHECK(gpm::ModelDifference({"builtin:ngram"}, {"builtin:ngram"}).empty());
    CHECK(gpm::ModelDifference({"builtin:ngram"}, {"builtin:identity"}) == "from builtin:ngram, not builtin:identity");
    CHECK(gpm::ModelDifference({"openai:llama", "http://a/v1"}, {"openai:llama", "http://b/v1"}) ==
          "from openai:llama at http://a/v1, not at http://b/v1");
    gpm::CompletionSettings made, now;
    CHECK(gpm::complete_ui::SettingsDifference(made, now).empty());
    now.temperature = 0.7;
    now.dtw.band = 4;
    CHECK(gpm::complete_ui::SettingsDifference(made, now) == "ran with temperature 0 (now 0.7), DTW band none (now 4)");
}

TEST_CASE("pcfg view: after switching the panel's model the answer keeps its model's name, marked stale") {
    gpm::AppState state = ViewState("pcfg");
    state.model.name = "builtin:identity";
    UiDriver ui(state);
    auto* view = Find<gpm::PcfgView>(ui, "pcfg");
    ui.Click("pcfg/predict");
    REQUIRE(view->Result().has_value());
    CHECK(view->StaleReason(*ui.wb).empty());
    CHECK_FALSE(ui.Shows("pcfg/stale"));

    ui.wb->State().model.name = "builtin:ngram";
    CHECK(ui.Shows("pcfg/stale"));
    CHECK(view->StaleReason(*ui.wb) == "from builtin:identity, not builtin:ngram");

    ui.Key(gpm::keys::kF5);
    CHECK(view->StaleReason(*ui.wb).empty());
    CHECK_FALSE(ui.Shows("pcfg/stale"));
}

TEST_CASE("sinusoid view: trials run with 11 trials are stale once the inspector says 12") {
    UiDriver ui(ViewState("sinusoid"), {1280, 1000});
    auto* view = Find<gpm::SinusoidView>(ui, "sinusoid");
    ui.Click("sinusoid/run");
    REQUIRE(view->Trials().size() == 11);
    CHECK_FALSE(ui.Shows("sinusoid/stale"));

    ui.Increment("trials");
    CHECK(view->StaleReason(*ui.wb) == "ran with trials 11 (now 12)");
    CHECK(ui.Shows("sinusoid/stale"));
    CHECK(view->Trials().size() == 11);  // kept, and named for what they are

    ui.Key(gpm::keys::kF5);
    CHECK(view->Trials().size() == 12);
    CHECK(view->StaleReason(*ui.wb).empty());
    CHECK_FALSE(ui.Shows("sinusoid/stale"));
}

TEST_CASE("sinusoid sweep: cells of a sweep are stale once the trials a cell change") {
    UiDriver ui(ViewState("sinusoid-sweep", {{"periods", {2, 4}}, {"models", {"builtin:sinefit"}}, {"trials", 2}}),
                {1280, 1000});
    auto* view = Find<gpm::SinusoidSweepView>(ui, "sinusoid-sweep");
    view->Start(*ui.wb, true);
    REQUIRE(view->Cells().size() == 2);
    CHECK(view->StaleReason(*ui.wb).empty());
    CHECK_FALSE(ui.Shows("sweep/stale"));
    ui.Increment("trials");
    CHECK(view->StaleReason(*ui.wb) == "ran with trials 2 (now 3)");
    CHECK(ui.Shows("sweep/stale"));
}

TEST_CASE("improve views: the run shown is marked when the inspector would run other settings") {
    gpm::testing::FreshStore("stale_improve");
    gpm::AppState state = ViewState("grid", {{"random_episodes", 2}, {"episodes", 2}});
    state.model.name = "builtin:nearest";
    UiDriver ui(state, {1280, 1000});
    auto* view = Find<gpm::ImproveView>(ui, "grid");
    ui.Click("grid/start");
    ui.FramesWhile([&] { return view->Running(); });
    REQUIRE(view->Run().has_value());
    REQUIRE_FALSE(view->Running());
    CHECK(view->StaleReason(*ui.wb).empty());
    CHECK_FALSE(ui.Shows("grid/stale"));

    ui.Increment("model episodes");
    CHECK(view->StaleReason(*ui.wb) == "ran with episodes 2 (now 3)");
    CHECK(ui.Shows("grid/stale"));
}

TEST_CASE("the status bar names the model of a view that chooses its own") {
    gpm::AppState state = ViewState("sinusoid");
    state.model.name = "builtin:identity";
    UiDriver ui(state);
    CHECK(ui.wb->ActiveView()->OwnModel() == "builtin:sinefit");
    ui.wb->State().view = "pcfg";
    ui.Frame();
    CHECK(ui.wb->ActiveView()->OwnModel().empty());  // the panel's model, builtin:identity
}

