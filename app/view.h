#pragma once
// A view of the workbench (ARC, PCFG, sinusoids, ...): one object per view that draws
// its own navigator items, canvas, inspector and prompt pane and keeps its own state,
// saved in a scene under the view's name ("pcfg": {...}). It reaches the window only
// through ViewHost. Adding a view = one class and one line in app/views.cpp; the
// window, scenes and `gpm snapshot --view` pick it up (docs/ARCHITECTURE.md).
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/view_host.h"
#include "tasks/core/json_fields.h"

namespace gpm {

struct ArcSource;

// A key and what it does, for the F1 dialog.
struct Shortcut {
    std::string keys;
    std::string action;
};

// A view's running job, for the status bar.
struct ViewProgress {
    float fraction = 0.0f;
    std::string label;
};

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

    // Runs what the scene asked to run on open ("predict": true, by convention the
    // key every view uses; a saved session clears it: Workbench::StateForSession).
    virtual void OnSceneOpened(ViewHost&) {}
    // Every frame, for every view, shown or not: picks up what background work
    // finished (a sweep goes on while another view is shown).
    virtual void Tick(ViewHost&) {}
    // Keys of this view while it is shown; `typing` when a text field has the
    // keyboard (plain keys belong to it then).
    virtual void HandleShortcuts(ViewHost&, bool /*typing*/) {}
    // The view's own items in the Run menu, between Predict and Cancel.
    virtual void DrawRunMenu(ViewHost&) {}
    // Opens a folder of tasks (File > Open task folder); returns why not, or
    // "no tasks here" from views that show none (the default).
    virtual std::string OpenTaskFolder(ViewHost&, const std::string&, const std::string&) { return "no tasks here"; }
    // The stored run whose results the view shows ("" = none): File > Export run
    // results writes it.
    virtual std::string ShownRunId() const { return ""; }
    // Shows a stored run (after File > Import batch results); "" or why not. The
    // default shows nothing and says where to look.
    virtual std::string ShowStoredRun(ViewHost&, const std::string& id) {
        return "run " + id + " is stored: its view's run list shows it";
    }
    // The Edit menu's items (undo, redo of the view's edits); none by default.
    virtual void DrawEditMenu(ViewHost&) {}
    // The view's keys, listed first in the F1 dialog.
    virtual std::vector<Shortcut> Shortcuts() const { return {{"F5, Ctrl+Enter", "predict"}}; }
    // A job the status bar shows while it runs.
    virtual std::optional<ViewProgress> Progress() const { return std::nullopt; }
    // Something runs that opening a scene would drop.
    virtual bool Busy() const { return false; }
    // Snapshots: background computations finish before a frame is drawn.
    virtual void SetSynchronous(bool) {}
    // The model the view runs, for the status bar, when it is not the model panel's
    // ("" = the panel's): the completion views and the improve views choose their own.
    virtual std::string OwnModel() const { return ""; }
    // What data the view shows, for the status bar ("demo tasks"); "" = nothing loaded.
    virtual std::string DataLabel() const { return ""; }
    // Strings the next frame may draw that the font atlas must cover.
    virtual std::string TextToDraw() const { return ""; }
    // F5 in this view.
    virtual void Predict(ViewHost&) {}
    // Esc in this view: stops what the view is running, if anything.
    virtual void CancelRunning() {}
};

// The views a window shows, made afresh for every scene it opens, and the label of
// the data they were opened on (the status bar's right side).
struct ViewCatalog {
    std::function<std::vector<std::unique_ptr<View>>()> create;
    std::string data_label;
};

// One instance of every registered view, in navigator order (app/views.cpp), over
// `arc` (null: views made only to check a scene's sections or list their names).
std::vector<std::unique_ptr<View>> CreateViews(std::shared_ptr<const ArcSource> arc = nullptr);
// The registered views over the ARC tasks of `arc` (shared: batch export loads them once).
ViewCatalog RegisteredViews(ArcSource arc);
ViewCatalog RegisteredViews(std::shared_ptr<const ArcSource> arc);

}  // namespace gpm
