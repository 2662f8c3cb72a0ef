#include "tasks/model/builtin_models.h"

#include <array>

#include "tasks/improve/clicker_nearest_model.h"
#include "tasks/model/builtin_identity.h"
#include "tasks/model/builtin_improve_random.h"
#include "tasks/model/builtin_induction.h"
#include "tasks/model/builtin_nearest.h"
#include "tasks/model/builtin_ngram.h"
#include "tasks/model/builtin_pcfg_search.h"
#include "tasks/model/builtin_random.h"
#include "tasks/model/builtin_sinefit.h"

namespace gpm {

namespace {

struct BuiltinEntry {
    const char* name;
    std::unique_ptr<Model> (*create)();
};

// One line per baseline; the order is the order the UI lists them in.
constexpr std::array kBuiltins = {
    BuiltinEntry{IdentityModel::kName, []() -> std::unique_ptr<Model> { return std::make_unique<IdentityModel>(); }},
    BuiltinEntry{RandomModel::kName, []() -> std::unique_ptr<Model> { return std::make_unique<RandomModel>(); }},
    BuiltinEntry{NgramModel::kName, []() -> std::unique_ptr<Model> { return std::make_unique<NgramModel>(); }},
    BuiltinEntry{InductionModel::kName, []() -> std::unique_ptr<Model> { return std::make_unique<InductionModel>(); }},
    BuiltinEntry{PcfgSearchModel::kName, []() -> std::unique_ptr<Model> { return std::make_unique<PcfgSearchModel>(); }},
    BuiltinEntry{SineFitModel::kName, []() -> std::unique_ptr<Model> { return std::make_unique<SineFitModel>(); }},
    BuiltinEntry{NearestModel::kName, []() -> std::unique_ptr<Model> { return std::make_unique<NearestModel>(); }},
    BuiltinEntry{ImproveRandomModel::kName, []() -> std::unique_ptr<Model> { return std::make_unique<ImproveRandomModel>(); }},
    BuiltinEntry{ClickerNearestModel::kName,
                 []() -> std::unique_ptr<Model> { return std::make_unique<ClickerNearestModel>(); }},
};

}  // namespace

std::vector<std::string> BuiltinModelNames() {
    std::vector<std::string> names;
    names.reserve(kBuiltins.size());
    for (const auto& entry : kBuiltins) names.emplace_back(entry.name);
    return names;
}

std::unique_ptr<Model> CreateBuiltinModel(std::string_view name) {
    for (const auto& entry : kBuiltins) {
        if (name == entry.name) return entry.create();
    }
    return nullptr;
}

}  // namespace gpm
