#pragma once
// The workbench window's shell (docs/ARCHITECTURE.md, "Layers"): the application
// state, the views, the model panel, the request log, the experiment store, scenes
// and sessions, and Frame(), which draws the whole window: a navigator (the view list,
// then the active view's items), the view's canvas over its prompt pane, and its
// inspector, separated by splitters, with a menu bar and a status bar. It knows no
// view by name: every view is a View (app/view.h) reached through ViewHost.
#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/app_state.h"
#include "app/models/model_factory.h"
#include "app/models/request_log.h"
#include "app/panels/batch_import.h"
#include "app/panels/panel_state.h"
#include "app/store/experiment_store.h"
#include "app/view.h"
#include "widgets/file_browser.h"
#include "app/view_host.h"
#include "render/backend.h"
#include "tasks/model/model.h"

namespace gpm {

// File > Export view as PNG: the file, and the size when it is not the window's.
struct PngExport {
    std::string path;
    std::optional<render::Size> size;
};
// The sides Export view as PNG accepts at a chosen size.
inline constexpr int kMinExportSide = 64, kMaxExportSide = 8192;

class Workbench : public ViewHost {
public:
    // Throws InputError when a view refuses its part of the scene (a task that is not
    // loaded, say). With `refused` (sessions), such a view starts afresh instead and
    // the message goes there.
    Workbench(AppState state, ViewCatalog views, WorkbenchFonts fonts = {}, std::string* refused = nullptr);
    ~Workbench();

    // ---- state
    AppState& State() { return m_state; }
    const AppState& State() const { return m_state; }
    const WorkbenchFonts& Fonts() const override { return m_fonts; }
    // The atlas is rebuilt when new characters appear; its fonts change with it.
    void SetFonts(WorkbenchFonts fonts) { m_fonts = fonts; }

    // The state with every view's part filled in: what "Save scene as" writes.
    AppState StateForSaving() const;
    // The same for a session: it restores what was shown and does not re-run models
    // (every view's "predict" is cleared).
    AppState StateForSession() const;
    const std::vector<std::unique_ptr<View>>& Views() const { return m_views; }
    // The view shown (the first one if the state names none that exists).
    View* ActiveView() const;
    BatchImportDialog& BatchImport() { return m_batch_import; }  // File > Import batch results
    widgets::FileBrowserState& SceneBrowser() { return m_scene_browser; }  // File > Open scene, for tests
    // The view named `name`, or nullptr.
    View* FindView(const std::string& name) const;

    // Replaces the state with a scene's. On error keeps the current state and returns
    // the message (the GUI shows it).
    std::string ApplyScene(const AppState& scene);
    // Loads a scene file and applies it; on error keeps the state and shows why.
    void OpenSceneFile(const std::string& path);
    // Writes the state to `path` atomically; reports success or failure in the UI.
    void SaveSceneAs(const std::string& path);
    std::string session_path;  // Ctrl+S writes here ("" = saving sessions is off)
    bool quit_requested = false;

    // ---- exports from the File menu; outputs never replace a file or the store
    // Asks for the next frame in a PNG file: as drawn at the window's size, or drawn
    // anew at `size` as `gpm snapshot --size` draws it (the host captures it:
    // TakePngExport); returns why not ("" = asked).
    std::string RequestPngExport(const std::string& path, std::optional<render::Size> size = std::nullopt);
    void OpenPngExportDialog() { m_png_popup = true; }  // File > Export view as PNG...
    // For the host, after drawing a frame: what to capture, once a frame without the
    // export dialog was drawn.
    bool TakePngExport(PngExport* png);
    void FinishPngExport(const std::string& path, const std::string& error);
    // Writes the results of the active view's shown run (jsonl or csv, by the file's
    // extension); returns why not ("" = written, said in the status line).
    std::string ExportRunResults(const std::string& path);

    // Snapshots: every view finishes its background computations before a frame.
    void SetSynchronous(bool on);

    // ---- ViewHost: the model panel's model, the store, messages
    std::unique_ptr<Model> CreateModel(std::string* error) const override;
    ModelSpec CurrentModelSpec() const override;
    const ModelSettings& PanelModel() const override { return m_state.model; }
    void SetContextLength(int tokens) override { m_state.model.context = std::max(1, tokens); }
    void DrawModelPanel() override;
    RequestLog& Log() { return *m_log; }
    std::shared_ptr<RequestLog> SharedLog() const override { return m_log; }
    std::vector<std::string> ModelNames() const override;
    // The experiment store, opened on first use ($GPM_STORE or the default path);
    // nullptr with the error shown when it cannot be opened.
    ExperimentStore* Store() override;
    void OpenView(const std::string& name, const nlohmann::json& selection) override;
    void OpenBatchImport(const std::string& run_id) override { m_batch_import.Open(run_id); }
    void SetDataSource(const std::string& dir, const std::string& split, const std::string& label) override;
    // File > Open task folder: the view that shows tasks opens `dir`; "" = done.
    std::string OpenTaskFolder(const std::string& dir, const std::string& split);
    void SetError(std::string message) override { m_error = std::move(message); }
    const std::string& Error() const { return m_error; }
    void ClearError() { m_error.clear(); }
    void SetStatus(std::string message) override { m_status = std::move(message); }
    const std::string& Status() const { return m_status; }

    // What the shell's panels keep between frames (app/panels/panel_state.h).
    PanelState& Panels() { return m_panels; }

    // Every string the next frame may draw that the font atlas must cover.
    std::string TextToDraw() const;

    // One frame of the whole window.
    void Frame();

private:
    // Loads every view's part of `state` into new view objects; throws InputError.
    std::vector<std::unique_ptr<View>> LoadViews(const AppState& state, std::string* refused = nullptr) const;
    void HandleShortcuts();
    void DrawMenuBar();
    void DrawPopups();
    void DrawPngSizeChoice();
    void DrawStatusBar();
    void CancelAll();
    bool AnyBusy() const;

    std::string m_path_input;  // the path typed in the open/save popups
    bool m_open_popup = false, m_save_popup = false, m_help_popup = false, m_about_popup = false;
    bool m_png_popup = false, m_results_popup = false, m_folder_popup = false;
    std::string m_folder_split = "all";
    widgets::FileBrowserState m_browser;        // File > Open task folder
    widgets::FileBrowserState m_scene_browser;  // File > Open scene, Save scene as
    PngExport m_png_due;  // the export asked for (path "" = none), captured after the next frame
    int m_png_frames = 0;
    bool m_png_at_size = false;               // the dialog's choice: drawn anew at m_png_size
    render::Size m_png_size{1920, 1080};

    AppState m_state;
    ViewCatalog m_catalog;
    std::vector<std::unique_ptr<View>> m_views;
    WorkbenchFonts m_fonts;
    std::string m_error, m_status;
    std::unique_ptr<ExperimentStore> m_store;
    // After the store: its job uses the store, so it ends (is destroyed) first.
    BatchImportDialog m_batch_import;  // File > Import batch results
    std::shared_ptr<RequestLog> m_log = std::make_shared<RequestLog>();
    PanelState m_panels;
    bool m_synchronous = false;
};

}  // namespace gpm
