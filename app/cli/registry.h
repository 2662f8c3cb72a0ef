#pragma once
// How a command family joins `gpm`: its Add*Commands(CliRegistry&) adds subcommands
// under `root` or `eval` and says with OnRun what each one runs. After parsing, Run
// calls the runner of the subcommand that was given, else the root's (the window).
// A runner returns the exit code (0 ok, 1 failure, 2 bad input, 130 cancelled).
#include <functional>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

namespace gpm {

struct CliRegistry {
    explicit CliRegistry(CLI::App& root_command, CLI::App* eval_command = nullptr)
        : root(root_command), eval(eval_command) {}

    CLI::App& root;            // `gpm`
    CLI::App* eval = nullptr;  // `gpm eval`: made by cli.cpp where it stands in the help
    CLI::App* batch = nullptr;         // `gpm batch` (app/cli/command_batch.h)
    CLI::App* batch_export = nullptr;  // `gpm batch export`: the eval families add theirs
    std::vector<std::pair<CLI::App*, std::function<int()>>> runners;

    void OnRun(CLI::App* command, std::function<int()> run) { runners.emplace_back(command, std::move(run)); }

    // The chosen subcommand's exit code; -1 when nothing was registered for it.
    int Run() const {
        for (const auto& [command, run] : runners)
            if (command != &root && command->parsed()) return run();
        for (const auto& [command, run] : runners)
            if (command == &root) return run();
        return -1;
    }
};

}  // namespace gpm
