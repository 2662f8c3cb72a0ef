// The context buffer: orderings, reward labels, include flags, the token budget
// keeping the best trajectories that fit, relabelling and insertion, and what an
// editor reads of each entry.
#include <doctest/doctest.h>

#include "tasks/core/error.h"
#include "tasks/improve/context_buffer.h"
#include "tasks/improve/target_return.h"

using namespace gpm;

namespace {

// A one-step CartPole trajectory whose first state is (v, 50): short lines that
// tell the entries apart.
LabelledTrajectory Short(int v, int ret) {
    Trajectory t;
    t.dims = 2;
    t.states = {v, 50, v, 55};
    t.actions = {1};
    return {t, ret};
}

Trajectory Current() {
    Trajectory t;
    t.dims = 2;
    t.states = {44, 50};
    return t;
}

ContextBuffer Three() {
    ContextBuffer buffer(ImproveTask::CartPole);
    buffer.Add(Short(60, 60));
    buffer.Add(Short(52, 52));
    buffer.Add(Short(75, 75));
    return buffer;
}

}  // namespace

TEST_CASE("improve: the buffer lays trajectories out lowest return first by default") {
    ContextBuffer buffer = Three();
    CHECK(buffer.Order() == BufferOrder::Ascending);
    CHECK(buffer.Prompt(Current(), 98) ==
          "52: 52 50, 1, 52 55\n"
          "60: 60 50, 1, 60 55\n"
          "75: 75 50, 1, 75 55\n"
          "98: 44 50, ");
    CHECK(buffer.Layout() == std::vector<int>{1, 0, 2});
}

TEST_CASE("improve: descending, collected, random and manual orderings") {
    ContextBuffer buffer = Three();
    buffer.SetOrder(BufferOrder::Descending);
    buffer.Prompt(Current(), 98);
    CHECK(buffer.Layout() == std::vector<int>{2, 0, 1});
    buffer.SetOrder(BufferOrder::Collected);
    buffer.Prompt(Current(), 98);
    CHECK(buffer.Layout() == std::vector<int>{0, 1, 2});
    buffer.SetManualOrder({2, 1, 0});
    CHECK(buffer.Order() == BufferOrder::Manual);
    buffer.Prompt(Current(), 98);
    CHECK(buffer.Layout() == std::vector<int>{2, 1, 0});
    CHECK_THROWS_WITH_AS(buffer.SetManualOrder({0, 0, 1}),
                         "manual_order: expected a permutation of the 3 entry ids 0..2, got 3 ids with a repeated or unknown one",
                         InputError);

    // Random: a permutation fixed by the seed; a new entry leaves the others' order.
    ContextBuffer random(ImproveTask::CartPole, kPaperTokenBudget, 5);
    for (int i = 0; i < 6; ++i) random.Add(Short(40 + i, 40 + i));
    random.SetOrder(BufferOrder::Random);
    random.Prompt(Current(), 98);
    const std::vector<int> first = random.Layout();
    CHECK(first == std::vector<int>{2, 4, 3, 0, 1, 5});
    random.Add(Short(50, 50));
    random.Prompt(Current(), 98);
    std::vector<int> without_new;
    for (const int id : random.Layout()) {
        if (id != 6) without_new.push_back(id);
    }
    CHECK(without_new == first);
}

TEST_CASE("improve: reward labels off writes bare trajectories and a bare query") {
    ContextBuffer buffer = Three();
    buffer.SetRewardLabels(false);
    CHECK(buffer.Prompt(Current(), 98) ==
          "52 50, 1, 52 55\n"
          "60 50, 1, 60 55\n"
          "75 50, 1, 75 55\n"
          "44 50, ");
}

TEST_CASE("improve: excluded entries leave the prompt and the best return") {
    ContextBuffer buffer = Three();
    buffer.SetIncluded(2, false);
    CHECK(buffer.BestReturn() == 60);
    CHECK(buffer.Prompt(Current(), 98) == "52: 52 50, 1, 52 55\n60: 60 50, 1, 60 55\n98: 44 50, ");
    const BufferEntryInfo info = buffer.Info(2);
    CHECK_FALSE(info.included);
    CHECK_FALSE(info.kept);
    CHECK(info.position == -1);
    CHECK_THROWS_AS(buffer.SetIncluded(3, false), InputError);
}

TEST_CASE("improve: the token budget keeps the best trajectories that fit") {
    // Each entry is "NN: V 50, 1, V 55\n" = 10 tokens by the estimate (the newline
    // is one); the query "98: 44 50, " is 6.
    ContextBuffer buffer = Three();
    CHECK(buffer.Info(0).tokens == 10);
    buffer.SetTokenBudget(6 + 2 * 10);
    PromptStats stats;
    std::string prompt;
    stats = buffer.BuildPrompt(prompt, Current(), 98);
    CHECK(prompt == "60: 60 50, 1, 60 55\n75: 75 50, 1, 75 55\n98: 44 50, ");
    CHECK(stats.kept == 2);
    CHECK(stats.Tokens() == 26);
    CHECK(stats.query_tokens == 6);
    CHECK_FALSE(buffer.Info(1).kept);
    CHECK(buffer.Info(0).position == 0);
    CHECK(buffer.Info(2).position == 1);

    // A long trajectory with the best return that does not fit is skipped; shorter
    // ones still fill the room.
    LabelledTrajectory longest = Short(90, 90);
    for (int i = 0; i < 10; ++i) {
        longest.trajectory.actions.push_back(2);
        longest.trajectory.states.insert(longest.trajectory.states.end(), {90, 50});
    }
    const int id = buffer.Add(longest);
    buffer.BuildPrompt(prompt, Current(), 98);
    CHECK_FALSE(buffer.Info(id).kept);
    CHECK(buffer.Layout() == std::vector<int>{0, 2});

    // The query grows during an episode and pushes the worst kept entry out.
    Trajectory longer = Current();
    longer.actions = {1};
    longer.states.insert(longer.states.end(), {44, 55});
    stats = buffer.BuildPrompt(prompt, longer, 98);
    CHECK(stats.query_tokens == 11);
    CHECK(buffer.Layout() == std::vector<int>{2});
    CHECK_THROWS_WITH_AS(buffer.SetTokenBudget(0), "token_budget: expected at least 1, got 0", InputError);
}

TEST_CASE("improve: a finished episode is labelled and inserted at its place; relabelling moves it") {
    ContextBuffer buffer = Three();
    buffer.Prompt(Current(), 98);
    const int id = buffer.Add(Short(70, 70));
    CHECK(buffer.Prompt(Current(), 98) ==
          "52: 52 50, 1, 52 55\n"
          "60: 60 50, 1, 60 55\n"
          "70: 70 50, 1, 70 55\n"
          "75: 75 50, 1, 75 55\n"
          "98: 44 50, ");
    CHECK(buffer.Info(id).position == 2);
    buffer.Relabel(id, 10);
    CHECK(buffer.Prompt(Current(), 98).substr(0, 20) == "10: 70 50, 1, 70 55\n");
    CHECK(buffer.Info(id).position == 0);
    CHECK(buffer.Info(id).ret == 10);
    CHECK(buffer.Info(id).steps == 1);
}

TEST_CASE("improve: the token counter in use is named, and a function can replace the estimate") {
    ContextBuffer buffer = Three();
    CHECK(buffer.Counter().Label() == "estimate (numbers + punctuation)");
    buffer.SetTokenCounter(TokenCounter::FromFunction([](std::string_view t) { return static_cast<int>(t.size()); }, "bytes"));
    CHECK(buffer.Counter().Kind() == TokenCounterKind::Function);
    CHECK(buffer.Info(0).tokens == 20);  // "60: 60 50, 1, 60 55\n"
    CHECK(TokenCounter::FromTokenizer(nullptr).Kind() == TokenCounterKind::Estimate);
}

TEST_CASE("improve: the prompt hash changes with the prompt and only with it") {
    ContextBuffer a = Three(), b = Three();
    std::string pa, pb;
    const auto ha = a.BuildPrompt(pa, Current(), 98).hash;
    CHECK(b.BuildPrompt(pb, Current(), 98).hash == ha);
    CHECK(a.BuildPrompt(pa, Current(), 99).hash != ha);
    CHECK(ha == 8380146671330718914ull);
}

TEST_CASE("improve: target returns for Grid, Marker and CartPole") {
    Rng rng(3);
    for (int i = 0; i < 100; ++i) {
        const int target = GridTargetReturn(60, rng);
        CHECK(target >= 60);
        CHECK(target <= 80);
    }
    CHECK(GridTargetReturn(95, rng) <= 100);
    CHECK(MarkerTargetReturn() == 100);
    CHECK(CartPoleTargetReturn(52, {}) == 62);
    CHECK(CartPoleTargetReturn(195, {}) == 200);
    CHECK(CartPoleTargetReturn(std::nullopt, {}) == 10);
    CartPoleTargetSettings fixed;
    fixed.fixed = 200;
    CHECK(CartPoleTargetReturn(52, fixed) == 200);
}
