#pragma once
// `gpm eval pcfg`: the PCFG sequence-transformation benchmark from the command line,
// printing per model the k x w table of solve rates (percent) in the layout of the
// paper's tables ("-" where w >= k) and the average solve rate (the mean over cells).
//
//   gpm eval pcfg --k 1,2,4,8,16,32 --w 0,1,3,7,15,31 --runs 100 --examples 5
//                 --model builtin:identity,builtin:pcfg-search --alphabet digits --seed 0
//   gpm eval pcfg --alphabets random:5     (mean ± sample standard deviation over 5
//                                           random alphabets: token invariance)
//
// Task i of a cell has seed --seed + i; random alphabet i of --alphabets is
// random:(--seed + i). Bad values give one line on stderr and exit code 2.
//
// Each model's run goes into the experiment store task by task (app/sweep/
// pcfg_sweep.h; "stored: run ID" after its table), so the window's PCFG sweep view
// lists it, `gpm runs export` writes it, greedy answers asked again come from the
// completion cache, and Ctrl+C stops cleanly (exit 130) with a run that
// `--resume ID|last` finishes. Servers get --concurrency requests at once.
#include "app/cli/registry.h"

namespace gpm {

void AddEvalPcfgCommands(CliRegistry& cli);

}  // namespace gpm
