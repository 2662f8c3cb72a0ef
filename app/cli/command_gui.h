#pragma once
// `gpm gui` and `gpm` alone: the workbench window.
#include <optional>
#include <string>

#include "app/cli/registry.h"
#include "render/backend.h"

namespace gpm {

void AddGuiCommands(CliRegistry& cli);

struct GuiOptions {
    std::string scene;
    std::string arc_dir;
    std::string split;
    bool fresh = false;    // ignore the saved session
    std::string alphabet;  // a spec (ParseAlphabetSpec): digits, paper, random:SEED, a file
    std::optional<render::Size> size;
};
int RunGui(const GuiOptions& options);

}  // namespace gpm
