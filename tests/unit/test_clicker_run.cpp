// Clicker training driven end to end: the scripted rewarders, builtin:clicker-nearest,
// a run that is the same for a seed, a run rebuilt from its tuples, and whether the
// block ends nearer the target once the model takes over.
#include <doctest/doctest.h>

#include "tasks/core/error.h"
#include "tasks/improve/clicker_context.h"
#include "tasks/improve/clicker_nearest_model.h"
#include "tasks/improve/clicker_run.h"
#include "tasks/model/builtin_models.h"

using namespace gpm;

namespace {

ClickerLoopConfig Config(std::uint64_t seed) {
    ClickerLoopConfig config;
    config.seed = seed;
    config.scene.seed = seed;
    return config;
}

const char* kListingPrompt =
    "0: 80,49,138,109,54,133; 45,44,55\n"
    "0: 82,32,155,109,54,133; 48,59,48\n"
    "0: 82,32,155,109,54,133; 48,59,48\n"
    "1: 88,31,154,109,54,133; 45,54,43\n"
    "1: 85,36,146,109,54,133; 57,54,46\n"
    "1: 93,40,142,109,54,133; 44,52,43\n"
    "1: 90,41,140,109,54,133; ";

std::string Answer(Model& model, const std::string& prompt, std::uint64_t seed = 0) {
    CompletionRequest request;
    request.prompt = prompt;
    request.seed = seed;
    return FirstCompletion(model, request).text;
}

}  // namespace

TEST_CASE("clicker rewarder: names parse, and an unknown one lists the valid names") {
    CHECK(ParseClickerRewarder("closer-to-block") == ClickerRewarder::CloserToBlock);
    CHECK(ParseClickerRewarder("block-to-target") == ClickerRewarder::BlockToTarget);
    CHECK(ClickerRewarderNames() == std::vector<std::string>{"closer-to-block", "block-to-target"});
    CHECK_THROWS_WITH_AS(ParseClickerRewarder("closer"),
                         "rewarder: unknown 'closer'; expected one of closer-to-block, block-to-target", InputError);
}

TEST_CASE("clicker rewarder: closer-to-block clicks an approach, block-to-target a push towards the target") {
    const ClickerSceneConfig config;  // target at (220, 150)
    const ClickerSceneState start{{80, 150, 10}, {110, 150, 20}};
    const ClickerSceneState approached{{90, 150, 10}, {110, 150, 20}};
    const ClickerSceneState pushed{{110, 150, 10}, {125, 150, 20}};
    const ClickerSceneState pushed_back{{140, 150, 10}, {100, 150, 20}};
    CHECK(ClickerRewards(ClickerRewarder::CloserToBlock, config, start, approached));
    CHECK_FALSE(ClickerRewards(ClickerRewarder::CloserToBlock, config, approached, start));
    CHECK_FALSE(ClickerRewards(ClickerRewarder::BlockToTarget, config, start, approached));  // the block did not move
    CHECK(ClickerRewards(ClickerRewarder::BlockToTarget, config, start, pushed));
    CHECK_FALSE(ClickerRewards(ClickerRewarder::BlockToTarget, config, start, pushed_back));
}

TEST_CASE("clicker nearest: builtin:clicker-nearest is a registered baseline") {
    const auto model = CreateBuiltinModel("builtin:clicker-nearest");
    REQUIRE(model);
    CHECK(model->IsBaseline());
    CHECK(model->Name() == "builtin:clicker-nearest");
}

TEST_CASE("clicker nearest: the answer is the nearest rewarded tuple's action, jittered by at most 8") {
    // The query 90,41,140 is nearest 93,40,142 (squared distance 14), whose action is 44,52,43.
    ClickerNearestModel model;
    const std::string answer = Answer(model, kListingPrompt);
    CHECK(answer == "42,53,36");  // seed 0
    const auto action = DecodeClickerAction(answer).action;
    REQUIRE(action);
    CHECK(std::abs(action->move[0] - 44) <= 8);
    CHECK(std::abs(action->move[1] - 52) <= 8);
    CHECK(std::abs(action->move[2] - 43) <= 8);
    CHECK(Answer(model, kListingPrompt, 1) == "52,60,48");
}

TEST_CASE("clicker nearest: without a rewarded tuple the answer is a seeded random action; no query is an error") {
    ClickerNearestModel model;
    const std::string negatives_only =
        "0: 80,49,138,109,54,133; 45,44,55\n"
        "1: 90,41,140,109,54,133; ";
    CHECK(Answer(model, negatives_only, 7) == "99,43,20");
    CHECK(Answer(model, "1: 90,41,140,109,54,133; ", 7) == "99,43,20");
    CompletionRequest request;
    request.prompt = "input:\n1 2\noutput:\n";
    const Completion failed = FirstCompletion(model, request);
    CHECK(failed.finish_reason == "error");
    CHECK(failed.error.find("needs a clicker prompt") != std::string::npos);
}

TEST_CASE("clicker run: a scripted run with builtin:clicker-nearest is the same for a seed") {
    ClickerLoop loop(Config(3));
    ClickerNearestModel model;
    RunClickerEpisodes(loop, {&model, ClickerRewarder::BlockToTarget, nullptr}, 10);
    REQUIRE(loop.EpisodeEndDistances().size() == 10);
    const std::vector<double> expected = {97.48, 108.76, 102.35, 97.25, 91.26, 82.20, 105.09, 84.70, 76.00, 96.80};
    for (size_t e = 0; e < expected.size(); ++e) CHECK(loop.EpisodeEndDistances()[e] == doctest::Approx(expected[e]).epsilon(1e-4));
    CHECK(loop.Tuples().size() == 150);
    int rewards = 0;
    int from_model = 0;
    for (const auto& tuple : loop.Tuples()) {
        rewards += tuple.reward;
        from_model += tuple.source == ClickerActionSource::Model;
    }
    CHECK(rewards == 29);
    CHECK(from_model == 120);
    CHECK(loop.InvalidAnswerCount() == 0);
}

TEST_CASE("clicker run: a run rebuilt from its stored tuples continues exactly as the original") {
    ClickerNearestModel model;
    const ClickerDriver driver{&model, ClickerRewarder::CloserToBlock, nullptr};
    ClickerLoop original(Config(8));
    RunClickerSteps(original, driver, 52);  // halfway through episode 3, the model's second episode
    const std::vector<ClickerTuple> stored = original.Tuples();

    ClickerLoop reopened = ClickerLoop::Rebuild(Config(8), stored);
    RunClickerEpisodes(original, driver, 6);
    RunClickerEpisodes(reopened, driver, 6);
    CHECK(reopened.Tuples().size() == original.Tuples().size());
    CHECK(reopened.Tuples() == original.Tuples());
    CHECK(reopened.PendingTuple() == original.PendingTuple());
    CHECK(reopened.EpisodeEndDistances() == original.EpisodeEndDistances());
    CHECK(reopened.Trail() == original.Trail());
    CHECK(reopened.Now() == original.Now());
}

TEST_CASE("clicker run: over 20 seeds the block ends nearer the target once the model learns from clicks") {
    // A scripted 10-episode run per seed (block-to-target clicks, builtin:clicker-nearest
    // after the two exploration episodes). Figures pinned to spot changes of behaviour.
    const int seeds = 20;
    std::vector<double> mean(10, 0.0);
    ClickerNearestModel model;
    for (std::uint64_t seed = 0; seed < seeds; ++seed) {
        ClickerLoop loop(Config(seed));
        RunClickerEpisodes(loop, {&model, ClickerRewarder::BlockToTarget, nullptr}, 10);
        for (int e = 0; e < 10; ++e) mean[e] += loop.EpisodeEndDistances()[e] / seeds;
    }
    const double exploring = (mean[0] + mean[1]) / 2;
    double learning = 0;
    for (int e = 2; e < 10; ++e) learning += mean[e] / 8;
    MESSAGE("mean end distance: exploring " << exploring << ", episodes 3-10 " << learning);
    CHECK(exploring == doctest::Approx(108.56).epsilon(1e-3));
    CHECK(learning == doctest::Approx(103.43).epsilon(1e-3));
    CHECK(learning < exploring);
}
