#pragma once
// The context buffer of sequence improvement: finished trajectories with their
// returns, and the prompt made of them.
//
// A prompt is the kept entries' lines (improve_format.h), one per line in the chosen
// ordering, then the query line: the target return and the current partial
// trajectory. Which entries are kept: the included ones with the highest returns
// (ties: the newer first) that fit the token budget together with the query line,
// taken greedily (an entry that does not fit is skipped and smaller ones are still
// tried). Then the kept ones are laid out in the ordering:
//
//   Ascending   by return, lowest first, so the best is next to the query (the
//               paper's; default). Ties in collection order.
//   Descending  by return, highest first. Ties in collection order.
//   Random      a seeded permutation: each entry's place comes from (seed, id), so
//               adding an entry does not reshuffle the others
//   Collected   in the order the entries were added
//   Manual      a permutation set by an editor (SetManualOrder); entries added later
//               go after it
//
// Prompts are built incrementally: each entry caches its line and token count, the
// kept set is recomputed only when the room left by the query line changes (an O(n)
// pass over entries sorted by return), and the context text and its hash only when
// the kept set changes. A step of an episode costs the query line and one copy.
//
// Token counts: the budget covers the whole prompt. An entry counts as its line plus
// its newline, the query as its text, each counted on its own (BPE merges across a
// newline are rare enough to ignore; Counter().Label() says what counted).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tasks/improve/improve_format.h"
#include "tasks/improve/token_counter.h"
#include "tasks/improve/trajectory.h"

namespace gpm {

enum class BufferOrder { Ascending, Descending, Random, Collected, Manual };
const char* BufferOrderName(BufferOrder order);  // "ascending", "descending", "random", "collected", "manual"
std::optional<BufferOrder> ParseBufferOrder(std::string_view name);

inline constexpr int kPaperTokenBudget = 1024;

// What an editor shows of one entry, as of the last prompt built.
struct BufferEntryInfo {
    int id = 0;          // its index, in collection order
    int ret = 0;
    int steps = 0;       // actions taken (states for Marker in Cup)
    int tokens = 0;      // its line and newline
    bool included = true;
    bool kept = false;   // within the budget in the last prompt
    int position = -1;   // its line's index in the last prompt, -1 when not in it
};

struct PromptStats {
    int context_tokens = 0;  // the kept lines
    int query_tokens = 0;
    int kept = 0;
    std::uint64_t hash = 0;  // FNV-1a 64 of the whole prompt text
    int Tokens() const { return context_tokens + query_tokens; }
};

class ContextBuffer {
public:
    // Throws InputError "token_budget: expected at least 1, got N".
    explicit ContextBuffer(ImproveTask task, int token_budget = kPaperTokenBudget, std::uint64_t seed = 0);

    ImproveTask Task() const { return m_task; }

    // ---- settings
    void SetOrder(BufferOrder order);
    BufferOrder Order() const { return m_order; }
    void SetRewardLabels(bool on);
    bool RewardLabels() const { return m_labels; }
    void SetTokenBudget(int budget);
    int TokenBudget() const { return m_budget; }
    void SetTokenCounter(TokenCounter counter);
    const TokenCounter& Counter() const { return m_counter; }
    // A permutation of all entry ids; also switches the ordering to Manual. Throws
    // InputError "manual_order: expected a permutation of the N entry ids, ..."
    void SetManualOrder(const std::vector<int>& ids);
    const std::vector<int>& ManualOrder() const { return m_manual; }

    // ---- entries
    // Inserts a finished trajectory labelled with its return; returns its id. Its
    // place in the next prompt follows from the ordering.
    int Add(LabelledTrajectory entry);
    void SetIncluded(int id, bool included);
    void Relabel(int id, int ret);
    int Size() const { return static_cast<int>(m_entries.size()); }
    const LabelledTrajectory& Entry(int id) const;
    BufferEntryInfo Info(int id) const;
    std::vector<BufferEntryInfo> Infos() const;
    // The best return among included entries; nullopt when none is included.
    std::optional<int> BestReturn() const;

    // ---- prompts
    // Writes the prompt for the partial trajectory into `out` (replacing it). A null
    // target writes no label (with labels off it is ignored anyway).
    PromptStats BuildPrompt(std::string& out, const Trajectory& partial, std::optional<int> target);
    std::string Prompt(const Trajectory& partial, std::optional<int> target);
    // The ids of the last prompt's lines, in order.
    const std::vector<int>& Layout() const { return m_layout; }

private:
    struct Slot {
        LabelledTrajectory entry;
        std::string line;  // with its "\n"
        int tokens = 0;
        bool included = true;
        std::uint64_t random_key = 0;
        int position = -1;
    };
    void Recache(Slot& slot) const;
    Slot& At(int id, const char* what);
    const Slot& At(int id, const char* what) const;
    void UpdateLayout(int room);
    bool Before(int a, int b) const;  // the ordering's comparison of two ids

    ImproveTask m_task;
    int m_budget;
    std::uint64_t m_seed;
    BufferOrder m_order = BufferOrder::Ascending;
    bool m_labels = true;
    TokenCounter m_counter;
    std::vector<Slot> m_entries;
    std::vector<int> m_manual;     // ids in manual order
    std::vector<int> m_manual_rank;  // by id: its place in m_manual

    // Caches of the last prompt; m_dirty says they no longer match the entries.
    bool m_dirty = true;
    int m_room = -1;                  // the token room the layout was made for
    std::vector<int> m_by_return;     // included ids, best first (ties: newer first)
    std::vector<int> m_kept;          // scratch: ids kept, in m_by_return order
    std::vector<int> m_layout;        // kept ids in prompt order
    std::string m_context;            // their lines
    int m_context_tokens = 0;
    std::uint64_t m_context_hash = 0;
    std::string m_query;              // scratch
};

}  // namespace gpm
