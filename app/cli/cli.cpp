#include "app/cli/cli.h"

#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "app/cli/command_batch.h"
#include "app/cli/command_eval_arc.h"
#include "app/cli/command_eval_clicker.h"
#include "app/cli/command_eval_complete.h"
#include "app/cli/command_eval_improve.h"
#include "app/cli/command_eval_pcfg.h"
#include "app/cli/command_export.h"
#include "app/cli/command_gui.h"
#include "app/cli/command_runs.h"
#include "app/cli/command_snapshot.h"
#include "app/cli/command_tokenize.h"
#include "app/cli/exit_codes.h"
#include "app/cli/options.h"
#include "app/cli/registry.h"

namespace gpm {

int RunCli(int argc, char** argv) {
    CLI::App app{"GPM Workbench: large language models as general pattern machines.\n"
                 "Without a subcommand, opens the workbench window."};
    AddVersionFlag(&app);
    app.require_subcommand(0, 1);
    app.fallthrough(false);

    // Every command family, in the order of the help.
    CliRegistry cli{app};
    AddGuiCommands(cli);
    AddSnapshotCommands(cli);
    AddExportCommands(cli);
    cli.eval = app.add_subcommand("eval", "Run a benchmark sweep");
    AddVersionFlag(cli.eval);
    cli.eval->require_subcommand(1);
    cli.batch = app.add_subcommand("batch", "Sweeps beyond one machine: OpenAI batch files out and in");
    AddVersionFlag(cli.batch);
    cli.batch->require_subcommand(1);
    cli.batch_export = cli.batch->add_subcommand("export", "Plan a run and write its requests as OpenAI batch files");
    cli.batch_export->require_subcommand(1);
    AddEvalArcCommands(cli);
    AddEvalCompleteCommands(cli);
    AddEvalPcfgCommands(cli);
    AddEvalImproveCommands(cli);
    AddEvalClickerCommands(cli);
    AddBatchCommands(cli);
    AddRunsCommands(cli);
    AddTokenizeCommands(cli);

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        // One line, whatever CLI11 would say, and exit 2.
        std::string what = e.what();
        for (char& c : what)
            if (c == '\n') c = ' ';
        std::fprintf(stderr, "gpm: %s (see gpm --help)\n", what.c_str());
        return kExitBadInput;
    }
    return cli.Run();
}

}  // namespace gpm
