#include "tasks/improve/context_buffer.h"

#include <algorithm>

#include "tasks/core/error.h"
#include "tasks/core/fnv1a.h"
#include "tasks/core/rng.h"

namespace gpm {

const char* BufferOrderName(BufferOrder order) {
    switch (order) {
        case BufferOrder::Ascending: return "ascending";
        case BufferOrder::Descending: return "descending";
        case BufferOrder::Random: return "random";
        case BufferOrder::Collected: return "collected";
        case BufferOrder::Manual: return "manual";
    }
    return "?";
}

std::optional<BufferOrder> ParseBufferOrder(std::string_view name) {
    for (const auto order : {BufferOrder::Ascending, BufferOrder::Descending, BufferOrder::Random,
                             BufferOrder::Collected, BufferOrder::Manual}) {
        if (name == BufferOrderName(order)) return order;
    }
    return std::nullopt;
}

ContextBuffer::ContextBuffer(ImproveTask task, int token_budget, std::uint64_t seed)
    : m_task(task), m_budget(0), m_seed(seed) {
    SetTokenBudget(token_budget);
}

void ContextBuffer::SetOrder(BufferOrder order) {
    m_order = order;
    m_dirty = true;
}

void ContextBuffer::SetRewardLabels(bool on) {
    if (on == m_labels) return;
    m_labels = on;
    for (auto& slot : m_entries) Recache(slot);
    m_dirty = true;
}

void ContextBuffer::SetTokenBudget(int budget) {
    if (budget < 1) throw InputError("token_budget: expected at least 1, got " + std::to_string(budget));
    m_budget = budget;
    m_dirty = true;
}

void ContextBuffer::SetTokenCounter(TokenCounter counter) {
    m_counter = std::move(counter);
    for (auto& slot : m_entries) Recache(slot);
    m_dirty = true;
}

void ContextBuffer::SetManualOrder(const std::vector<int>& ids) {
    const int n = Size();
    std::vector<int> rank(static_cast<size_t>(n), -1);
    bool ok = static_cast<int>(ids.size()) == n;
    for (size_t i = 0; ok && i < ids.size(); ++i) {
        const int id = ids[i];
        if (id < 0 || id >= n || rank[static_cast<size_t>(id)] >= 0) {
            ok = false;
        } else {
            rank[static_cast<size_t>(id)] = static_cast<int>(i);
        }
    }
    if (!ok) {
        throw InputError("manual_order: expected a permutation of the " + std::to_string(n) + " entry ids 0.." +
                         std::to_string(n - 1) + ", got " + std::to_string(ids.size()) +
                         " ids with a repeated or unknown one");
    }
    m_manual = ids;
    m_manual_rank = std::move(rank);
    m_order = BufferOrder::Manual;
    m_dirty = true;
}

void ContextBuffer::Recache(Slot& slot) const {
    slot.line.clear();
    AppendTrajectoryLine(slot.line, slot.entry.trajectory, m_labels ? &slot.entry.ret : nullptr);
    slot.line += '\n';
    slot.tokens = m_counter.Count(slot.line);
}

ContextBuffer::Slot& ContextBuffer::At(int id, const char* what) {
    return const_cast<Slot&>(static_cast<const ContextBuffer&>(*this).At(id, what));
}

const ContextBuffer::Slot& ContextBuffer::At(int id, const char* what) const {
    if (id < 0 || id >= Size()) {
        throw InputError(std::string(what) + ": no entry " + std::to_string(id) + " (the buffer holds " +
                         std::to_string(Size()) + ")");
    }
    return m_entries[static_cast<size_t>(id)];
}

int ContextBuffer::Add(LabelledTrajectory entry) {
    const int id = Size();
    Slot slot;
    slot.entry = std::move(entry);
    // From (seed, id) alone, so the random ordering of old entries survives an Add.
    slot.random_key = Rng::Derive(m_seed, static_cast<std::uint64_t>(id)).Next();
    Recache(slot);
    m_entries.push_back(std::move(slot));
    m_manual.push_back(id);
    m_manual_rank.push_back(id);
    m_dirty = true;
    return id;
}

void ContextBuffer::SetIncluded(int id, bool included) {
    At(id, "included").included = included;
    m_dirty = true;
}

void ContextBuffer::Relabel(int id, int ret) {
    Slot& slot = At(id, "relabel");
    slot.entry.ret = ret;
    Recache(slot);
    m_dirty = true;
}

const LabelledTrajectory& ContextBuffer::Entry(int id) const { return At(id, "entry").entry; }

BufferEntryInfo ContextBuffer::Info(int id) const {
    const Slot& slot = At(id, "info");
    BufferEntryInfo info;
    info.id = id;
    info.ret = slot.entry.ret;
    const Trajectory& t = slot.entry.trajectory;
    info.steps = t.actions.empty() ? t.StateCount() : static_cast<int>(t.actions.size());
    info.tokens = slot.tokens;
    info.included = slot.included;
    info.position = slot.position;
    info.kept = slot.position >= 0;
    return info;
}

std::vector<BufferEntryInfo> ContextBuffer::Infos() const {
    std::vector<BufferEntryInfo> infos;
    infos.reserve(m_entries.size());
    for (int id = 0; id < Size(); ++id) infos.push_back(Info(id));
    return infos;
}

std::optional<int> ContextBuffer::BestReturn() const {
    std::optional<int> best;
    for (const auto& slot : m_entries) {
        if (slot.included && (!best || slot.entry.ret > *best)) best = slot.entry.ret;
    }
    return best;
}

bool ContextBuffer::Before(int a, int b) const {
    const Slot& x = m_entries[static_cast<size_t>(a)];
    const Slot& y = m_entries[static_cast<size_t>(b)];
    switch (m_order) {
        case BufferOrder::Ascending:
            if (x.entry.ret != y.entry.ret) return x.entry.ret < y.entry.ret;
            break;
        case BufferOrder::Descending:
            if (x.entry.ret != y.entry.ret) return x.entry.ret > y.entry.ret;
            break;
        case BufferOrder::Random:
            if (x.random_key != y.random_key) return x.random_key < y.random_key;
            break;
        case BufferOrder::Manual:
            return m_manual_rank[static_cast<size_t>(a)] < m_manual_rank[static_cast<size_t>(b)];
        case BufferOrder::Collected: break;
    }
    return a < b;
}

void ContextBuffer::UpdateLayout(int room) {
    if (!m_dirty && room == m_room) return;
    const bool was_dirty = m_dirty;
    if (m_dirty) {
        m_by_return.clear();
        for (int id = 0; id < Size(); ++id) {
            if (m_entries[static_cast<size_t>(id)].included) m_by_return.push_back(id);
        }
        std::sort(m_by_return.begin(), m_by_return.end(), [&](int a, int b) {
            const int ra = m_entries[static_cast<size_t>(a)].entry.ret, rb = m_entries[static_cast<size_t>(b)].entry.ret;
            return ra != rb ? ra > rb : a > b;
        });
    }
    m_room = room;
    m_dirty = false;

    // Greedy by return: the previous kept set is compared in the same order, so an
    // unchanged set costs no sort and no text.
    int used = 0;
    size_t same = 0;
    bool changed = was_dirty;
    size_t count = 0;
    for (const int id : m_by_return) {
        const int tokens = m_entries[static_cast<size_t>(id)].tokens;
        if (used + tokens > room) continue;
        used += tokens;
        if (!changed) {
            if (same < m_kept.size() && m_kept[same] == id) {
                ++same;
            } else {
                changed = true;
            }
        }
        if (changed) {
            if (count < m_kept.size()) {
                m_kept[count] = id;
            } else {
                m_kept.push_back(id);
            }
        }
        ++count;
    }
    if (count != m_kept.size()) changed = true;
    if (!changed) return;
    m_kept.resize(count);

    for (const int id : m_layout) m_entries[static_cast<size_t>(id)].position = -1;
    m_layout = m_kept;
    std::sort(m_layout.begin(), m_layout.end(), [&](int a, int b) { return Before(a, b); });
    m_context.clear();
    m_context_tokens = 0;
    for (size_t i = 0; i < m_layout.size(); ++i) {
        Slot& slot = m_entries[static_cast<size_t>(m_layout[i])];
        slot.position = static_cast<int>(i);
        m_context += slot.line;
        m_context_tokens += slot.tokens;
    }
    m_context_hash = Fnv1a64(m_context);
}

PromptStats ContextBuffer::BuildPrompt(std::string& out, const Trajectory& partial, std::optional<int> target) {
    m_query.clear();
    const int* label = m_labels && target ? &*target : nullptr;
    AppendQueryLine(m_query, partial, label, ActionCount(m_task) > 0);
    PromptStats stats;
    stats.query_tokens = m_counter.Count(m_query);
    UpdateLayout(m_budget - stats.query_tokens);
    out.assign(m_context);
    out += m_query;
    stats.context_tokens = m_context_tokens;
    stats.kept = static_cast<int>(m_layout.size());
    stats.hash = Fnv1a64(m_query, m_context_hash);
    return stats;
}

std::string ContextBuffer::Prompt(const Trajectory& partial, std::optional<int> target) {
    std::string out;
    BuildPrompt(out, partial, target);
    return out;
}

}  // namespace gpm
