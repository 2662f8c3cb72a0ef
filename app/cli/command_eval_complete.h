#pragma once
// `gpm eval sinusoid | loops | sweeping`: the sequence-completion experiments from
// the command line, printing DTW (mean, spread, median) per model and setting.
//
//   gpm eval sinusoid --family sin,xsin --periods 3,5 --trials 11 --model builtin:sinefit,builtin:ngram --seed 0
//   gpm eval loops --style narrow,medium,wide --trials 3
//   gpm eval sweeping --demos 30 [--csv a.csv,b.csv]      (synthetic unless --csv)
//
// Bad values give one line on stderr and exit code 2. `eval sinusoid` stores one run
// per model in the experiment store (family "sinusoid", app/sweep/sinusoid_run.h):
// --store, --resume RUN, --no-cache, --concurrency, --context; the same options (but
// --context) make
// `gpm batch export sinusoid` (command_eval_sinusoid.cpp).
#include "app/cli/registry.h"

namespace gpm {

// Adds sinusoid (AddEvalSinusoidCommands), loops and sweeping.
void AddEvalCompleteCommands(CliRegistry& cli);
// `gpm eval sinusoid` and `gpm batch export sinusoid`.
void AddEvalSinusoidCommands(CliRegistry& cli);

}  // namespace gpm
