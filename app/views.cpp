#include "app/sources/arc_source.h"
#include "app/view.h"
#include "app/views/arc/arc_view.h"
#include "app/views/complete_loops.h"
#include "app/views/complete_sinusoid.h"
#include "app/views/complete_sinusoid_sweep.h"
#include "app/views/complete_sweeping.h"
#include "app/views/clicker/clicker_view.h"
#include "app/views/improve/improve_view.h"
#include "app/views/pcfg_sweep_view.h"
#include "app/views/pcfg_view.h"

namespace gpm {

void View::Select(ViewHost&, const nlohmann::json& selection) {
    JsonFields fields(selection, "selection: " + Name());
    LoadState(fields);
    fields.RejectUnknown();
}

std::vector<std::unique_ptr<View>> CreateViews(std::shared_ptr<const ArcSource> arc) {
    std::vector<std::unique_ptr<View>> views;
    // One line per view, in the order the navigator lists them.
    views.push_back(std::make_unique<ArcView>(std::move(arc)));
    views.push_back(std::make_unique<SinusoidView>());
    views.push_back(std::make_unique<SinusoidSweepView>());
    views.push_back(std::make_unique<LoopsView>());
    views.push_back(std::make_unique<SweepingView>());
    views.push_back(std::make_unique<PcfgView>());
    views.push_back(std::make_unique<PcfgSweepView>());
    views.push_back(std::make_unique<CartPoleView>());
    views.push_back(std::make_unique<GridView>());
    views.push_back(std::make_unique<MarkerView>());
    views.push_back(std::make_unique<ClickerView>());
    return views;
}

ViewCatalog RegisteredViews(ArcSource arc) { return RegisteredViews(std::make_shared<const ArcSource>(std::move(arc))); }

ViewCatalog RegisteredViews(std::shared_ptr<const ArcSource> arc) {
    return {[arc] { return CreateViews(arc); }, arc->label};
}

}  // namespace gpm
