#include "app/views/result_origin.h"

#include "app/models/model_chain.h"
#include "app/store/stable_hash.h"
#include "app/ui/colours.h"
#include "app/ui/symbols.h"
#include "app/ui/text.h"
#include "widgets/item_registry.h"

namespace gpm {

ModelOrigin OriginOf(const ModelSpec& spec) { return {spec.name, ServerLabel(spec)}; }

std::string PromptHash(const std::string& prompt) { return HashHex(StableHash64(prompt)); }

std::string ModelDifference(const ModelOrigin& made, const ModelOrigin& now) {
    if (made.model != now.model) return "from " + made.model + ", not " + now.model;
    if (made.server != now.server) return "from " + made.model + " at " + made.server + ", not at " + now.server;
    return "";
}

void DrawStaleNote(const std::string& reason, const std::string& again, const std::string& id) {
    if (reason.empty()) return;
    ui::WrappedText(ui::kAmber, std::string(symbols::kWarning) + " " + reason + ": " + again);
    widgets::RecordItem(id);
}

}  // namespace gpm
