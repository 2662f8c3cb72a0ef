#pragma once
// What the ARC view saves in a scene's "arc" section: the selected task and test
// input, how the prompt is made (format, alphabet, example order) and what the view
// shows. Plain data with its JSON form; the view (arc_view.h) owns one.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/app_state.h"
#include "tasks/core/json_fields.h"

namespace gpm {

// The prompt pane's token view: the prompt drawn as the tokens of an encoding. The
// context length and the answer's room it counts against are the model's
// (ModelSettings::context, ::reserve).
struct TokenViewSettings {
    bool show = false;
    std::string encoding = "p50k_base";  // text-davinci-003's
};

// One train pair's place in the prompt.
struct ExampleSlot {
    int index = 0;         // which train pair of the task
    bool included = true;  // goes into the prompt
    bool operator==(const ExampleSlot&) const = default;
};

struct ArcViewState {
    std::string task;     // selected task id; "" = the first task
    int test_index = 0;   // which test input the prompt asks about
    std::string format = "listing";
    std::vector<std::string> alphabet;  // symbol -> token; empty = digits
    std::vector<ExampleSlot> order;  // empty = every train pair in file order
    bool show_truth = false;  // the expected output stays hidden until asked for
    bool show_confidence = true;  // veil unsure cells when the answer has logprobs
    std::string filter;       // navigator filter text
    bool predict = false;     // run the model when the scene opens (scenes, snapshots)
    // The stored run whose results the navigator marks and counts ("" = none); read
    // from the experiment store when the view first runs with a host.
    std::string run;
    TokenViewSettings tokens;  // the prompt pane's token view
};

nlohmann::json ArcStateToJson(const ArcViewState& state);
// Throws InputError naming the field (fields.Path(...)); checks the section alone,
// not against the loaded tasks (ArcView::LoadState does that).
ArcViewState ArcStateFromJson(JsonFields& fields);

// A scene's ARC section as data, and back (the CLI and tests edit scenes this way).
ArcViewState ArcStateOf(const AppState& scene);
void SetArcState(AppState& scene, const ArcViewState& state);

}  // namespace gpm
