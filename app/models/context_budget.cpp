#include "app/models/context_budget.h"

#include <algorithm>

namespace gpm {

std::vector<Completion> ContextBudgetModel::Complete(const CompletionRequest& request) {
    const size_t tokens = m_tokenizer->Count(request.prompt);
    if (tokens + static_cast<size_t>(m_reserve) <= static_cast<size_t>(m_context)) return m_inner.Complete(request);
    Completion refused;
    refused.finish_reason = kOverContext;
    refused.prompt_tokens = static_cast<int>(tokens);
    refused.error = "over context: " + std::to_string(tokens) + " prompt tokens + " + std::to_string(m_reserve) +
                    " for the answer > " + std::to_string(m_context) + "; not sent";
    return std::vector<Completion>(static_cast<size_t>(std::max(1, request.samples)), refused);
}

}  // namespace gpm
