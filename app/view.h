#pragma once
// A view of the workbench besides ARC (PCFG, sinusoids, ...): one object per view that
// draws its own canvas, inspector and prompt pane and keeps its own state, saved in a
// scene under the view's name ("pcfg": {...}). Adding a view = one class and one line
// in app/views.cpp; the window, scenes and `gpm snapshot --view` pick it up.
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tasks/core/json_fields.h"

namespace gpm {

class Workbench;

class View {
public:
    virtual ~View() = default;
    virtual std::string Name() const = 0;   // short word: "pcfg"
    virtual std::string Title() const = 0;  // shown in the navigator: "PCFG sequences"

    // Items under the view list in the navigator (tasks, runs, ...).
    virtual void DrawNavigator(Workbench& wb) = 0;
    virtual void DrawCanvas(Workbench& wb) = 0;
    virtual void DrawInspector(Workbench& wb) = 0;
    virtual void DrawPromptPane(Workbench& wb) = 0;

    // The view's part of a scene. Load throws InputError naming the field
    // (fields.Path(...)) and must leave the view unchanged when it does.
    virtual nlohmann::json SaveState() const = 0;
    virtual void LoadState(JsonFields& fields) = 0;

    // Runs what the scene asked to run on open (e.g. "predict": true).
    virtual void OnSceneOpened(Workbench&) {}
    // Strings the next frame may draw that the font atlas must cover.
    virtual std::string TextToDraw() const { return ""; }
    // F5 in this view.
    virtual void Predict(Workbench&) {}
    // Esc in this view: stops what the view is running, if anything.
    virtual void CancelRunning() {}
};

// One instance of every registered view, in navigator order.
std::vector<std::unique_ptr<View>> CreateViews();

}  // namespace gpm
