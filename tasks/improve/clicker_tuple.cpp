#include "tasks/improve/clicker_tuple.h"

namespace gpm {

const char* ClickerActionSourceName(ClickerActionSource source) {
    switch (source) {
        case ClickerActionSource::Explore: return "explore";
        case ClickerActionSource::Model: return "model";
        case ClickerActionSource::Fallback: return "fallback";
    }
    return "explore";
}

std::optional<ClickerActionSource> ParseClickerActionSource(std::string_view name) {
    for (const auto source : {ClickerActionSource::Explore, ClickerActionSource::Model, ClickerActionSource::Fallback}) {
        if (name == ClickerActionSourceName(source)) return source;
    }
    return std::nullopt;
}

}  // namespace gpm
