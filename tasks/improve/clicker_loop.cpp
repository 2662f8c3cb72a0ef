#include "tasks/improve/clicker_loop.h"

#include <cmath>
#include <cstdio>

#include "tasks/core/error.h"
#include "tasks/core/number_text.h"
#include "tasks/core/rng.h"

namespace gpm {

namespace {

// Distinct streams of the loop's seed, so exploring, falling back and seeding
// requests never share numbers.
constexpr std::uint64_t kFallbackStream = 0xFA11BAC4ull;
constexpr std::uint64_t kRequestStream = 0x5EEDED01ull;
constexpr std::int64_t kMicro = 1000000;

std::int64_t ToMicroseconds(double seconds) { return static_cast<std::int64_t>(std::llround(seconds * kMicro)); }

void RequireSeconds(double value, double lo, double hi, const char* field) {
    if (!std::isfinite(value) || value < lo || value > hi) {
        throw InputError(std::string(field) + ": " + Typed(value) + " is outside " + Typed(lo) + ".." + Typed(hi) +
                         " seconds");
    }
}

std::string Numbers(const ClickerObservation& o) {
    std::string text;
    for (const int v : o.effector) text += std::to_string(v) + ",";
    for (const int v : o.block) text += std::to_string(v) + ",";
    text.pop_back();
    return text;
}

}  // namespace

void ValidateClickerLoopConfig(const ClickerLoopConfig& config) {
    RequireSeconds(config.step_seconds, 0.25, 10.0, "step_seconds");
    RequireSeconds(config.episode_seconds, config.step_seconds, 600.0, "episode_seconds");
    if (config.explore_episodes < 0 || config.explore_episodes > 100) {
        throw InputError("explore_episodes: " + std::to_string(config.explore_episodes) + " is outside 0..100");
    }
    if (config.answer_max_tokens < 1 || config.answer_max_tokens > 1000) {
        throw InputError("answer_max_tokens: " + std::to_string(config.answer_max_tokens) + " is outside 1..1000");
    }
    ValidateClickerSceneConfig(config.scene, "scene");
    ValidateClickerContextOptions(config.context, "context");
}

ClickerLoop::ClickerLoop(const ClickerLoopConfig& config)
    : m_config((ValidateClickerLoopConfig(config), config)), m_scene(config.scene) {
    m_step_us = ToMicroseconds(config.step_seconds);
    m_episode_us = ToMicroseconds(config.episode_seconds);
    m_steps_per_episode = static_cast<std::uint64_t>((m_episode_us + m_step_us - 1) / m_step_us);
    m_before = m_scene.State();
    m_trail.push_back({m_scene.State().effector, 0, /*start=*/true, /*rewarded=*/false});
}

std::int64_t ClickerLoop::StepTimeUs(std::uint64_t step) const {
    const auto episode = static_cast<std::int64_t>(step / m_steps_per_episode);
    const auto within = static_cast<std::int64_t>(step % m_steps_per_episode);
    return episode * m_episode_us + within * m_step_us;
}

double ClickerLoop::Advance(double seconds) {
    if (!std::isfinite(seconds) || seconds < 0.0) {
        throw InputError("seconds: " + Typed(seconds) + " must be a finite number >= 0");
    }
    std::int64_t budget = ToMicroseconds(seconds);
    while (true) {
        if (m_waiting) return static_cast<double>(budget) / kMicro;
        const std::int64_t due = StepTimeUs(m_steps);
        if (m_now_us + budget < due) {
            m_now_us += budget;
            return 0.0;
        }
        budget -= due - m_now_us;
        m_now_us = due;
        BeginStep();
        if (!m_waiting) ApplyAction(RandomAction(m_config.seed), ClickerActionSource::Explore);
    }
}

void ClickerLoop::BeginStep() {
    if (m_pending) {
        m_tuples.push_back(*m_pending);
        m_pending.reset();
        m_pending_rewarded = false;
    }
    const int episode = static_cast<int>(m_steps / m_steps_per_episode);
    if (episode > m_episode) {
        m_end_distances.push_back(m_scene.BlockToTarget());
        m_scene.Reset();
        m_episode = episode;
        m_trail.push_back({m_scene.State().effector, m_episode, /*start=*/true, /*rewarded=*/false});
    }
    m_waiting = !Exploring();
}

ClickerAction ClickerLoop::RandomAction(std::uint64_t stream) const {
    Rng rng = Rng::Derive(stream, m_steps);
    ClickerAction action;
    for (auto& value : action.move) value = rng.Between(0, kActionMax);
    return action;
}

void ClickerLoop::ApplyAction(const ClickerAction& action, ClickerActionSource source) {
    m_before = m_scene.State();
    ClickerTuple tuple;
    tuple.observation = m_scene.Observe();
    tuple.action = action;
    tuple.time = Now();
    tuple.episode = m_episode;
    tuple.source = source;
    m_scene.Move(action);
    m_pending = tuple;
    m_pending_rewarded = false;
    m_trail.push_back({m_scene.State().effector, m_episode, /*start=*/false, /*rewarded=*/false});
    ++m_steps;
}

std::optional<ClickerModelRequest> ClickerLoop::PendingRequest() const {
    if (!m_waiting) return std::nullopt;
    ClickerModelRequest pending;
    pending.step = m_steps;
    pending.context = BuildClickerContext(m_tuples, m_scene.Observe(), m_config.context);
    pending.request.prompt = pending.context.prompt;
    pending.request.max_tokens = m_config.answer_max_tokens;
    pending.request.temperature = 0.0;
    pending.request.stop = {"\n"};
    pending.request.seed = Rng::Derive(m_config.seed ^ kRequestStream, m_steps).Next();
    return pending;
}

ClickerAnswerResult ClickerLoop::ApplyAnswer(std::uint64_t step, std::string_view text) {
    Completion completion;
    completion.text = std::string(text);
    return ApplyCompletion(step, completion);
}

ClickerAnswerResult ClickerLoop::ApplyCompletion(std::uint64_t step, const Completion& completion) {
    ClickerAnswerResult result;
    if (!m_waiting || step != m_steps) return result;
    result.accepted = true;
    if (!completion.error.empty()) {
        result.error = "model error: " + completion.error;
    } else {
        const ClickerDecodeResult decoded = DecodeClickerAction(completion.text);
        if (decoded.action) {
            result.valid = true;
            result.action = *decoded.action;
        } else {
            result.error = decoded.error;
        }
    }
    if (!result.valid) {
        ++m_invalid_count;
        m_invalid.push_back({step, completion.text, result.error});
        result.action = RandomAction(m_config.seed ^ kFallbackStream);
    }
    m_waiting = false;
    ApplyAction(result.action, result.valid ? ClickerActionSource::Model : ClickerActionSource::Fallback);
    return result;
}

bool ClickerLoop::Press() {
    if (!CanPress()) return false;
    m_pending_rewarded = true;
    m_pending->reward = 1;
    m_trail.back().rewarded = true;
    return true;
}

double ClickerLoop::TimeLeftInStep() const {
    if (m_waiting) return 0.0;
    return static_cast<double>(StepTimeUs(m_steps) - m_now_us) / kMicro;
}

int ClickerLoop::RewardsThisEpisode() const {
    int rewards = m_pending && m_pending->episode == m_episode ? m_pending->reward : 0;
    for (auto it = m_tuples.rbegin(); it != m_tuples.rend() && it->episode == m_episode; ++it) rewards += it->reward;
    return rewards;
}

ClickerLoop ClickerLoop::Rebuild(const ClickerLoopConfig& config, std::span<const ClickerTuple> tuples) {
    ClickerLoop loop(config);
    for (std::size_t i = 0; i < tuples.size(); ++i) {
        const ClickerTuple& tuple = tuples[i];
        const std::string where = "tuples[" + std::to_string(i) + "]";
        const std::int64_t due = loop.StepTimeUs(i);
        if (!std::isfinite(tuple.time) || std::llabs(ToMicroseconds(tuple.time) - due) > 1000) {
            throw InputError(where + ".time: " + Typed(tuple.time) + " s, expected " +
                             Typed(static_cast<double>(due) / kMicro) + " s for step " + std::to_string(i) +
                             " (another step or episode length?)");
        }
        const int episode = static_cast<int>(i / loop.m_steps_per_episode);
        if (tuple.episode != episode) {
            throw InputError(where + ".episode: " + std::to_string(tuple.episode) + ", expected " +
                             std::to_string(episode));
        }
        if (tuple.reward != 0 && tuple.reward != 1) {
            throw InputError(where + ".reward: " + std::to_string(tuple.reward) + ", expected 0 or 1");
        }
        for (const int value : tuple.action.move) {
            if (value < 0 || value > kActionMax) {
                throw InputError(where + ".action: " + std::to_string(value) + " is outside 0..100");
            }
        }
        const bool exploring = episode < config.explore_episodes;
        if (exploring != (tuple.source == ClickerActionSource::Explore)) {
            throw InputError(where + ".source: " + ClickerActionSourceName(tuple.source) + ", expected " +
                             (exploring ? "explore" : "model or fallback") + " in episode " +
                             std::to_string(episode));
        }
        loop.m_now_us = due;
        loop.BeginStep();
        const ClickerObservation observed = loop.m_scene.Observe();
        if (observed != tuple.observation) {
            throw InputError(where + ".observation: " + Numbers(tuple.observation) + ", but the replayed scene gives " +
                             Numbers(observed) + " (another seed or scene?)");
        }
        loop.m_waiting = false;
        loop.ApplyAction(tuple.action, tuple.source);
        if (tuple.source == ClickerActionSource::Fallback) ++loop.m_invalid_count;
        if (tuple.reward == 1) loop.Press();
    }
    // The last tuple is final: its step's window is over.
    if (loop.m_pending) {
        loop.m_tuples.push_back(*loop.m_pending);
        loop.m_pending.reset();
        loop.m_pending_rewarded = false;
    }
    loop.m_now_us = loop.StepTimeUs(loop.m_steps);
    return loop;
}

}  // namespace gpm
