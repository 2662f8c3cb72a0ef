#pragma once
// The context list (context_list.h) over a sequence-improvement ContextBuffer: its
// entries as rows in the order the editor shows them, and an edit applied back.
// No ImGui here; the view calls ContextList between the two.
#include <cstdint>
#include <vector>

#include "tasks/improve/context_buffer.h"
#include "widgets/context_list.h"

namespace gpm::widgets {

// The rows, as of the buffer's last prompt: with a manual order, that order; else
// the prompt's lines (Layout()) first, then the entries not in it by id. Labels are
// "#id".
std::vector<ContextEntry> ContextEntriesOf(const ContextBuffer& buffer);
// The list's options for the buffer: ordering, labels, budget, counter, and `used`
// (the caller's last PromptStats::Tokens()).
ContextListOptions ContextOptionsOf(const ContextBuffer& buffer, int used);

// Applies an edit: a new order sets a manual one (SetManualOrder), an include box
// SetIncluded, Sort ascending / descending SetOrder, Shuffle a fresh permutation from
// `shuffle_seed` as the manual order, labels SetRewardLabels.
// Returns true when the buffer changed.
bool ApplyContextEdit(ContextBuffer& buffer, const ContextEdit& edit, std::uint64_t shuffle_seed);

}  // namespace gpm::widgets
