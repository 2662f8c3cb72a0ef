#pragma once
// The PCFG table over several alphabets, for `gpm eval pcfg --alphabets` and the
// window's PCFG sweep view.
#include <string>
#include <vector>

#include "tasks/transform/pcfg_eval.h"

namespace gpm {

// The paper's layout (FormatPcfgTable's) with "mean ± sd" of the cell's solve rate
// over `runs` (one summary per alphabet) in every cell; "-" where w >= k or no run
// has tasks in the cell.
std::string FormatPcfgSpreadTable(const std::vector<PcfgSummary>& runs, const std::vector<int>& ks,
                                  const std::vector<int>& ws);

}  // namespace gpm
