#include "widgets/context_list_buffer.h"

#include <algorithm>
#include <numeric>
#include <string>

#include "tasks/core/rng.h"

namespace gpm::widgets {

std::vector<ContextEntry> ContextEntriesOf(const ContextBuffer& buffer) {
    std::vector<int> ids;
    if (buffer.Order() == BufferOrder::Manual && static_cast<int>(buffer.ManualOrder().size()) == buffer.Size()) {
        ids = buffer.ManualOrder();
    } else {
        ids = buffer.Layout();
        std::vector<bool> shown(static_cast<size_t>(buffer.Size()), false);
        for (int id : ids)
            if (id >= 0 && id < buffer.Size()) shown[static_cast<size_t>(id)] = true;
        for (int id = 0; id < buffer.Size(); ++id)
            if (!shown[static_cast<size_t>(id)]) ids.push_back(id);
    }
    std::vector<ContextEntry> rows;
    rows.reserve(ids.size());
    for (int id : ids) {
        const BufferEntryInfo info = buffer.Info(id);
        ContextEntry row;
        row.id = id;
        row.label = "#" + std::to_string(id);
        row.value = info.ret;
        row.length = info.steps;
        row.tokens = info.tokens;
        row.included = info.included;
        row.kept = info.kept;
        rows.push_back(std::move(row));
    }
    return rows;
}

ContextListOptions ContextOptionsOf(const ContextBuffer& buffer, int used) {
    ContextListOptions options;
    options.budget = buffer.TokenBudget();
    options.used = used;
    options.counter = buffer.Counter().Label().c_str();
    options.ordering = BufferOrderName(buffer.Order());
    options.labels = buffer.RewardLabels();
    options.length_name = buffer.Task() == ImproveTask::MarkerInCup ? "states" : "steps";
    return options;
}

bool ApplyContextEdit(ContextBuffer& buffer, const ContextEdit& edit, std::uint64_t shuffle_seed) {
    bool changed = false;
    if (edit.order) {
        buffer.SetManualOrder(*edit.order);
        changed = true;
    }
    if (edit.toggled) {
        buffer.SetIncluded(*edit.toggled, edit.included);
        changed = true;
    }
    if (edit.sort) {
        switch (*edit.sort) {
            case ContextSort::Ascending: buffer.SetOrder(BufferOrder::Ascending); break;
            case ContextSort::Descending: buffer.SetOrder(BufferOrder::Descending); break;
            case ContextSort::Shuffle: {
                std::vector<int> ids(static_cast<size_t>(buffer.Size()));
                std::iota(ids.begin(), ids.end(), 0);
                Rng rng(shuffle_seed);
                for (size_t i = ids.size(); i > 1; --i)
                    std::swap(ids[i - 1], ids[static_cast<size_t>(rng.Between(0, static_cast<int>(i) - 1))]);
                buffer.SetManualOrder(ids);
                break;
            }
        }
        changed = true;
    }
    if (edit.labels) {
        buffer.SetRewardLabels(*edit.labels);
        changed = true;
    }
    return changed;
}

}  // namespace gpm::widgets
