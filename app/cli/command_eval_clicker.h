#pragma once
// `gpm eval clicker`: clicker training with a scripted rewarder in place of the
// person (tasks/improve/clicker_rewarder.h), the model proposing actions once the
// exploration episodes end:
//
//   gpm eval clicker --model builtin:clicker-nearest --episodes 10
//                    --rewarder block-to-target --seed 3 [--step-seconds 2]
//   gpm eval clicker --resume last --episodes 20     (continue a stored run)
//
// Prints "run: ID" first, then one line per finished episode: the block's distance
// to the target at its end and the rewards (clicks) it earned. The run goes into the
// experiment store tuple by tuple (app/sweep/clicker_store.h), so the window's
// clicker view lists and reopens it; Ctrl+C stops after the step in progress (exit
// 130) and --resume continues. Bad values: one line on stderr, exit code 2.
#include "app/cli/registry.h"

namespace gpm {

void AddEvalClickerCommands(CliRegistry& cli);

}  // namespace gpm
