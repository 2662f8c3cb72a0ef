#pragma once
// Drives a Workbench offscreen the way a user would: frames are drawn offscreen
// (render::CreateOffscreenBackend: the software rasteriser, or GPM_OFFSCREEN's) and
// input is injected through ImGuiIO (ImGui 1.86: MousePos, MouseDown[], KeysDown[]).
// Widgets are found by the names they record in the test item registry.
#include <doctest/doctest.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>

#include "app/sources/arc_source.h"
#include "app/ui_host.h"
#include "app/views/arc/arc_view.h"
#include "app/workbench.h"
#include "widgets/item_registry.h"

namespace gpm::testing {

inline std::string DemoDir() { return std::string(GPM_SOURCE_DIR) + "/assets/demo/arc"; }

// An empty experiment store for the window's sweeps ($GPM_STORE); its path.
inline std::string FreshStore(const char* name) {
    const std::string path = std::string(GPM_BINARY_DIR) + "/" + name + ".sqlite";
    for (const char* suffix : {"", "-wal", "-shm"}) std::remove((path + suffix).c_str());
    setenv("GPM_STORE", path.c_str(), 1);
    return path;
}

class UiDriver {
public:
    explicit UiDriver(AppState state = {}, render::Size size = {1280, 800}) {
        std::string error;
        host = UiHost::CreateOffscreen(size, &error);
        REQUIRE_MESSAGE(host, error);
        widgets::ClearItemRegistry();
        widgets::EnableItemRegistry(true);
        wb = std::make_unique<Workbench>(state, RegisteredViews(LoadArcSource(DemoDir(), "", "all")));
        Frame();
        Frame();
    }
    ~UiDriver() {
        wb.reset();
        widgets::EnableItemRegistry(false);
    }

    void Frame() { host->Frame(*wb); }
    // The ARC view of the window.
    ArcView& Arc() {
        auto* arc = dynamic_cast<ArcView*>(wb->FindView("arc"));
        REQUIRE(arc);
        return *arc;
    }
    ImGuiIO& IO() { return host->IO(); }

    ImVec2 Where(const std::string& name) {
        const widgets::RecordedItem* item = widgets::FindRecordedItem(name);
        REQUIRE_MESSAGE(item, "no widget recorded as " << name);
        return item->Centre();
    }
    // Move over one frame, press on the next, release on the one after.
    void Click(const std::string& name, int button = 0) {
        IO().MousePos = Where(name);
        Frame();
        IO().MouseDown[button] = true;
        Frame();
        IO().MouseDown[button] = false;
        Frame();
    }
    // The same with the right button: an item's context menu.
    void RightClick(const std::string& name) { Click(name, 1); }
    // Clicks the + button of a number field (ui::IntField, recorded as "field/LABEL").
    void Increment(const std::string& label) {
        const widgets::RecordedItem* item = widgets::FindRecordedItem("field/" + label);
        REQUIRE_MESSAGE(item, "no number field " << label);
        const float button = item->max.y - item->min.y;  // ImGui's step buttons are square
        IO().MousePos = ImVec2(item->max.x - button * 0.5f, item->Centre().y);
        Frame();
        IO().MouseDown[0] = true;
        Frame();
        IO().MouseDown[0] = false;
        Frame();
    }
    // Presses on `from`, moves in steps onto `to` and lets go there (drag and drop).
    void Drag(const std::string& from_name, const std::string& to_name) {
        const ImVec2 from = Where(from_name);
        const ImVec2 to = Where(to_name);
        IO().MousePos = from;
        Frame();
        IO().MouseDown[0] = true;
        Frame();
        for (int i = 1; i <= 8; ++i) {
            const float t = static_cast<float>(i) / 8.0f;
            IO().MousePos = ImVec2(from.x + (to.x - from.x) * t, from.y + (to.y - from.y) * t);
            Frame();
        }
        IO().MouseDown[0] = false;
        Frame();
        Frame();
    }

    void Key(int key, bool ctrl = false) {
        IO().KeyCtrl = ctrl;
        IO().KeysDown[key] = true;
        Frame();
        IO().KeysDown[key] = false;
        IO().KeyCtrl = false;
        Frame();
    }
    void Type(const std::string& name, const std::string& text) {
        Click(name);
        IO().AddInputCharactersUTF8(text.c_str());
        Frame();
        Frame();
    }

    // Frames while `busy()` holds, then one more: a worker's result is shown by the
    // frame after it finished. Bounded by a minute of wall time, not by a count of
    // frames (their speed depends on the renderer); a frame every millisecond at most.
    void FramesWhile(const std::function<bool()>& busy) {
        const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
        while (busy() && std::chrono::steady_clock::now() < give_up) {
            Frame();
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        Frame();
    }
    // Frames until the ARC view's job (a prediction, a sweep) is done; bounded.
    void WaitForJob() {
        FramesWhile([this] { return Arc().JobRunning(); });
        REQUIRE_FALSE(Arc().JobRunning());
    }
    // Whether the next frame draws the widget recorded as `name`.
    bool Shows(const std::string& name) {
        widgets::ClearItemRegistry();
        Frame();
        return widgets::FindRecordedItem(name) != nullptr;
    }

    std::unique_ptr<UiHost> host;
    std::unique_ptr<Workbench> wb;
};

}  // namespace gpm::testing
