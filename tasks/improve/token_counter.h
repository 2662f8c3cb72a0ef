#pragma once
// How the context buffer counts tokens against its budget (the paper's 1,024):
// a BPE tokenizer when an encoding is set, a caller's function, or, with neither,
// an estimate made for this digit-and-comma text. Label() says which was used, so a
// display never passes an estimate off as a tokenizer's count.
//
// The estimate (EstimateListingTokens): one token per number of up to three digits
// (a longer digit run: one per three digits, as cl100k_base and o200k_base split
// them), one per other word run, one per punctuation byte (',' ':'), one per
// newline, and one for whitespace at the very end of the text (a prompt ending in
// ", " ends with a lone " " token). Spaces before a word are free: GPT encodings glue
// them to the word (" 40"). "52: 40 50, 1, 40 54" is 9 tokens, as GPT-2's pieces
// '52' ':' ' 40' ' 50' ',' ' 1' ',' ' 40' ' 54'.
#include <functional>
#include <string>
#include <string_view>

namespace gpm {

class Tokenizer;

enum class TokenCounterKind { Estimate, Tokenizer, Function };

int EstimateListingTokens(std::string_view text);

class TokenCounter {
public:
    TokenCounter();  // the estimate
    // Not owned: the tokenizer must outlive the counter. Null gives the estimate.
    static TokenCounter FromTokenizer(const Tokenizer* tokenizer);
    static TokenCounter FromFunction(std::function<int(std::string_view)> count, std::string label);

    int Count(std::string_view text) const;
    TokenCounterKind Kind() const { return m_kind; }
    // "estimate (numbers + punctuation)", "tokenizer cl100k_base", or the caller's.
    const std::string& Label() const { return m_label; }

private:
    TokenCounterKind m_kind = TokenCounterKind::Estimate;
    const Tokenizer* m_tokenizer = nullptr;
    std::function<int(std::string_view)> m_function;
    std::string m_label;
};

}  // namespace gpm
