// Sections: construction and scenes | models | store and messages | text the fonts
// must cover. The frame itself is in workbench_frame.cpp.
#include "app/workbench.h"

#include <filesystem>

#include "app/cli/output_guard.h"
#include "app/store/atomic_file.h"
#include "app/store/run_export.h"

#include <algorithm>

#include "app/models/panel_server_config.h"
#include "app/panels/panels.h"
#include "app/scene.h"
#include "tasks/core/error.h"
#include "tasks/model/builtin_models.h"

namespace gpm {

// ---- construction and scenes ---------------------------------------------------------

Workbench::Workbench(AppState state, ViewCatalog views, WorkbenchFonts fonts, std::string* refused)
    : m_catalog(std::move(views)), m_fonts(fonts) {
    m_views = LoadViews(state, refused);
    m_state = std::move(state);
    for (auto& view : m_views) view->OnSceneOpened(*this);
}

Workbench::~Workbench() {
    // Views may run sweeps into the store: they stop (and join) before it closes.
    m_views.clear();
}

std::vector<std::unique_ptr<View>> Workbench::LoadViews(const AppState& state, std::string* refused) const {
    std::vector<std::unique_ptr<View>> views = m_catalog.create();
    for (auto& view : views) {
        view->SetSynchronous(m_synchronous);
        auto it = state.views.find(view->Name());
        if (it == state.views.end()) continue;
        try {
            JsonFields fields(it->second, state.origin + ": " + view->Name());
            view->LoadState(fields);
            fields.RejectUnknown();
        } catch (const InputError& e) {
            if (!refused) throw;
            *refused += (refused->empty() ? "" : "; ") + std::string(e.what());
            // LoadState leaves a view unchanged when it throws: it is still a fresh one.
        }
    }
    return views;
}

void Workbench::OpenView(const std::string& name, const nlohmann::json& selection) {
    View* view = FindView(name);
    if (!view) return SetError("no view \"" + name + "\" (views: " + ViewNameList() + ")");
    try {
        view->Select(*this, selection);
        m_state.view = name;
    } catch (const InputError& e) {
        SetError(e.what());
    }
}

View* Workbench::FindView(const std::string& name) const {
    for (const auto& view : m_views)
        if (view->Name() == name) return view.get();
    return nullptr;
}

View* Workbench::ActiveView() const {
    if (View* view = FindView(m_state.view)) return view;
    return m_views.empty() ? nullptr : m_views.front().get();
}

AppState Workbench::StateForSaving() const {
    AppState s = m_state;
    for (const auto& view : m_views) s.views[view->Name()] = view->SaveState();
    return s;
}

AppState Workbench::StateForSession() const {
    AppState s = StateForSaving();
    for (auto& [name, json] : s.views)
        if (json.is_object() && json.contains("predict")) json["predict"] = false;
    return s;
}

void Workbench::SetSynchronous(bool on) {
    m_synchronous = on;
    for (auto& view : m_views) view->SetSynchronous(on);
}

bool Workbench::AnyBusy() const {
    return std::any_of(m_views.begin(), m_views.end(), [](const auto& view) { return view->Busy(); });
}

void Workbench::CancelAll() {
    for (auto& view : m_views) view->CancelRunning();
    m_batch_import.Cancel();
}

std::string Workbench::ApplyScene(const AppState& scene) {
    if (AnyBusy()) return std::string("a job is running: cancel it before opening a scene");
    std::vector<std::unique_ptr<View>> views;
    try {
        views = LoadViews(scene);
    } catch (const InputError& e) {
        return std::string(e.what());
    }
    m_views = std::move(views);
    m_state = scene;
    for (auto& view : m_views) view->OnSceneOpened(*this);
    return "";
}

void Workbench::OpenSceneFile(const std::string& path) {
    try {
        const AppState scene = LoadSceneFile(path);
        if (const std::string error = ApplyScene(scene); !error.empty()) SetError(path + ": " + error);
        else SetStatus("opened " + path);
    } catch (const std::exception& e) {
        SetError(e.what());
    }
}

void Workbench::SaveSceneAs(const std::string& path) {
    try {
        SaveSceneFile(path, StateForSaving());
        SetStatus("saved " + path);
    } catch (const std::exception& e) {
        SetError(e.what());
    }
}

// ---- models ----------------------------------------------------------------------------

void Workbench::DrawModelPanel() { DrawModelSettings(*this); }

std::vector<std::string> Workbench::ModelNames() const {
    std::vector<std::string> names = KnownModelNames();
    if (std::find(names.begin(), names.end(), m_state.model.name) == names.end()) names.push_back(m_state.model.name);
    return names;
}

ModelSpec Workbench::CurrentModelSpec() const { return PanelModelSpec(m_state.model); }

std::unique_ptr<Model> Workbench::CreateModel(std::string* error) const {
    auto model = gpm::CreateModel(CurrentModelSpec(), error);
    if (!model) return nullptr;
    return std::make_unique<LoggedModel>(std::move(model), m_log);
}

// ---- store and messages ------------------------------------------------------------------

ExperimentStore* Workbench::Store() {
    if (m_store) return m_store.get();
    try {
        m_store = std::make_unique<ExperimentStore>(ResolveStorePath(""));
    } catch (const std::exception& e) {
        SetError(std::string("cannot open the experiment store: ") + e.what() + " (set $GPM_STORE to another file)");
    }
    return m_store.get();
}

// ---- exports ------------------------------------------------------------------------------

namespace {
// Exports never replace anything: not the store, not a scene, not an earlier export.
std::string RefuseOutput(const std::string& path, ExperimentStore* store) {
    if (path.empty()) return "type a file name first";
    std::error_code ec;
    if (std::filesystem::exists(path, ec)) return path + " exists: choose another name (exports never replace a file)";
    return OutputConflict("export", path, {.store = store ? store->Path() : ""});
}

bool EndsWith(const std::string& s, const std::string& end) {
    return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}
}  // namespace

std::string Workbench::RequestPngExport(const std::string& path, std::optional<render::Size> size) {
    if (!EndsWith(path, ".png")) return path + ": the file name must end in .png";
    if (size && (size->width < kMinExportSide || size->height < kMinExportSide || size->width > kMaxExportSide ||
                 size->height > kMaxExportSide))
        return "the size " + std::to_string(size->width) + " x " + std::to_string(size->height) + ": each side must be " +
               std::to_string(kMinExportSide) + ".." + std::to_string(kMaxExportSide) + " pixels";
    if (std::string refused = RefuseOutput(path, m_store.get()); !refused.empty()) return refused;
    m_png_due = {path, size};
    m_png_frames = 0;
    return "";
}

bool Workbench::TakePngExport(PngExport* png) {
    // The frame that closed the dialog still shows it: the next one is the view.
    if (m_png_due.path.empty() || ++m_png_frames < 2) return false;
    *png = m_png_due;
    m_png_due = {};
    return true;
}

void Workbench::FinishPngExport(const std::string& path, const std::string& error) {
    if (!error.empty()) return SetError("could not export the view: " + error);
    const View* view = ActiveView();
    SetStatus("exported " + (view ? view->Title() : std::string("the view")) + " to " + path);
}

std::string Workbench::ExportRunResults(const std::string& path) {
    const View* view = ActiveView();
    const std::string run_id = view ? view->ShownRunId() : "";
    if (run_id.empty()) return "this view shows no stored run: run or choose one first";
    const std::string format = EndsWith(path, ".csv") ? "csv" : EndsWith(path, ".jsonl") ? "jsonl" : "";
    if (format.empty()) return path + ": the file name must end in .jsonl or .csv";
    ExperimentStore* store = Store();
    if (!store) return "no experiment store";
    if (std::string refused = RefuseOutput(path, store); !refused.empty()) return refused;
    try {
        const std::optional<RunRecord> run = store->FindRun(run_id);
        if (!run) return "run " + run_id + " is no longer in " + store->Path();
        const std::vector<ResultRecord> results = store->Results(run->id);
        WriteFileAtomically(path, FormatRunResults(*run, results, format));
        SetStatus("run " + run->id + ": " + std::to_string(results.size()) + " results written to " + path);
        return "";
    } catch (const std::exception& e) {
        return std::string(e.what());
    }
}

// ---- task folders ---------------------------------------------------------------------------

void Workbench::SetDataSource(const std::string& dir, const std::string& split, const std::string& label) {
    m_state.data.arc_dir = dir;
    m_state.data.split = split;
    m_catalog.data_label = label;
    auto& recent = m_state.data.recent;
    recent.erase(std::remove(recent.begin(), recent.end(), dir), recent.end());
    recent.insert(recent.begin(), dir);
    constexpr size_t kRecent = 8;
    if (recent.size() > kRecent) recent.resize(kRecent);
}

std::string Workbench::OpenTaskFolder(const std::string& dir, const std::string& split) {
    if (dir.empty()) return "choose a folder or an ARC task file first";
    // The view that shows tasks: the active one if it does, else the first that does.
    std::string refused;
    std::vector<View*> order;
    if (View* active = ActiveView()) order.push_back(active);
    for (const auto& view : m_views) order.push_back(view.get());
    for (View* view : order) {
        refused = view->OpenTaskFolder(*this, dir, split);
        if (refused != "no tasks here") {
            if (refused.empty()) m_state.view = view->Name();
            return refused;
        }
    }
    return "no view shows task folders";
}

// ---- text the fonts must cover -------------------------------------------------------------

std::string Workbench::TextToDraw() const {
    std::string text = m_error + m_status;
    if (const View* view = ActiveView()) text += view->TextToDraw();
    return text;
}

}  // namespace gpm
