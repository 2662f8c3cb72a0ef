#pragma once
// One trial of online sequence improvement, step by step, without threads: the
// paper's loop where a model acts from a prompt of reward-labelled trajectories.
//
//   episodes 0 .. R-1        random exploration (uniform valid actions); CartPole
//                            R = 100 (the paper's), Grid R = 20 (its buffer starts
//                            with 20 random-policy trajectories), Marker R = 0 (its
//                            buffer starts with the four cut copies of the expert)
//   episodes R .. R+M-1      the model: each step builds the prompt from the buffer
//                            and the partial trajectory, asks for the next action
//                            (CartPole, Grid) or the rest of the trajectory (Marker,
//                            one request per episode: a Marker episode is one Step)
//   after every episode      its trajectory, labelled with the return it achieved,
//                            goes into the buffer
//
// The request: the prompt, temperature from the settings, max_tokens 2 for an
// action (enough for "1" and a separator), stop {",", "\n"}, the constraint
// choices {"1", "2"} / {"1" .. "5"}; for Marker max_tokens 8 per missing state + 16
// and stop {"\n"}. An invalid answer (DecodeAction's rule, or a request that
// failed) is counted, replaced by a random valid action and flagged on its step;
// for Marker, states missing after a malformed or short answer stay at the last
// good one, and the answer counts as invalid.
//
// Determinism: everything random in episode e of trial t comes from one generator
// derived from (seed, t, e) (EpisodeRng), and the buffer is a function of the
// finished episodes. So Resume() from stored episodes continues exactly where an
// uninterrupted run would be (buffer edits made through MutableBuffer() are not
// part of that: re-apply them after resuming).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tasks/core/rng.h"
#include "tasks/improve/cartpole.h"
#include "tasks/improve/context_buffer.h"
#include "tasks/improve/grid_world.h"
#include "tasks/improve/marker_in_cup.h"
#include "tasks/improve/target_return.h"
#include "tasks/improve/trajectory.h"
#include "tasks/model/model.h"

namespace gpm {

struct OnlineSettings {
    ImproveTask task = ImproveTask::CartPole;
    std::uint64_t seed = 0;
    int trial = 0;                 // Grid: picks the goal; Marker: MarkerGoals()[trial % 11]
    int random_episodes = -1;      // -1 = the task's default (above)
    int model_episodes = -1;       // -1 = the paper's: CartPole 100, Grid 50, Marker 1
    int token_budget = kPaperTokenBudget;
    BufferOrder order = BufferOrder::Ascending;
    bool reward_labels = true;
    CartPoleTargetSettings cartpole_target;
    double temperature = 0.0;
    bool operator==(const OnlineSettings&) const = default;
};

int DefaultRandomEpisodes(ImproveTask task);
int DefaultModelEpisodes(ImproveTask task);
// Throws InputError naming "settings.<field>": episodes 0..100000, budget >= 1,
// temperature 0..2.
void ValidateOnlineSettings(const OnlineSettings& settings);

// The generator of episode `episode` of trial `trial`.
Rng EpisodeRng(std::uint64_t seed, int trial, int episode);
// The Grid goal of a trial.
GridPosition TrialGridGoal(std::uint64_t seed, int trial);

struct StepRecord {
    int action = 0;             // what was executed (0 for Marker)
    bool invalid = false;       // the model's answer was not used as it was
    std::string reason;         // why, when invalid
    std::string answer;         // the model's text ("" for random steps)
    std::uint64_t prompt_hash = 0;  // FNV-1a 64 of the prompt, 0 for random steps
    int prompt_tokens = 0;      // by the buffer's counter
};

struct EpisodeRecord {
    int index = 0;
    bool random = false;
    Trajectory trajectory;
    int ret = 0;
    int target = 0;             // the return the prompts asked for (0 when random)
    int invalid_answers = 0;
    std::vector<StepRecord> steps;
};

class OnlineLoop {
public:
    // `model` is not owned and may be null while only random episodes run. Throws
    // InputError for invalid settings.
    OnlineLoop(OnlineSettings settings, Model* model);
    // Rebuilds the loop from stored episodes 0..n-1 (each record's index must be its
    // place) and continues with episode n. Throws InputError "episodes[i].index: ...".
    static OnlineLoop Resume(OnlineSettings settings, Model* model, std::vector<EpisodeRecord> finished);

    int TotalEpisodes() const { return m_random_episodes + m_model_episodes; }
    int RandomEpisodes() const { return m_random_episodes; }
    bool Done() const { return !m_in_episode && static_cast<int>(m_finished.size()) >= TotalEpisodes(); }

    // One environment step (starting an episode when none is running); true when it
    // finished the episode. Does nothing when Done(). Throws InputError "model: ..."
    // when a model episode is reached without a model.
    bool Step();
    // Runs the current (or next) episode to its end and returns it.
    const EpisodeRecord& RunEpisode();
    void Run();

    // The episode running now, or the next one.
    int EpisodeIndex() const { return static_cast<int>(m_finished.size()); }
    bool InEpisode() const { return m_in_episode; }
    const Trajectory& Partial() const { return m_current.trajectory; }
    int PartialReturn() const;
    const EpisodeRecord& Current() const { return m_current; }
    const std::vector<EpisodeRecord>& Finished() const { return m_finished; }

    const OnlineSettings& Settings() const { return m_settings; }
    const ContextBuffer& Buffer() const { return m_buffer; }
    ContextBuffer& MutableBuffer() { return m_buffer; }
    const std::string& LastPrompt() const { return m_prompt; }
    GridPosition GridGoal() const { return m_grid.Goal(); }
    const MarkerInCup& Marker() const { return m_marker; }

private:
    void StartEpisode();
    void StepWithAction();
    void StepMarker();
    void FinishEpisode(int ret);
    int AskForAction(StepRecord& record);

    OnlineSettings m_settings;
    Model* m_model;
    int m_random_episodes = 0;
    int m_model_episodes = 0;
    ContextBuffer m_buffer;
    CartPole m_cartpole;
    GridWorld m_grid;
    MarkerInCup m_marker;
    Rng m_rng;
    bool m_in_episode = false;
    EpisodeRecord m_current;
    std::vector<EpisodeRecord> m_finished;
    std::string m_prompt;
};

}  // namespace gpm
