#pragma once
// `gpm eval cartpole|grid|marker`: the paper's online sequence-improvement loops
// (app/sweep/improve_run.h) from the command line.
//
//   gpm eval cartpole --model builtin:nearest --episodes 20 --random-episodes 20
//                     --trials 3 --seed 0 [--order ascending] [--no-rewards]
//                     [--budget 1024] [--concurrency C] [--store PATH] [--plot out.png]
//   gpm eval marker --compare            the paper's three conditions: sorted (ascending,
//                                        labels), random order, no rewards
//   gpm eval grid --order ascending,random    one run per ordering, then the comparison
//
// Each run prints "run: ID" first, then its summary table (FormatImproveSummary);
// several runs end with the table across conditions (FormatImproveComparison). Every
// episode is stored the moment it ends; Ctrl+C stops cleanly (exit 130) and
// `--resume ID|last` continues the run exactly as an uninterrupted one would go.
// --plot FILE.png renders the view of the (last) run headless, as `gpm snapshot`
// does; it never overwrites the store. Bad values: one line naming the option, exit 2.
#include "app/cli/registry.h"

namespace gpm {

void AddEvalImproveCommands(CliRegistry& cli);

}  // namespace gpm
