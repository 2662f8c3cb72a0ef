#pragma once
// The clicker-training loop on a virtual clock: the caller passes scene time in
// (Advance), nothing inside reads a wall clock, so a run is a pure function of its
// config, the answers it is given and the moments of the presses.
//
// Schedule. Steps happen every step_seconds (default 2 s) of scene time; an
// episode lasts episode_seconds (default 30 s), so its steps are at offsets
// 0, 2, ..., 28 s and the last step's window ends at the episode's end. At each step:
//   1. the previous action's reward is final (1 if pressed during its window, else 0)
//      and its tuple is appended to Tuples();
//   2. at an episode's first step (after the first episode) the ending episode's
//      block-to-target distance is recorded and the scene is reset;
//   3. the action for the current observation is chosen: seeded random during the
//      first explore_episodes (default 2) episodes, else the model's.
// Model steps. The loop does not call a model itself: at a model step it waits
// (WaitingForModel()), and scene time stands still until ApplyAnswer(), so a slow
// model never shortens the person's window. PendingRequest() builds the request on
// the caller's thread; the caller may run the Model anywhere and hand the text back.
// RunClickerSteps (clicker_run.h) does both synchronously.
//
// Presses. Press() rewards the most recent action while its step lasts; a second
// press in the same step, a press before the first action, and a press while the
// loop waits for the model (the previous reward is already final) do not count.
//
// Randomness. Exploration actions use Rng::Derive(seed, step index), fallbacks for
// invalid answers Rng::Derive(seed ^ kFallbackStream, step index), so no generator
// state has to be stored: Rebuild() replays stored tuples and continues exactly as
// the original run would have.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tasks/improve/clicker_context.h"
#include "tasks/improve/clicker_scene.h"
#include "tasks/improve/clicker_tuple.h"
#include "tasks/model/model.h"

namespace gpm {

struct ClickerLoopConfig {
    std::uint64_t seed = 0;  // exploration, fallbacks, model request seeds
    double step_seconds = 2.0;      // 0.25..10
    double episode_seconds = 30.0;  // step_seconds..600
    int explore_episodes = 2;       // 0..100
    int answer_max_tokens = 16;     // of a model request; 1..1000
    ClickerSceneConfig scene;       // scene.seed is the noise's own seed
    ClickerContextOptions context;
};
// Throws InputError naming the field ("step_seconds: 0.1 is outside 0.25..10").
void ValidateClickerLoopConfig(const ClickerLoopConfig& config);

// A point of the end-effector's trail: where it was after a move (or an episode's
// start), and whether that move has been rewarded (so far, for the current step).
struct ClickerTrailPoint {
    ClickerVec3 effector;
    int episode = 0;
    bool start = false;  // an episode's reset position; no move led here
    bool rewarded = false;
    bool operator==(const ClickerTrailPoint&) const = default;
};

// What the caller runs on the model for the waiting step.
struct ClickerModelRequest {
    std::uint64_t step = 0;  // the step index to hand back to ApplyAnswer
    CompletionRequest request;
    ClickerContext context;
};

struct ClickerAnswerResult {
    bool accepted = false;  // false: the loop was not waiting for this step (stale answer)
    bool valid = false;     // decoded; else the fallback action was taken
    ClickerAction action;
    std::string error;      // why the answer was invalid
};

struct ClickerInvalidAnswer {
    std::uint64_t step = 0;
    std::string text;
    std::string reason;
};

class ClickerLoop {
public:
    explicit ClickerLoop(const ClickerLoopConfig& config);  // validates; time 0, step 0 due

    // Replays stored tuples (in order, as Tuples() gave them) and continues after the
    // last: the clock stands at the next step's time, which the next Advance takes.
    // Throws InputError naming tuples[i].field when a tuple does not fit the config
    // (time, episode, reward, action, source, or an observation the replayed scene
    // does not give: another seed or scene).
    static ClickerLoop Rebuild(const ClickerLoopConfig& config, std::span<const ClickerTuple> tuples);

    // Moves the clock forward, taking every step that falls due (a step due exactly
    // at the new time is taken). Returns the seconds not used because the loop began
    // waiting for the model (0 otherwise). Throws InputError for a negative or
    // non-finite `seconds`.
    double Advance(double seconds);

    // ---- the model step
    bool WaitingForModel() const { return m_waiting; }
    // The request for the waiting step (nullopt when not waiting): the context of
    // all final tuples and the current observation, temperature 0, stop "\n",
    // answer_max_tokens, seed derived from the config's seed and the step.
    std::optional<ClickerModelRequest> PendingRequest() const;
    // Decodes the answer and takes the step. An invalid answer (or a completion with
    // an error) is counted, its reason kept, and replaced by a seeded random action
    // (source Fallback).
    ClickerAnswerResult ApplyAnswer(std::uint64_t step, std::string_view text);
    ClickerAnswerResult ApplyCompletion(std::uint64_t step, const Completion& completion);

    // ---- the clicker
    bool Press();
    bool CanPress() const { return m_pending && !m_pending_rewarded && !m_waiting; }

    // ---- what the app shows and stores
    const ClickerLoopConfig& Config() const { return m_config; }
    const ClickerScene& Scene() const { return m_scene; }
    double Now() const { return static_cast<double>(m_now_us) / 1e6; }
    // The episode of the most recent step (a rebuilt loop: its last tuple's, until
    // the next step is taken).
    int Episode() const { return m_episode; }
    std::uint64_t StepsTaken() const { return m_steps; }     // actions applied so far
    int StepsPerEpisode() const { return static_cast<int>(m_steps_per_episode); }
    bool Exploring() const { return m_episode < m_config.explore_episodes; }
    // Seconds until the current step's window closes (0 while waiting for the model).
    double TimeLeftInStep() const;
    int RewardsThisEpisode() const;
    // Final tuples, in order; store Tuples()[stored..] as they come.
    const std::vector<ClickerTuple>& Tuples() const { return m_tuples; }
    // The most recent action, not yet final (its reward says whether it was pressed).
    const std::optional<ClickerTuple>& PendingTuple() const { return m_pending; }
    const std::vector<ClickerTrailPoint>& Trail() const { return m_trail; }
    // The block's distance to the target at each finished episode's end.
    const std::vector<double>& EpisodeEndDistances() const { return m_end_distances; }
    // The scene before and after the most recent action (for scripted rewarders).
    const ClickerSceneState& BeforeLastMove() const { return m_before; }
    int InvalidAnswerCount() const { return m_invalid_count; }
    // This session's invalid answers (Rebuild restores the count, not the texts).
    const std::vector<ClickerInvalidAnswer>& InvalidAnswers() const { return m_invalid; }

private:
    std::int64_t StepTimeUs(std::uint64_t step) const;
    void BeginStep();  // at a step's time: finalise, maybe reset, explore or wait
    void ApplyAction(const ClickerAction& action, ClickerActionSource source);
    ClickerAction RandomAction(std::uint64_t stream) const;

    ClickerLoopConfig m_config;
    ClickerScene m_scene;
    std::int64_t m_step_us = 0;
    std::int64_t m_episode_us = 0;
    std::uint64_t m_steps_per_episode = 1;
    std::int64_t m_now_us = 0;
    std::uint64_t m_steps = 0;  // actions applied; the index of the next step
    int m_episode = 0;
    bool m_waiting = false;
    std::optional<ClickerTuple> m_pending;
    bool m_pending_rewarded = false;
    ClickerSceneState m_before;
    std::vector<ClickerTuple> m_tuples;
    std::vector<ClickerTrailPoint> m_trail;
    std::vector<double> m_end_distances;
    int m_invalid_count = 0;
    std::vector<ClickerInvalidAnswer> m_invalid;
};

}  // namespace gpm
