#include "app/views/arc/arc_state.h"

#include <algorithm>

#include "tasks/core/error.h"
#include "tasks/prompt/grid_format.h"

namespace gpm {
namespace {

std::vector<ExampleSlot> ReadOrder(JsonFields& f) {
    std::vector<ExampleSlot> slots;
    const nlohmann::json* v = f.Get("order");
    if (!v) return slots;
    if (!v->is_array()) throw InputError(f.Path("order") + ": expected an array, got " + JsonTypeName(*v));
    for (size_t i = 0; i < v->size(); ++i) {
        JsonFields slot((*v)[i], f.Path("order") + "[" + std::to_string(i) + "]");
        ExampleSlot s;
        s.index = static_cast<int>(slot.Integer("index", -1, 0, 1000));
        if (s.index < 0) throw InputError(f.Path("order") + "[" + std::to_string(i) + "]: missing \"index\"");
        s.included = slot.Boolean("included", true);
        slot.RejectUnknown();
        const bool repeated = std::any_of(slots.begin(), slots.end(), [&](const auto& o) { return o.index == s.index; });
        if (repeated)
            throw InputError(f.Path("order") + "[" + std::to_string(i) + "]: example " + std::to_string(s.index) +
                             " appears twice");
        slots.push_back(s);
    }
    return slots;
}

}  // namespace

nlohmann::json ArcStateToJson(const ArcViewState& s) {
    nlohmann::json order = nlohmann::json::array();
    for (const auto& slot : s.order) order.push_back({{"index", slot.index}, {"included", slot.included}});
    nlohmann::json j = {{"task", s.task},         {"test", s.test_index},
                                {"format", s.format},     {"alphabet", s.alphabet},
                                {"order", order},         {"show_truth", s.show_truth},
                                {"show_confidence", s.show_confidence},
                                {"filter", s.filter},     {"predict", s.predict}};
    j["tokens"] = {{"show", s.tokens.show}, {"encoding", s.tokens.encoding}};
    if (!s.run.empty()) j["run"] = s.run;
    return j;
}

ArcViewState ArcStateFromJson(JsonFields& f) {
    ArcViewState s;
    s.task = f.String("task", "");
    s.test_index = static_cast<int>(f.Integer("test", 0, 0, 100));
    s.format = f.String("format", s.format);
    if (!FindGridFormat(s.format))
        throw InputError(f.Path("format") + ": unknown format \"" + s.format + "\" (expected " + GridFormatNames() + ")");
    s.alphabet = f.StringArray("alphabet");
    if (!s.alphabet.empty() && s.alphabet.size() != 10)
        throw InputError(f.Path("alphabet") + ": expected 10 tokens, one per ARC colour, got " +
                         std::to_string(s.alphabet.size()));
    for (size_t i = 0; i < s.alphabet.size(); ++i)
        if (s.alphabet[i].empty()) throw InputError(f.Path("alphabet") + "[" + std::to_string(i) + "]: empty token");
    s.order = ReadOrder(f);
    s.show_truth = f.Boolean("show_truth", false);
    s.show_confidence = f.Boolean("show_confidence", s.show_confidence);
    s.filter = f.String("filter", "");
    s.predict = f.Boolean("predict", false);
    s.run = f.String("run", "");
    JsonFields tokens = f.Object("tokens");
    s.tokens.show = tokens.Boolean("show", s.tokens.show);
    s.tokens.encoding = tokens.String("encoding", s.tokens.encoding);
    if (tokens.Has("context") || tokens.Has("reserve"))
        throw InputError(tokens.Path(tokens.Has("context") ? "context" : "reserve") +
                         ": moved to model.context and model.reserve in scene version 2");
    tokens.RejectUnknown();
    f.RejectUnknown();
    return s;
}

ArcViewState ArcStateOf(const AppState& scene) {
    auto it = scene.views.find("arc");
    if (it == scene.views.end()) return {};
    JsonFields fields(it->second, "scene: arc");
    return ArcStateFromJson(fields);
}

void SetArcState(AppState& scene, const ArcViewState& state) { scene.views["arc"] = ArcStateToJson(state); }

}  // namespace gpm
