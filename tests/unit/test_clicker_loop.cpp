// Clicker training loop on its virtual clock: steps every 2 s, resets every 30 s,
// two random episodes, presses, the model step split into request and answer, and
// rebuilding from stored tuples.
#include <doctest/doctest.h>

#include "tasks/core/error.h"
#include "tasks/improve/clicker_loop.h"

using namespace gpm;

namespace {

ClickerLoopConfig Config(std::uint64_t seed = 1) {
    ClickerLoopConfig config;
    config.seed = seed;
    config.scene.seed = seed;
    return config;
}

}  // namespace

TEST_CASE("clicker loop: the first step is taken at time 0, the next 2 s later") {
    ClickerLoop loop(Config());
    CHECK(loop.StepsTaken() == 0);
    CHECK(loop.Advance(0) == 0.0);
    CHECK(loop.StepsTaken() == 1);
    CHECK(loop.Tuples().empty());  // the first action's reward is not known yet
    REQUIRE(loop.PendingTuple());
    CHECK(loop.PendingTuple()->time == 0.0);
    CHECK(loop.TimeLeftInStep() == 2.0);

    loop.Advance(1.5);
    CHECK(loop.StepsTaken() == 1);
    CHECK(loop.TimeLeftInStep() == 0.5);
    loop.Advance(0.5);
    CHECK(loop.StepsTaken() == 2);
    REQUIRE(loop.Tuples().size() == 1);
    CHECK(loop.PendingTuple()->time == 2.0);
    CHECK(loop.Now() == 2.0);
}

TEST_CASE("clicker loop: an episode is 15 steps; at 30 s the scene resets and episode 1 begins") {
    ClickerLoop loop(Config());
    loop.Advance(28);
    CHECK(loop.StepsTaken() == 15);
    CHECK(loop.Episode() == 0);
    CHECK(loop.EpisodeEndDistances().empty());
    loop.Advance(2);
    CHECK(loop.StepsTaken() == 16);
    CHECK(loop.Episode() == 1);
    CHECK(loop.Tuples().size() == 15);
    CHECK(loop.Tuples().back().episode == 0);
    CHECK(loop.Tuples().back().time == 28.0);
    CHECK(loop.PendingTuple()->episode == 1);
    CHECK(loop.PendingTuple()->time == 30.0);
    // The new episode's first observation is the reset scene's.
    CHECK(loop.PendingTuple()->observation.effector == std::array<int, 3>{80, 150, 10});
    CHECK(loop.EpisodeEndDistances().size() == 1);
}

TEST_CASE("clicker loop: the first two episodes explore at random; at 60 s the loop waits for the model") {
    ClickerLoop loop(Config());
    loop.Advance(59.9);
    CHECK(loop.StepsTaken() == 30);
    CHECK_FALSE(loop.WaitingForModel());
    CHECK(loop.Advance(0.1 + 5.0) == doctest::Approx(5.0));  // 5 s unused: scene time stands still
    CHECK(loop.WaitingForModel());
    CHECK(loop.Now() == 60.0);
    CHECK(loop.StepsTaken() == 30);
    CHECK(loop.TimeLeftInStep() == 0.0);
    CHECK(loop.Tuples().size() == 30);
    for (const auto& tuple : loop.Tuples()) CHECK(tuple.source == ClickerActionSource::Explore);
    CHECK(loop.EpisodeEndDistances().size() == 2);
    // Random actions vary: not all the same as the first.
    int different = 0;
    for (const auto& tuple : loop.Tuples()) different += tuple.action != loop.Tuples().front().action;
    CHECK(different > 20);
}

TEST_CASE("clicker loop: the step length is configurable; the last step of an episode ends with it") {
    ClickerLoopConfig config = Config();
    config.step_seconds = 4;
    ClickerLoop loop(config);
    CHECK(loop.StepsPerEpisode() == 8);  // at 0, 4, ..., 28 s
    loop.Advance(28);
    CHECK(loop.StepsTaken() == 8);
    CHECK(loop.TimeLeftInStep() == 2.0);
    loop.Advance(2);
    CHECK(loop.Episode() == 1);
    CHECK(loop.StepsTaken() == 9);
}

TEST_CASE("clicker loop: settings out of range are rejected naming the field") {
    ClickerLoopConfig config;
    config.step_seconds = 0.1;
    CHECK_THROWS_WITH_AS(ClickerLoop{config}, "step_seconds: 0.1 is outside 0.25..10 seconds", InputError);
    config.step_seconds = 12;
    CHECK_THROWS_WITH_AS(ClickerLoop{config}, "step_seconds: 12 is outside 0.25..10 seconds", InputError);
    config.step_seconds = 2;
    config.episode_seconds = 1;
    CHECK_THROWS_WITH_AS(ClickerLoop{config}, "episode_seconds: 1 is outside 2..600 seconds", InputError);
    config.episode_seconds = 30;
    config.explore_episodes = -1;
    CHECK_THROWS_WITH_AS(ClickerLoop{config}, "explore_episodes: -1 is outside 0..100", InputError);
    ClickerLoop loop(Config());
    CHECK_THROWS_WITH_AS(loop.Advance(-1), "seconds: -1 must be a finite number >= 0", InputError);
}

TEST_CASE("clicker loop: a press rewards exactly the most recent action") {
    ClickerLoop loop(Config());
    CHECK_FALSE(loop.Press());  // nothing has moved yet
    loop.Advance(0);            // action 0
    loop.Advance(2);            // action 1
    loop.Advance(1);
    CHECK(loop.Press());        // during action 1's step
    loop.Advance(1);            // action 2
    loop.Advance(2);            // action 3
    REQUIRE(loop.Tuples().size() == 3);
    CHECK(loop.Tuples()[0].reward == 0);  // never pressed: 0
    CHECK(loop.Tuples()[1].reward == 1);
    CHECK(loop.Tuples()[2].reward == 0);
    CHECK(loop.RewardsThisEpisode() == 1);
    // The trail: the start, then one point per move; the move of action 1 is marked.
    REQUIRE(loop.Trail().size() == 5);
    CHECK(loop.Trail()[0].start);
    CHECK_FALSE(loop.Trail()[1].rewarded);
    CHECK(loop.Trail()[2].rewarded);
    CHECK_FALSE(loop.Trail()[3].rewarded);
}

TEST_CASE("clicker loop: two presses in one step count once") {
    ClickerLoop loop(Config());
    loop.Advance(0);
    CHECK(loop.Press());
    loop.Advance(0.5);
    CHECK_FALSE(loop.Press());
    CHECK(loop.RewardsThisEpisode() == 1);
    loop.Advance(1.5);
    CHECK(loop.Tuples().at(0).reward == 1);
    CHECK(loop.Press());  // the next step is a new one
    CHECK(loop.RewardsThisEpisode() == 2);
}

TEST_CASE("clicker loop: the model step is a request to run anywhere and an answer handed back") {
    ClickerLoop loop(Config());
    loop.Advance(60);
    REQUIRE(loop.WaitingForModel());
    CHECK_FALSE(loop.Press());  // the previous step's reward is already final

    const auto pending = loop.PendingRequest();
    REQUIRE(pending);
    CHECK(pending->step == 30);
    const std::string query = FormatClickerQuery(loop.Scene().Observe());
    CHECK(pending->request.prompt.ends_with("\n" + query));
    CHECK(pending->request.stop == std::vector<std::string>{"\n"});
    CHECK(pending->request.max_tokens == 16);
    // Nobody pressed: no positives, so the 4 most recent negatives (tuples 26..29).
    CHECK(pending->context.positives == 0);
    CHECK(pending->context.included == std::vector<size_t>{26, 27, 28, 29});

    CHECK_FALSE(loop.ApplyAnswer(29, "45,54,43").accepted);  // a stale answer is ignored
    CHECK(loop.WaitingForModel());
    const ClickerAnswerResult result = loop.ApplyAnswer(30, "45,54,43");
    CHECK(result.accepted);
    CHECK(result.valid);
    CHECK_FALSE(loop.WaitingForModel());
    CHECK(loop.PendingTuple()->action == ClickerAction{{45, 54, 43}});
    CHECK(loop.PendingTuple()->source == ClickerActionSource::Model);
    CHECK(loop.PendingTuple()->time == 60.0);
    CHECK(loop.TimeLeftInStep() == 2.0);  // the clock resumes where it stood
    CHECK_FALSE(loop.ApplyAnswer(30, "45,54,43").accepted);
}

TEST_CASE("clicker loop: an invalid answer is counted and replaced by a seeded random action") {
    ClickerLoop loop(Config());
    loop.Advance(60);
    const ClickerAnswerResult words = loop.ApplyAnswer(30, "move to the left");
    CHECK(words.accepted);
    CHECK_FALSE(words.valid);
    CHECK(words.error == "expected 3 numbers separated by commas, got 1");
    CHECK(loop.PendingTuple()->source == ClickerActionSource::Fallback);
    CHECK(loop.PendingTuple()->action == words.action);
    CHECK(loop.InvalidAnswerCount() == 1);

    loop.Advance(2);
    Completion failed;
    failed.error = "timeout";
    const ClickerAnswerResult error = loop.ApplyCompletion(31, failed);
    CHECK(error.error == "model error: timeout");
    CHECK(loop.InvalidAnswerCount() == 2);
    REQUIRE(loop.InvalidAnswers().size() == 2);
    CHECK(loop.InvalidAnswers()[0].step == 30);
    CHECK(loop.InvalidAnswers()[0].text == "move to the left");

    // The fallback is seeded: the same run falls back to the same action.
    ClickerLoop again(Config());
    again.Advance(60);
    CHECK(again.ApplyAnswer(30, "").action == words.action);
}

TEST_CASE("clicker loop: rebuilt from its tuples, a run stands where it was") {
    ClickerLoop loop(Config(4));
    loop.Advance(10);
    loop.Press();
    loop.Advance(21);  // into episode 1
    const ClickerLoop rebuilt = ClickerLoop::Rebuild(Config(4), loop.Tuples());
    CHECK(rebuilt.Tuples() == loop.Tuples());
    CHECK(rebuilt.StepsTaken() == loop.StepsTaken() - 1);  // the pending action is not stored yet
    CHECK(rebuilt.Now() == 30.0);                          // its step is due
    CHECK(rebuilt.EpisodeEndDistances().empty());          // episode 0 ends when that step is taken
    CHECK(rebuilt.RewardsThisEpisode() == 1);
}

TEST_CASE("clicker loop: tuples that do not fit the run are rejected naming the tuple and field") {
    ClickerLoop loop(Config(4));
    loop.Advance(8);
    std::vector<ClickerTuple> tuples = loop.Tuples();
    REQUIRE(tuples.size() == 4);

    auto moved = tuples;
    moved[2].time = 5.0;
    CHECK_THROWS_WITH_AS(ClickerLoop::Rebuild(Config(4), moved),
                         "tuples[2].time: 5 s, expected 4 s for step 2 (another step or episode length?)", InputError);
    auto seen = tuples;
    seen[1].observation.effector[0] += 1;
    CHECK_THROWS_AS(ClickerLoop::Rebuild(Config(4), seen), InputError);
    auto reward = tuples;
    reward[3].reward = 2;
    CHECK_THROWS_WITH_AS(ClickerLoop::Rebuild(Config(4), reward), "tuples[3].reward: 2, expected 0 or 1", InputError);
    auto source = tuples;
    source[0].source = ClickerActionSource::Model;
    CHECK_THROWS_WITH_AS(ClickerLoop::Rebuild(Config(4), source),
                         "tuples[0].source: model, expected explore in episode 0", InputError);
    // Another seed gives other noise on the block: the replay notices.
    CHECK_THROWS_AS(ClickerLoop::Rebuild(Config(5), tuples), InputError);
}
