#include "app/views/pcfg_choices.h"

#include <algorithm>

namespace gpm {

const std::vector<std::string>& PcfgViewAlphabets() {
    static const std::vector<std::string> names = {"digits", "spaced-digits", "letters", "paper", "random"};
    return names;
}

const char* PcfgAlphabetTitle(const std::string& name) {
    if (name == "spaced-digits") return "spaced digits";
    if (name == "paper") return "paper (offence, Subject, ...)";
    if (name == "random") return "random words";
    return name.c_str();
}

std::string PcfgParamsProblem(const PcfgViewParams& p) {
    if (p.k < 1 || p.k > kPcfgViewMaxK) return "k must be 1.." + std::to_string(kPcfgViewMaxK) + " (got " + std::to_string(p.k) + ")";
    if (p.w < 0) return "w must be 0 or more (got " + std::to_string(p.w) + ")";
    // b binary operations read b + 1 chunks of the input, and a unary one needs a
    // chunk too: a k-token input takes at most k - 1 operations.
    if (p.w >= p.k)
        return "w must be below k: a " + std::to_string(p.k) + "-token input allows w up to " + std::to_string(p.k - 1) +
               " (got w " + std::to_string(p.w) + ")";
    if (p.examples < 0 || p.examples > kPcfgViewMaxExamples)
        return "examples must be 0.." + std::to_string(kPcfgViewMaxExamples) + " (got " + std::to_string(p.examples) + ")";
    const auto& names = PcfgViewAlphabets();
    if (std::find(names.begin(), names.end(), p.alphabet) == names.end()) return "unknown alphabet \"" + p.alphabet + "\"";
    return "";
}

std::string PcfgAlphabetSpec(const PcfgViewParams& p) {
    return p.alphabet == "random" ? "random:" + std::to_string(p.random_seed) : p.alphabet;
}

std::string PcfgVerdict(const PcfgTaskResult& r, bool* good) {
    *good = false;
    if (!r.completion.error.empty()) return "model error: " + r.completion.error;
    if (!r.prediction) return "could not decode: " + r.decode_error;
    std::string verdict;
    const std::vector<int>& p = *r.prediction;
    const size_t overlap = std::min(p.size(), r.expected.size());
    int wrong = 0;
    for (size_t i = 0; i < overlap; ++i) wrong += p[i] != r.expected[i];
    if (r.correct) {
        *good = true;
        verdict = "correct";
    } else if (p.size() != r.expected.size()) {
        verdict = "wrong length: " + std::to_string(p.size()) + " symbols, expected " + std::to_string(r.expected.size());
        if (overlap > 0) verdict += "; " + std::to_string(wrong) + " of the first " + std::to_string(overlap) + " wrong";
    } else {
        verdict = std::to_string(wrong) + " of " + std::to_string(r.expected.size()) + " wrong";
    }
    if (r.completion.finish_reason == "fallback") verdict += " (no rule fitted: the n-gram fallback answered)";
    return verdict;
}

}  // namespace gpm
