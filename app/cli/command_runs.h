#pragma once
// `gpm runs list` (newest first), `gpm runs export RUN|last` and `gpm runs delete RUN`.
#include <string>

#include "app/cli/registry.h"

namespace gpm {

void AddRunsCommands(CliRegistry& cli);

struct RunsOptions {
    std::string store;            // "" = $GPM_STORE, else $XDG_DATA_HOME/gpm/experiments.sqlite
    int limit = 0;                // list: the newest N; 0 = all
    std::string run = "last";     // export; delete
    std::string format = "jsonl"; // export: jsonl | csv
    std::string out;              // export: "" or "-" = stdout
};
int RunRunsList(const RunsOptions& options);
int RunRunsExport(const RunsOptions& options);
// The run and its results (an id, never "last").
int RunRunsDelete(const RunsOptions& options);

}  // namespace gpm
