#pragma once
// ContextBudgetModel refuses, without asking the model, a prompt whose tokens leave
// less than `reserve` of a `context`-token window for the answer. The refusal is a
// completion with finish_reason "over_context" and an error giving the counts, so a
// sweep stores it as the item's outcome and reports it apart from solved and failed.
#include <memory>
#include <mutex>
#include <string>

#include "tasks/model/model.h"
#include "tasks/prompt/tokenizer.h"

namespace gpm {

inline constexpr const char* kOverContext = "over_context";

class ContextBudgetModel : public Model {
public:
    ContextBudgetModel(Model& inner, std::shared_ptr<const Tokenizer> tokenizer, int context, int reserve)
        : m_inner(inner), m_tokenizer(std::move(tokenizer)), m_context(context), m_reserve(reserve) {}
    std::string Name() const override { return m_inner.Name(); }
    bool IsBaseline() const override { return m_inner.IsBaseline(); }
    std::vector<Completion> Complete(const CompletionRequest& request) override;
    void Cancel() override { m_inner.Cancel(); }

private:
    Model& m_inner;
    std::shared_ptr<const Tokenizer> m_tokenizer;
    int m_context, m_reserve;
};

}  // namespace gpm
