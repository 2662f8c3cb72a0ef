#include "app/cli/open_store.h"

#include <cstdio>
#include <filesystem>

#include "app/cli/exit_codes.h"

namespace gpm {

OpenedStore OpenStore(const std::string& store_option, StoreUse use, const std::string& command) {
    OpenedStore opened;
    try {
        opened.path = ResolveStorePath(store_option);
        if (use != StoreUse::Create && !std::filesystem::exists(opened.path)) {
            opened.missing = true;
            if (use == StoreUse::ExistingOrNone) return opened;
            std::fprintf(stderr, "%s: no experiment store at %s\n", command.c_str(), opened.path.c_str());
            opened.exit_code = kExitBadInput;
            return opened;
        }
        opened.store = std::make_unique<ExperimentStore>(opened.path);
    } catch (const StoreError& e) {
        std::fprintf(stderr, "%s: %s\n", command.c_str(), e.what());
        // Existing stores that fail to open are a failure whoever named them (as before).
        opened.exit_code = use == StoreUse::Create && !store_option.empty() ? kExitBadInput : kExitFailure;
    }
    return opened;
}

}  // namespace gpm
