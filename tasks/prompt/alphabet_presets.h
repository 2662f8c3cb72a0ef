#pragma once
// Ready-made alphabets, random alphabets for the token-invariance experiments, and
// the spec strings the CLI and scenes use to name them:
//
//   digits          "0".."9" (the default)
//   spaced-digits   " 0".." 9": for formats that write tokens side by side
//   letters         "a".."z" then "A".."Z", as many as needed (size <= 52)
//   paper           the paper's random alphabet {0: offence, 1: Subject, 2: Lub,
//                   3: Fail, 4: Chev, 5: symb, 6: swung, 7: Ul, 8: escalate,
//                   9: Chromebook}
//   random:SEED     `size` tokens drawn without replacement from a vocabulary
//   FILE            an alphabet file (alphabet_file.h)
//
// A random alphabet depends only on the seed, the size and the vocabulary's
// contents, so it is the same on every machine with the same word list. The default
// vocabulary is the Debian dictionary (package wamerican) filtered to words of
// ASCII letters only (no apostrophes, no accents): 74,585 words in Debian 12.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "tasks/prompt/alphabet.h"
#include "tasks/prompt/grid_format.h"

namespace gpm {

inline constexpr const char* kDictionaryPath = "/usr/share/dict/words";

Alphabet SpacedDigitsAlphabet();
Alphabet LettersAlphabet(int size = 10);  // throws InputError outside 1..52
Alphabet PaperAlphabet();

// The words of a dictionary text (one per line) made of ASCII letters only, in file
// order. A repeated word is kept (RandomAlphabet takes a repeated token once).
std::vector<std::string> DictionaryWords(std::string_view text);
// DictionaryWords of kDictionaryPath, read once and kept; throws InputError naming
// the path and the package when the file is missing.
const std::vector<std::string>& DefaultVocabulary();
// A user's token list: one token per line, kept as written except for the line end
// ("\n" or "\r\n"); empty lines and repeated tokens are skipped. Throws InputError
// naming the file when it cannot be read or holds no token.
std::vector<std::string> LoadTokenList(const std::string& path);

// `size` distinct tokens of the vocabulary in random order, drawn with the project's
// Rng from `seed` (a partial Fisher-Yates shuffle of the vocabulary's indices;
// a token the vocabulary repeats is taken once). Named "random:SEED". Throws
// InputError when the vocabulary has fewer distinct tokens than size.
Alphabet RandomAlphabet(std::uint64_t seed, const std::vector<std::string>& vocabulary, int size = 10);

struct AlphabetSpecOptions {
    int size = 10;  // tokens for letters and random (the fixed presets ignore it)
    // Words random:SEED draws from; nullptr means DefaultVocabulary().
    const std::vector<std::string>* vocabulary = nullptr;
};

// "digits" | "spaced-digits" | "letters" | "paper" | "random:SEED" | a file path.
// Anything that is not a preset name or random:... is read as an alphabet file.
// Errors: "random:x: the seed must be a decimal number 0..18446744073709551615",
// "alphabet \"digit\": no such preset or file (presets: digits, spaced-digits,
// letters, paper, random:SEED)", and the file's own errors.
Alphabet ParseAlphabetSpec(std::string_view spec, const AlphabetSpecOptions& options = {});
std::string AlphabetSpecHelp();  // "digits, spaced-digits, letters, paper, random:SEED or a file"

// The most alphabets one sweep repeats over.
inline constexpr int kMaxRandomAlphabets = 1000;
// "random:N" (how many random alphabets a sweep repeats over, 2..kMaxRandomAlphabets:
// a standard deviation needs two) -> N; InputError prefixed by `option` otherwise.
int ParseRandomAlphabetCount(const std::string& text, const std::string& option);

// What a grid format needs from an alphabet: its visible separators ("," for
// listing; "\n", "---" and the labels' text are structural for every format) and,
// for dense, tokens written side by side.
AlphabetRules GridAlphabetRules(const GridFormat& format, int symbols_needed = 10);

}  // namespace gpm
