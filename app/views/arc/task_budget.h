#pragma once
// The context budget of every loaded ARC task: the tokens of its prompt (all train
// pairs in file order, the first test input, as `gpm stats arc` counts them) under
// an encoding, and whether it leaves `reserve` tokens of the context for the answer.
//
// Counting 800 prompts takes ~0.1 s, so it runs on a worker: Update() starts it when
// the settings change and Poll() picks the answer up; a frame never waits, except
// with `synchronous` (snapshots must show the finished counts).
#include <atomic>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tasks/transform/arc_eval.h"
#include "tasks/transform/arc_task.h"

namespace gpm {

struct BudgetSettings {
    std::string format;
    Alphabet alphabet;
    std::string encoding;
    int context = 0;
    int reserve = 0;
    std::string Key() const;
};

class TaskBudget {
public:
    ~TaskBudget();
    bool synchronous = false;

    // Starts counting `tasks` (which must not change while counting) when `settings`
    // differ from what was last counted or is being counted.
    void Update(const std::vector<ArcTask>& tasks, const BudgetSettings& settings);
    // Takes the worker's answer when it is ready.
    void Poll();
    // Stops a count in progress and forgets every count: before the tasks go.
    void Forget();
    // The counts of the settings last finished; -1 for a task whose prompt cannot be
    // written (e.g. a symbol without a token).
    std::optional<int> Tokens(size_t task) const;
    bool Over(size_t task) const;  // tokens + reserve > context
    int OverCount() const;
    bool Ready() const { return !m_tokens.empty(); }
    bool Busy() const { return m_pending.valid(); }
    const std::string& Error() const { return m_error; }  // e.g. the encoding is missing
    const BudgetSettings& Counted() const { return m_counted; }

private:
    struct Answer {
        std::vector<int> tokens;
        std::string error;
    };
    static Answer Count(const std::vector<ArcTask>* tasks, BudgetSettings settings, std::shared_ptr<std::atomic<bool>> stop);

    std::string m_wanted_key;
    BudgetSettings m_pending_settings, m_counted;
    std::future<Answer> m_pending;
    std::shared_ptr<std::atomic<bool>> m_stop;
    std::vector<int> m_tokens;
    std::string m_error;
};

}  // namespace gpm
