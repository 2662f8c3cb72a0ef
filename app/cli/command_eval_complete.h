#pragma once
// `gpm eval sinusoid | loops | sweeping`: the sequence-completion experiments from
// the command line, printing DTW (mean, spread, median) per model and setting.
//
//   gpm eval sinusoid --family sin,xsin --periods 3,5 --trials 11 --model builtin:sinefit,builtin:ngram --seed 0
//   gpm eval loops --style narrow,medium,wide --trials 3
//   gpm eval sweeping --demos 30 [--csv a.csv,b.csv]      (synthetic unless --csv)
//
// Bad values give one line on stderr and exit code 2.
#include "app/cli/registry.h"

namespace gpm {

void AddEvalCompleteCommands(CliRegistry& cli);

}  // namespace gpm
