// The sequence-improvement widgets drawn in offscreen frames: the context list
// edited with injected mouse input (drag a row, Sort, Shuffle, an include box) and
// applied to a ContextBuffer, and the CartPole, Grid and Marker drawings. Each
// widget is also saved as a PNG, at a normal and a small size, under
// build/improve-widgets/ for a person to look at (not compared with goldens).
#include <doctest/doctest.h>

#include <cfloat>
#include <filesystem>
#include <functional>
#include <numeric>

#include <imgui.h>

#include "app/ui_host.h"
#include "render/png.h"
#include "tasks/improve/context_buffer.h"
#include "tasks/improve/marker_in_cup.h"
#include "tasks/improve/online_loop.h"
#include "widgets/cartpole_draw.h"
#include "widgets/context_list.h"
#include "widgets/context_list_buffer.h"
#include "widgets/grid_world_draw.h"
#include "widgets/item_registry.h"
#include "widgets/marker_draw.h"

using namespace gpm;

namespace {

// An offscreen host drawing one window that fills the frame with `body` in it.
class WidgetFrames {
public:
    explicit WidgetFrames(render::Size size = {900, 600}) {
        std::string error;
        m_host = UiHost::CreateOffscreen(size, &error);
        REQUIRE_MESSAGE(m_host, error);
        widgets::ClearItemRegistry();
        widgets::EnableItemRegistry(true);
    }
    ~WidgetFrames() { widgets::EnableItemRegistry(false); }

    ImGuiIO& IO() { return m_host->IO(); }
    void Frame(const std::function<void()>& body) {
        IO();
        m_host->Fonts().Require("\xC2\xB1\xC2\xB0");
        m_host->Fonts().RebuildIfNeeded(&m_host->Backend());
        REQUIRE(m_host->Backend().NewFrame());
        IO().DeltaTime = 1.0f / 60.0f;
        ImGui::NewFrame();
        ImGui::SetNextWindowPos(ImVec2(0, 0));
        ImGui::SetNextWindowSize(IO().DisplaySize);
        ImGui::Begin("improve widgets", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoSavedSettings);
        body();
        ImGui::End();
        ImGui::Render();
        m_host->Backend().RenderDrawData(ImGui::GetDrawData());
    }
    ImVec2 Where(const std::string& name) {
        const widgets::RecordedItem* item = widgets::FindRecordedItem(name);
        REQUIRE_MESSAGE(item, "no widget recorded as " << name);
        return item->Centre();
    }
    void Click(const std::string& name, const std::function<void()>& body) {
        IO().MousePos = Where(name);
        Frame(body);
        IO().MouseDown[0] = true;
        Frame(body);
        IO().MouseDown[0] = false;
        Frame(body);
    }
    // The top-left w x h of the last frame, as a PNG in the build folder.
    void Save(const std::string& name, int w, int h) {
        const render::Image full = m_host->Capture();
        render::Image crop;
        crop.width = std::min(w, full.width);
        crop.height = std::min(h, full.height);
        crop.rgba.resize(static_cast<size_t>(crop.width) * static_cast<size_t>(crop.height) * 4);
        for (int y = 0; y < crop.height; ++y)
            std::copy_n(full.rgba.begin() + (static_cast<std::ptrdiff_t>(y) * full.width) * 4, crop.width * 4,
                        crop.rgba.begin() + (static_cast<std::ptrdiff_t>(y) * crop.width) * 4);
        const std::filesystem::path dir = std::filesystem::path(GPM_BINARY_DIR) / "improve-widgets";
        std::filesystem::create_directories(dir);
        std::string error;
        CHECK_MESSAGE(render::WritePng((dir / (name + ".png")).string(), crop, &error), error);
    }

private:
    std::unique_ptr<UiHost> m_host;
};

// A CartPole buffer: the first `count` random episodes of a seeded loop.
ContextBuffer CartPoleBuffer(int count, int budget) {
    OnlineSettings settings;
    settings.task = ImproveTask::CartPole;
    settings.seed = 5;
    settings.random_episodes = count;
    settings.model_episodes = 0;
    OnlineLoop loop(settings, nullptr);
    loop.Run();
    ContextBuffer buffer(ImproveTask::CartPole, budget, 5);
    for (const EpisodeRecord& e : loop.Finished()) buffer.Add({e.trajectory, e.ret});
    return buffer;
}

std::vector<int> Ids(const std::vector<widgets::ContextEntry>& rows) {
    std::vector<int> ids;
    for (const auto& r : rows) ids.push_back(r.id);
    return ids;
}

}  // namespace

TEST_CASE("context list: drag, sort, shuffle and include edit a ContextBuffer") {
    WidgetFrames frames;
    ContextBuffer buffer = CartPoleBuffer(5, 400);
    std::string prompt;
    Trajectory query;
    query.dims = 2;
    query.states = {50, 50};
    int used = buffer.BuildPrompt(prompt, query, 60).Tokens();
    std::vector<widgets::ContextEntry> rows = widgets::ContextEntriesOf(buffer);
    REQUIRE(rows.size() == 5);
    int kept = 0;
    for (const auto& r : rows) kept += r.kept;
    CHECK(kept < 5);  // the budget leaves at least one out
    CHECK(kept > 0);

    widgets::ContextListState state;
    widgets::ContextEdit last;
    const auto body = [&] {
        const widgets::ContextListOptions options = widgets::ContextOptionsOf(buffer, used);
        const widgets::ContextEdit edit = widgets::ContextList("context", rows, state, options);
        if (edit.Any()) {
            last = edit;
            widgets::ApplyContextEdit(buffer, edit, 99);
            used = buffer.BuildPrompt(prompt, query, 60).Tokens();
            rows = widgets::ContextEntriesOf(buffer);
        }
    };
    frames.Frame(body);
    frames.Frame(body);
    frames.Save("context_list", 640, 260);

    // Drag row 0 onto row 2: it moves below the old row 2.
    const std::vector<int> before = Ids(rows);
    const ImVec2 from = frames.Where("context/entry/0");
    const ImVec2 to = frames.Where("context/entry/2");
    frames.IO().MousePos = from;
    frames.Frame(body);
    frames.IO().MouseDown[0] = true;
    frames.Frame(body);
    for (int i = 1; i <= 8; ++i) {
        const float t = static_cast<float>(i) / 8.0f;
        frames.IO().MousePos = ImVec2(from.x + (to.x - from.x) * t, from.y + (to.y - from.y) * t);
        frames.Frame(body);
    }
    frames.IO().MouseDown[0] = false;
    frames.Frame(body);
    frames.Frame(body);
    REQUIRE(last.order);
    CHECK(*last.order == std::vector<int>{before[1], before[2], before[0], before[3], before[4]});
    CHECK(buffer.Order() == BufferOrder::Manual);
    CHECK(buffer.ManualOrder() == *last.order);
    CHECK(Ids(rows) == *last.order);

    // Sort descending, then ascending.
    last = {};
    frames.Click("context/sort_down", body);
    REQUIRE(last.sort);
    CHECK(*last.sort == widgets::ContextSort::Descending);
    CHECK(buffer.Order() == BufferOrder::Descending);
    for (size_t i = 1; i < rows.size(); ++i)
        if (rows[i].kept && rows[i - 1].kept) CHECK(rows[i - 1].value >= rows[i].value);
    last = {};
    frames.Click("context/sort_up", body);
    REQUIRE(last.sort);
    CHECK(*last.sort == widgets::ContextSort::Ascending);
    CHECK(buffer.Order() == BufferOrder::Ascending);

    // Shuffle: a manual order, a permutation of every entry.
    last = {};
    frames.Click("context/shuffle", body);
    REQUIRE(last.sort);
    CHECK(*last.sort == widgets::ContextSort::Shuffle);
    CHECK(buffer.Order() == BufferOrder::Manual);
    std::vector<int> sorted = buffer.ManualOrder();
    std::sort(sorted.begin(), sorted.end());
    CHECK(sorted == std::vector<int>{0, 1, 2, 3, 4});

    // Untick row 1's include box.
    last = {};
    const int id1 = rows[1].id;
    frames.Click("context/include/1", body);
    REQUIRE(last.toggled);
    CHECK(*last.toggled == id1);
    CHECK_FALSE(last.included);
    CHECK_FALSE(buffer.Info(id1).included);

    // The labels toggle.
    last = {};
    frames.Click("context/labels", body);
    REQUIRE(last.labels);
    CHECK_FALSE(*last.labels);
    CHECK_FALSE(buffer.RewardLabels());
    frames.Save("context_list_edited", 640, 260);
}

TEST_CASE("context list: the order a drop makes, and a small list stays usable") {
    std::vector<widgets::ContextEntry> rows(4);
    for (int i = 0; i < 4; ++i) rows[static_cast<size_t>(i)].id = 10 + i;
    CHECK(widgets::MovedOrder(rows, 0, 2) == std::vector<int>{11, 12, 10, 13});
    CHECK(widgets::MovedOrder(rows, 3, 0) == std::vector<int>{13, 10, 11, 12});
    CHECK(widgets::MovedOrder(rows, 1, 9) == std::vector<int>{10, 11, 12, 13});

    WidgetFrames frames({320, 240});
    ContextBuffer buffer = CartPoleBuffer(6, 300);
    std::string prompt;
    Trajectory query;
    query.dims = 2;
    query.states = {50, 50};
    const int used = buffer.BuildPrompt(prompt, query, 60).Tokens();
    const std::vector<widgets::ContextEntry> entries = widgets::ContextEntriesOf(buffer);
    widgets::ContextListState state;
    const auto body = [&] { widgets::ContextList("context", entries, state, widgets::ContextOptionsOf(buffer, used)); };
    frames.Frame(body);
    frames.Frame(body);
    CHECK(widgets::FindRecordedItem("context/entry/0"));
    CHECK(widgets::FindRecordedItem("context/budget"));
    frames.Save("context_list_small", 320, 240);
}

TEST_CASE("improve widgets: CartPole, Grid and Marker drawings at a normal and a small size") {
    WidgetFrames frames({900, 600});

    // CartPole: leaning right near its limit, pushed right.
    widgets::CartPoleView cart;
    cart.x = 0.8;
    cart.theta = widgets::CartPoleThetaFromObservation(88);
    cart.step = 57;
    cart.action = CartPole::kRight;
    CHECK(widgets::CartPoleThetaFromObservation(50) == doctest::Approx(0.0));
    CHECK(widgets::CartPoleThetaFromObservation(100) == doctest::Approx(CartPole::kThetaLimit));
    frames.Frame([&] { widgets::DrawCartPole("cart", cart, ImVec2(420, 220)); });
    frames.Save("cartpole", 430, 230);
    frames.Frame([&] { widgets::DrawCartPole("cart", cart, ImVec2(180, 100)); });
    frames.Save("cartpole_small", 190, 110);

    // Grid: eight random paths and one running.
    OnlineSettings settings;
    settings.task = ImproveTask::Grid;
    settings.seed = 4;
    settings.random_episodes = 9;
    settings.model_episodes = 0;
    OnlineLoop loop(settings, nullptr);
    loop.Run();
    widgets::GridWorldView grid;
    grid.goal = loop.GridGoal();
    for (size_t i = 0; i + 1 < loop.Finished().size(); ++i) grid.paths.push_back(&loop.Finished()[i].trajectory);
    grid.current = &loop.Finished().back().trajectory;
    widgets::GridWorldHover hover;
    frames.Frame([&] { hover = widgets::DrawGridWorld("grid", grid, ImVec2(360, 360)); });
    frames.Save("grid_world", 370, 370);
    frames.Frame([&] { widgets::DrawGridWorld("grid", grid, ImVec2(140, 140)); });
    frames.Save("grid_world_small", 150, 150);
    CHECK_FALSE(hover.hovered);

    // Marker: the four cut copies and the expert, coloured by return.
    const MarkerInCup cup(MarkerGoals()[0]);
    const std::vector<LabelledTrajectory> cuts = cup.CutContext();
    const Trajectory expert = cup.Expert();
    widgets::MarkerView marker;
    marker.goal = cup.Goal();
    for (const auto& c : cuts) marker.lines.push_back({&c.trajectory, c.ret});
    marker.lines.push_back({&expert, cup.Return(expert)});
    widgets::MarkerViewState marker_state;
    for (int i = 0; i < 3; ++i)
        frames.Frame([&] { widgets::DrawMarkerTrajectories("marker", marker, marker_state, ImVec2(760, 330)); });
    frames.Save("marker", 770, 340);
    widgets::MarkerViewState small_state;
    for (int i = 0; i < 3; ++i)
        frames.Frame([&] { widgets::DrawMarkerTrajectories("marker", marker, small_state, ImVec2(320, 340)); });
    frames.Save("marker_small", 330, 350);
}
