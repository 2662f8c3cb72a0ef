// Scenes and sessions (app/scene.h): any bytes give an AppState or an InputError; a
// scene that reads writes JSON that reads back to the same JSON. The parser reaches
// every view's scene section, so this target links the app library.
#include <cstddef>
#include <cstdint>
#include <string>

#include "app/scene.h"
#include "tasks/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    gpm::AppState state;
    try {
        state = gpm::SceneFromJson(text, "fuzz.json");
    } catch (const gpm::InputError&) {
        return 0;
    }
    const std::string written = gpm::SceneToJson(state);
    try {
        if (gpm::SceneToJson(gpm::SceneFromJson(written, "written.json")) != written) __builtin_trap();
    } catch (const gpm::InputError&) {
        __builtin_trap();  // what the program writes, it must read
    }
    return 0;
}
