#pragma once
// What a view may ask of the window around it (docs/ARCHITECTURE.md, "Views"): the
// model of the model panel (with its context length), the experiment store, the
// fonts, the status line and error bar, and opening another view at a selection. Views get this, never the
// Workbench, and never include each other or the CLI.
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/app_state.h"
#include "app/models/model_factory.h"
#include "app/models/request_log.h"

struct ImFont;

namespace gpm {

class ExperimentStore;
class Model;

struct WorkbenchFonts {
    ImFont* regular = nullptr;
    ImFont* mono = nullptr;  // prompt and completion text
};

class ViewHost {
public:
    virtual ~ViewHost() = default;

    // ---- the model panel's model
    virtual const ModelSettings& PanelModel() const = 0;
    virtual ModelSpec CurrentModelSpec() const = 0;
    // The model's context length (ModelSettings::context), as a token view edits it;
    // clamped to at least 1.
    virtual void SetContextLength(int tokens) = 0;
    // The model, wrapped so that its requests reach the request log; nullptr with
    // *error set when it cannot be made (a server without a URL, say).
    virtual std::unique_ptr<gpm::Model> CreateModel(std::string* error) const = 0;
    virtual std::shared_ptr<RequestLog> SharedLog() const = 0;
    // Built-ins, then the panel's model when it is not one of them.
    virtual std::vector<std::string> ModelNames() const = 0;
    // The model panel itself, for views that show it in their inspector.
    virtual void DrawModelPanel() = 0;

    // ---- the experiment store, opened on first use; nullptr with the error shown
    virtual ExperimentStore* Store() = 0;

    // ---- the task folder a view opened (File > Open task folder): kept in the
    // session, named in the status bar
    virtual void SetDataSource(const std::string& dir, const std::string& split, const std::string& label) = 0;

    // ---- messages: the error bar and the status line
    virtual void SetError(std::string message) = 0;
    virtual void SetStatus(std::string message) = 0;

    virtual const WorkbenchFonts& Fonts() const = 0;

    // Makes view `name` the active one and hands it `selection` (its scene JSON, or
    // a part of it: View::Select). A selection the view refuses shows its error and
    // changes nothing.
    virtual void OpenView(const std::string& name, const nlohmann::json& selection) = 0;
    // File > Import batch results, opened on stored run `run_id` (a run exported as
    // batch files), for views whose run lists show such runs.
    virtual void OpenBatchImport(const std::string& run_id) = 0;
};

}  // namespace gpm
