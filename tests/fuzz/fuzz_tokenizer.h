#pragma once
// Shared by the tokenizer fuzzers: a tokenizer that loads must encode and decode a
// short text without failing, and decode what it encoded back to the text (with the
// space a Hugging Face prefix-space step adds before it).
#include <string>
#include <string_view>

#include "tasks/prompt/tokenizer.h"

inline void ExerciseTokenizer(const gpm::Tokenizer& tokenizer) {
    const std::string_view text = "0, 1, 2\n3 4 5 abc <|endoftext|> \xC3\xA9";
    const auto ids = tokenizer.Encode(text);
    const std::string expected = (tokenizer.AddsPrefixSpace() ? " " : "") + std::string(text);
    if (tokenizer.Decode(ids) != expected) __builtin_trap();
    (void)tokenizer.EncodeWithSpecials(text);
}
