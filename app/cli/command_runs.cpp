// `gpm runs list | export | delete`: what the experiment store holds.
#include "app/cli/command_runs.h"

#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "app/store/atomic_file.h"
#include "app/cli/exit_codes.h"
#include "app/cli/open_store.h"
#include "app/cli/options.h"
#include "app/cli/output_guard.h"
#include "app/store/experiment_store.h"
#include "app/store/run_export.h"
#include "app/sweep/improve_run.h"
#include "app/sweep/sinusoid_run.h"

namespace gpm {
namespace {


// "2026-12-14T10:45:12Z" -> "2026-12-14 10:45"
std::string ShortDate(const std::string& timestamp) {
    if (timestamp.size() < 16) return timestamp;
    std::string date = timestamp.substr(0, 16);
    date[10] = ' ';
    return date;
}

// The family's own columns: improve runs have no "solved" (an episode has a return,
// not an answer) and say what they were after the status.
struct FamilyCells {
    std::string solved;
    std::string note;
};
FamilyCells FamilyColumns(const RunRecord& run, const RunStats& stats) {
    if (run.family == kImproveFamily) return {"-", "  " + ImproveRunListNote(run)};
    // A sinusoid trial has a DTW, not a right or wrong answer.
    const std::string solved = run.family == kSinusoidRunFamily ? "-" : std::to_string(stats.solved);
    // Batch runs (gpm batch): how far the import got.
    if ((run.status == kRunExported || run.status == kRunSubmitted) && stats.done > 0)
        return {solved, " (partly imported)"};
    return {solved, ""};
}

}  // namespace

int RunRunsList(const RunsOptions& o) {
    const OpenedStore opened = OpenStore(o.store, StoreUse::ExistingOrNone, "gpm runs list");
    if (opened.missing) std::printf("no runs: %s does not exist yet\n", opened.path.c_str());
    if (!opened.store) return opened.exit_code;
    const std::string& path = opened.path;
    try {
        const std::vector<RunListing> runs = opened.store->ListRuns(o.limit);
        if (runs.empty()) {
            std::printf("no runs in %s\n", path.c_str());
            return kExitOk;
        }
        std::printf("%-22s %-16s  %-8s %-24s %-10s %11s  %7s  %s\n", "id", "date (UTC)", "family", "model", "split",
                    "done/total", "solved", "status");
        for (const auto& [run, stats] : runs) {
            const std::string done = std::to_string(stats.done) + "/" + std::to_string(run.item_count);
            const FamilyCells cells = FamilyColumns(run, stats);
            std::printf("%-22s %-16s  %-8s %-24s %-10s %11s  %7s  %s%s\n", run.id.c_str(),
                        ShortDate(run.created_at).c_str(), run.family.c_str(), run.model.c_str(), run.split.c_str(),
                        done.c_str(), cells.solved.c_str(), run.status.c_str(), cells.note.c_str());
        }
        return kExitOk;
    } catch (const StoreError& e) {
        std::fprintf(stderr, "gpm runs list: %s\n", e.what());
        return kExitFailure;
    }
}

int RunRunsExport(const RunsOptions& o) {
    if (o.format != "jsonl" && o.format != "csv") {
        std::fprintf(stderr, "gpm runs export: --format: expected jsonl or csv, got \"%s\"\n", o.format.c_str());
        return kExitBadInput;
    }
    std::string text;
    size_t count = 0;
    const OpenedStore opened = OpenStore(o.store, StoreUse::ExistingToRead, "gpm runs export");
    if (!opened.store) return opened.exit_code;
    ExperimentStore& store = *opened.store;
    const std::string& path = opened.path;
    if (!o.out.empty() && o.out != "-") {
        if (const std::string conflict = OutputConflict("--out", o.out, {.store = path}); !conflict.empty()) {
            std::fprintf(stderr, "gpm runs export: %s\n", conflict.c_str());
            return kExitBadInput;
        }
    }
    try {
        const std::optional<RunRecord> run = store.FindRun(o.run);
        if (!run) {
            std::fprintf(stderr, "gpm runs export: %s\n",
                         (o.run == "last" ? "no run in " + path : "no run \"" + o.run + "\" in " + path).c_str());
            return kExitBadInput;
        }
        const std::vector<ResultRecord> results = store.Results(run->id);
        count = results.size();
        text = FormatRunResults(*run, results, o.format);
    } catch (const StoreError& e) {
        std::fprintf(stderr, "gpm runs export: %s\n", e.what());
        return kExitFailure;
    }
    if (o.out.empty() || o.out == "-") {
        std::fwrite(text.data(), 1, text.size(), stdout);
        return std::fflush(stdout) == 0 ? kExitOk : kExitFailure;
    }
    try {
        WriteFileAtomically(o.out, text);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "gpm runs export: %s\n", e.what());
        return kExitFailure;
    }
    std::printf("%zu items written to %s\n", count, o.out.c_str());
    return kExitOk;
}

int RunRunsDelete(const RunsOptions& o) {
    // A slip of the fingers must not delete the newest run: the id is asked for.
    if (o.run == "last") {
        std::fprintf(stderr, "gpm runs delete: give the run's id (gpm runs list shows them); delete does not take last\n");
        return kExitBadInput;
    }
    const OpenedStore opened = OpenStore(o.store, StoreUse::Existing, "gpm runs delete");
    if (!opened.store) return opened.exit_code;
    ExperimentStore& store = *opened.store;
    const std::string& path = opened.path;
    try {
        const std::optional<RunRecord> run = store.FindRun(o.run);
        if (!run) {
            std::fprintf(stderr, "gpm runs delete: no run \"%s\" in %s\n", o.run.c_str(), path.c_str());
            return kExitBadInput;
        }
        const int results = store.Stats(run->id).done;
        store.DeleteRun(run->id);
        std::printf("deleted run %s (%s %s, %d results) from %s\n", run->id.c_str(), run->family.c_str(),
                    run->model.c_str(), results, path.c_str());
        return kExitOk;
    } catch (const StoreError& e) {
        std::fprintf(stderr, "gpm runs delete: %s\n", e.what());
        return kExitFailure;
    }
}

void AddRunsCommands(CliRegistry& cli) {
    auto o = std::make_shared<RunsOptions>();
    CLI::App* runs = cli.root.add_subcommand("runs", "List, export and delete the runs in the experiment store");
    AddVersionFlag(runs);
    runs->require_subcommand(1);

    CLI::App* list = runs->add_subcommand("list", "One line per run, newest first");
    AddStoreOption(list, o->store);
    list->add_option("--limit", o->limit, "Only the newest N runs")->check(CLI::Range(1, 1000000));
    cli.OnRun(list, [o] { return RunRunsList(*o); });

    CLI::App* exporter = runs->add_subcommand("export", "Every stored item of a run, as JSONL or CSV");
    AddRunArgument(exporter, o->run, "Run id, or last");
    exporter->add_option("--format", o->format, "jsonl or csv")->capture_default_str()->check(CLI::IsMember({"jsonl", "csv"}));
    exporter->add_option("--out", o->out, "File to write (default: standard output)");
    AddStoreOption(exporter, o->store);
    cli.OnRun(exporter, [o] { return RunRunsExport(*o); });

    CLI::App* remove = runs->add_subcommand("delete", "Remove a run and its results (the cache keeps its answers)");
    AddRunArgument(remove, o->run, "Run id");
    AddStoreOption(remove, o->store);
    cli.OnRun(remove, [o] { return RunRunsDelete(*o); });
}

}  // namespace gpm
