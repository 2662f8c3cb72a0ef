#include "tasks/improve/token_counter.h"

#include "tasks/prompt/tokenizer.h"

namespace gpm {

namespace {

bool IsAsciiPunct(unsigned char c) { return (c >= 33 && c <= 47) || (c >= 58 && c <= 64) || (c >= 91 && c <= 96) || (c >= 123 && c <= 126); }
bool IsBlank(unsigned char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
bool IsDigit(unsigned char c) { return c >= '0' && c <= '9'; }

}  // namespace

int EstimateListingTokens(std::string_view text) {
    int count = 0;
    size_t i = 0;
    const size_t n = text.size();
    while (i < n) {
        const unsigned char c = static_cast<unsigned char>(text[i]);
        if (c == '\n' || IsAsciiPunct(c)) {
            ++count;
            ++i;
        } else if (IsBlank(c)) {
            while (i < n && IsBlank(static_cast<unsigned char>(text[i]))) ++i;
            if (i == n) ++count;
        } else if (IsDigit(c)) {
            const size_t start = i;
            while (i < n && IsDigit(static_cast<unsigned char>(text[i]))) ++i;
            count += static_cast<int>((i - start + 2) / 3);
        } else {
            while (i < n) {
                const unsigned char d = static_cast<unsigned char>(text[i]);
                if (d == '\n' || IsAsciiPunct(d) || IsBlank(d) || IsDigit(d)) break;
                ++i;
            }
            ++count;
        }
    }
    return count;
}

TokenCounter::TokenCounter() : m_label("estimate (numbers + punctuation)") {}

TokenCounter TokenCounter::FromTokenizer(const Tokenizer* tokenizer) {
    TokenCounter counter;
    if (!tokenizer) return counter;
    counter.m_kind = TokenCounterKind::Tokenizer;
    counter.m_tokenizer = tokenizer;
    counter.m_label = "tokenizer " + tokenizer->Name();
    return counter;
}

TokenCounter TokenCounter::FromFunction(std::function<int(std::string_view)> count, std::string label) {
    TokenCounter counter;
    if (!count) return counter;
    counter.m_kind = TokenCounterKind::Function;
    counter.m_function = std::move(count);
    counter.m_label = std::move(label);
    return counter;
}

int TokenCounter::Count(std::string_view text) const {
    switch (m_kind) {
        case TokenCounterKind::Tokenizer: return static_cast<int>(m_tokenizer->Count(text));
        case TokenCounterKind::Function: return m_function(text);
        case TokenCounterKind::Estimate: break;
    }
    return EstimateListingTokens(text);
}

}  // namespace gpm
