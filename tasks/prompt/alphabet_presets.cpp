#include "tasks/prompt/alphabet_presets.h"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "tasks/core/error.h"
#include "tasks/core/rng.h"
#include "tasks/prompt/alphabet_file.h"

namespace gpm {

Alphabet SpacedDigitsAlphabet() {
    std::vector<std::string> tokens;
    for (char c = '0'; c <= '9'; ++c) tokens.push_back(std::string(" ") + c);
    return Alphabet(std::move(tokens), "spaced-digits");
}

Alphabet LettersAlphabet(int size) {
    if (size < 1 || size > 52) throw InputError("letters: size must be 1..52, got " + std::to_string(size));
    std::vector<std::string> tokens;
    for (int i = 0; i < size; ++i) tokens.emplace_back(1, i < 26 ? static_cast<char>('a' + i) : static_cast<char>('A' + i - 26));
    return Alphabet(std::move(tokens), "letters");
}

Alphabet PaperAlphabet() {
    return Alphabet({"offence", "Subject", "Lub", "Fail", "Chev", "symb", "swung", "Ul", "escalate", "Chromebook"},
                    "paper");
}

std::vector<std::string> DictionaryWords(std::string_view text) {
    std::vector<std::string> words;
    words.reserve(text.size() / 9);  // Debian's list averages under 10 bytes a line
    size_t pos = 0;
    while (pos < text.size()) {
        const size_t newline = text.find('\n', pos);
        const size_t end = newline == std::string_view::npos ? text.size() : newline;
        std::string_view word = text.substr(pos, end - pos);
        pos = newline == std::string_view::npos ? text.size() : newline + 1;
        if (!word.empty() && word.back() == '\r') word.remove_suffix(1);
        const bool letters = !word.empty() && std::all_of(word.begin(), word.end(), [](char c) {
            return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
        });
        if (letters) words.emplace_back(word);
    }
    return words;
}

namespace {

std::string ReadWholeFile(const std::string& path, const std::string& missing_hint) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot be read" + missing_hint);
    std::ostringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
}

}  // namespace

const std::vector<std::string>& DefaultVocabulary() {
    // A function-local static is initialised once even with several threads; if the
    // file is missing the exception leaves it uninitialised and the next call retries.
    static const std::vector<std::string> words = [] {
        std::vector<std::string> w =
            DictionaryWords(ReadWholeFile(kDictionaryPath, " (install the Debian package wamerican)"));
        if (w.empty()) throw InputError(std::string(kDictionaryPath) + ": no words of ASCII letters");
        return w;
    }();
    return words;
}

std::vector<std::string> LoadTokenList(const std::string& path) {
    const std::string text = ReadWholeFile(path, "");
    std::vector<std::string> tokens;
    std::unordered_set<std::string_view> seen;
    size_t pos = 0;
    while (pos < text.size()) {
        const size_t newline = text.find('\n', pos);
        const size_t end = newline == std::string::npos ? text.size() : newline;
        std::string_view token = std::string_view(text).substr(pos, end - pos);
        pos = newline == std::string::npos ? text.size() : newline + 1;
        if (!token.empty() && token.back() == '\r') token.remove_suffix(1);
        if (!token.empty() && seen.insert(token).second) tokens.emplace_back(token);
    }
    if (tokens.empty()) throw InputError(path + ": no tokens (one token per line)");
    return tokens;
}

Alphabet RandomAlphabet(std::uint64_t seed, const std::vector<std::string>& vocabulary, int size) {
    if (size < 1) throw InputError("random alphabet: size must be at least 1, got " + std::to_string(size));
    // A partial Fisher-Yates shuffle of the indices, with the swaps kept in a map so
    // a draw from 74,585 words costs about `size` steps. A token drawn a second time
    // (the vocabulary repeats it) is passed over, so repeats count once.
    const size_t n = vocabulary.size();
    Rng rng(seed);
    std::unordered_map<size_t, size_t> swapped;
    const auto at = [&](size_t i) {
        const auto it = swapped.find(i);
        return it == swapped.end() ? i : it->second;
    };
    std::vector<std::string> tokens;
    tokens.reserve(static_cast<size_t>(size));
    std::unordered_set<std::string_view> chosen;
    for (size_t i = 0; i < n && tokens.size() < static_cast<size_t>(size); ++i) {
        const size_t j = i + static_cast<size_t>(rng.Below(n - i));
        const size_t pick = at(j);
        swapped[j] = at(i);
        if (chosen.insert(vocabulary[pick]).second) tokens.push_back(vocabulary[pick]);
    }
    if (tokens.size() < static_cast<size_t>(size)) {
        // Every entry was drawn: tokens holds each distinct one once.
        throw InputError("random alphabet: the vocabulary has " + std::to_string(tokens.size()) +
                         " distinct tokens, " + std::to_string(size) + " needed");
    }
    return Alphabet(std::move(tokens), "random:" + std::to_string(seed));
}

std::string AlphabetSpecHelp() { return "digits, spaced-digits, letters, paper, random:SEED or a file"; }

int ParseRandomAlphabetCount(const std::string& text, const std::string& option) {
    const std::string prefix = "random:";
    const std::string digits = text.rfind(prefix, 0) == 0 ? text.substr(prefix.size()) : "";
    const std::string expected = option + ": expected random:N with N = 2.." + std::to_string(kMaxRandomAlphabets) +
                                 " (a standard deviation needs two), got \"" + text + "\"";
    if (digits.empty() || digits.size() > 4 || digits.find_first_not_of("0123456789") != std::string::npos)
        throw InputError(expected);
    const int n = std::stoi(digits);
    if (n < 2 || n > kMaxRandomAlphabets) throw InputError(expected);
    return n;
}

Alphabet ParseAlphabetSpec(std::string_view spec, const AlphabetSpecOptions& options) {
    if (spec.empty()) throw InputError("empty alphabet: expected " + AlphabetSpecHelp());
    if (spec == "digits") return Alphabet::Digits();
    if (spec == "spaced-digits") return SpacedDigitsAlphabet();
    if (spec == "letters") return LettersAlphabet(options.size);
    if (spec == "paper") return PaperAlphabet();
    if (spec.starts_with("random:")) {
        const std::string_view digits = spec.substr(7);
        std::uint64_t seed = 0;
        const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), seed);
        if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size()) {
            throw InputError(std::string(spec) + ": the seed must be a decimal number 0..18446744073709551615");
        }
        const std::vector<std::string>& vocabulary = options.vocabulary ? *options.vocabulary : DefaultVocabulary();
        return RandomAlphabet(seed, vocabulary, options.size);
    }
    const std::string path(spec);
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
        throw InputError("alphabet \"" + path + "\": no such preset or file (presets: digits, spaced-digits, " +
                         "letters, paper, random:SEED)");
    }
    return LoadAlphabetFile(path);
}

AlphabetRules GridAlphabetRules(const GridFormat& format, int symbols_needed) {
    AlphabetRules rules;
    rules.min_size = symbols_needed;
    std::string separator;
    for (const char c : format.cell_separator) {
        if (c != ' ' && c != '\t') separator += c;
    }
    if (!separator.empty()) rules.separators.push_back(separator);
    rules.separators.push_back("\n");
    rules.tokens_adjacent = format.cell_prefix.empty() && format.cell_separator.empty();
    return rules;
}

}  // namespace gpm
