#include "app/views/arc/task_budget.h"

#include <chrono>

#include "app/sources/tokenizer_source.h"

namespace gpm {

std::string BudgetSettings::Key() const {
    std::string key = format + "|" + encoding + "|" + std::to_string(context) + "|" + std::to_string(reserve);
    for (const auto& t : alphabet.Tokens()) key += "|" + t;
    return key;
}

TaskBudget::~TaskBudget() {
    if (m_stop) *m_stop = true;
    if (m_pending.valid()) m_pending.wait();
}

TaskBudget::Answer TaskBudget::Count(const std::vector<ArcTask>* tasks, BudgetSettings settings,
                                     std::shared_ptr<std::atomic<bool>> stop) {
    Answer answer;
    std::string error;
    const auto tokenizer = LoadTokenizerSetting(settings.encoding, &error);
    if (!tokenizer) {
        answer.error = error;
        return answer;
    }
    ArcPromptSettings prompt;
    prompt.format = settings.format;
    prompt.alphabet = settings.alphabet;
    answer.tokens.reserve(tasks->size());
    for (const ArcTask& task : *tasks) {
        if (*stop) return {};
        try {
            answer.tokens.push_back(task.test.empty() ? -1
                                                      : static_cast<int>(tokenizer->Count(BuildArcPrompt(task, 0, prompt))));
        } catch (const std::exception&) {
            answer.tokens.push_back(-1);
        }
    }
    return answer;
}

void TaskBudget::Forget() {
    if (m_stop) *m_stop = true;
    if (m_pending.valid()) m_pending.wait();
    m_pending = {};
    m_wanted_key.clear();
    m_counted = m_pending_settings = {};
    m_tokens.clear();
    m_error.clear();
}

void TaskBudget::Update(const std::vector<ArcTask>& tasks, const BudgetSettings& settings) {
    const std::string key = settings.Key();
    if (key == m_wanted_key) return;
    m_wanted_key = key;
    // Settings for the counts only (context, reserve) need no recount.
    BudgetSettings counted_text = m_counted;
    counted_text.context = settings.context;
    counted_text.reserve = settings.reserve;
    if (Ready() && counted_text.Key() == key && !m_pending.valid()) {
        m_counted = settings;
        return;
    }
    if (m_stop) *m_stop = true;  // the running count is for old settings
    if (m_pending.valid()) m_pending.wait();
    m_stop = std::make_shared<std::atomic<bool>>(false);
    m_pending_settings = settings;
    m_pending = std::async(std::launch::async, &TaskBudget::Count, &tasks, settings, m_stop);
    if (synchronous) m_pending.wait();
    Poll();
}

void TaskBudget::Poll() {
    // Made synchronous while a count runs: it is waited for as well.
    if (synchronous && m_pending.valid()) m_pending.wait();
    if (!m_pending.valid() || m_pending.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
    Answer answer = m_pending.get();
    m_error = answer.error;
    m_tokens = std::move(answer.tokens);
    m_counted = m_pending_settings;
}

std::optional<int> TaskBudget::Tokens(size_t task) const {
    if (task >= m_tokens.size()) return std::nullopt;
    return m_tokens[task];
}

bool TaskBudget::Over(size_t task) const {
    const auto n = Tokens(task);
    return n && *n >= 0 && *n + m_counted.reserve > m_counted.context;
}

int TaskBudget::OverCount() const {
    int over = 0;
    for (size_t i = 0; i < m_tokens.size(); ++i) over += Over(i);
    return over;
}

}  // namespace gpm
