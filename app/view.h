#pragma once
// A view of the workbench (ARC, PCFG, sinusoids, ...): one object per view that draws
// its own navigator items, canvas, inspector and prompt pane and keeps its own state,
// saved in a scene under the view's name ("pcfg": {...}). It reaches the window only
// through ViewHost. Adding a view = one class and one line in app/views.cpp; the
// window, scenes and `gpm snapshot --view` pick it up (docs/ARCHITECTURE.md).
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/view_host.h"
#include "tasks/core/json_fields.h"

namespace gpm {

class View {
public:
    virtual ~View() = default;
    virtual std::string Name() const = 0;   // short word: "pcfg"
    virtual std::string Title() const = 0;  // shown in the navigator: "PCFG sequences"

    // Items under the view list in the navigator (tasks, runs, ...).
    virtual void DrawNavigator(ViewHost& host) = 0;
    virtual void DrawCanvas(ViewHost& host) = 0;
    virtual void DrawInspector(ViewHost& host) = 0;
    virtual void DrawPromptPane(ViewHost& host) = 0;

    // The view's part of a scene. Load throws InputError naming the field
    // (fields.Path(...)) and must leave the view unchanged when it does.
    virtual nlohmann::json SaveState() const = 0;
    virtual void LoadState(JsonFields& fields) = 0;

    // ViewHost::OpenView: shows `selection`, a part of the view's scene JSON (by
    // default read as LoadState reads a scene). Throws InputError, changing nothing.
    virtual void Select(ViewHost& host, const nlohmann::json& selection);

    // Runs what the scene asked to run on open (e.g. "predict": true).
    virtual void OnSceneOpened(ViewHost&) {}
    // Strings the next frame may draw that the font atlas must cover.
    virtual std::string TextToDraw() const { return ""; }
    // F5 in this view.
    virtual void Predict(ViewHost&) {}
    // Esc in this view: stops what the view is running, if anything.
    virtual void CancelRunning() {}
};

// One instance of every registered view, in navigator order.
std::vector<std::unique_ptr<View>> CreateViews();

}  // namespace gpm
