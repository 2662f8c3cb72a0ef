// Alphabets: the class, presets, random alphabets, specs and validation.
#include <doctest/doctest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "tasks/core/error.h"
#include "tasks/prompt/alphabet.h"
#include "tasks/prompt/alphabet_file.h"
#include "tasks/prompt/alphabet_presets.h"
#include "tests/skip.h"
#include "tasks/prompt/grid_format.h"
#include "test_support.h"

using namespace gpm;

namespace {

std::string SpecError(std::string_view spec, const AlphabetSpecOptions& options = {}) {
    try {
        ParseAlphabetSpec(spec, options);
    } catch (const InputError& e) {
        return e.what();
    }
    return "no error";
}

AlphabetRules Rules(std::vector<std::string> separators = {",", ";", "\n"}, int min_size = 1) {
    AlphabetRules rules;
    rules.separators = std::move(separators);
    rules.min_size = min_size;
    return rules;
}

// The one issue of an alphabet, checked for severity and symbols.
AlphabetIssue OnlyIssue(const Alphabet& alphabet, const AlphabetRules& rules) {
    const std::vector<AlphabetIssue> issues = ValidateAlphabet(alphabet, rules);
    INFO(DescribeIssues(issues));
    REQUIRE(issues.size() == 1);
    return issues.front();
}

const std::vector<std::string> kWords = {"apple", "banana", "cherry", "date", "elder", "fig",   "grape",
                                         "hazel", "iris",   "juniper", "kiwi", "lemon", "mango", "nut"};

}  // namespace

TEST_CASE("Alphabet keeps its API: digits by default, tokens, name, equality") {
    const Alphabet digits;
    CHECK(digits.Size() == 10);
    CHECK(digits.Token(0) == "0");
    CHECK(digits.Token(9) == "9");
    CHECK(digits.Name() == "digits");
    CHECK(digits == Alphabet::Digits());
    CHECK_THROWS(digits.Token(10));
    const Alphabet custom({"a", "b"});
    CHECK(custom.Name() == "custom");
    CHECK(custom.Tokens() == std::vector<std::string>{"a", "b"});
    CHECK_FALSE(custom == Alphabet({"a", "b"}, "other"));
    CHECK(custom.SymbolOf("b") == 1);
    CHECK(custom.SymbolOf("c") == -1);
}

TEST_CASE("presets: spaced digits, letters, the paper's alphabet") {
    const Alphabet spaced = SpacedDigitsAlphabet();
    CHECK(spaced.Size() == 10);
    CHECK(spaced.Token(0) == " 0");
    CHECK(spaced.Token(9) == " 9");
    CHECK(spaced.Name() == "spaced-digits");

    const Alphabet letters = LettersAlphabet();
    CHECK(letters.Tokens() == std::vector<std::string>{"a", "b", "c", "d", "e", "f", "g", "h", "i", "j"});
    CHECK(letters.Name() == "letters");
    const Alphabet all = LettersAlphabet(52);
    CHECK(all.Token(25) == "z");
    CHECK(all.Token(26) == "A");
    CHECK(all.Token(51) == "Z");
    CHECK_THROWS_WITH_AS(LettersAlphabet(53), "letters: size must be 1..52, got 53", InputError);
    CHECK_THROWS_AS(LettersAlphabet(0), InputError);

    const Alphabet paper = PaperAlphabet();
    CHECK(paper.Tokens() == std::vector<std::string>{"offence", "Subject", "Lub", "Fail", "Chev", "symb", "swung",
                                                     "Ul", "escalate", "Chromebook"});
    CHECK(paper.Name() == "paper");
}

TEST_CASE("random alphabets: seeded, without replacement, from the vocabulary") {
    const Alphabet a = RandomAlphabet(7, kWords, 10);
    CHECK(a.Size() == 10);
    CHECK(a.Name() == "random:7");
    CHECK(a == RandomAlphabet(7, kWords, 10));
    CHECK_FALSE(a.Tokens() == RandomAlphabet(8, kWords, 10).Tokens());
    CHECK(std::set<std::string>(a.Tokens().begin(), a.Tokens().end()).size() == 10);
    for (const auto& token : a.Tokens()) CHECK(std::find(kWords.begin(), kWords.end(), token) != kWords.end());
    // Pinned: the same seed and word list give this on every machine.
    CHECK(RandomAlphabet(1, kWords, 4).Tokens() == std::vector<std::string>{"date", "juniper", "kiwi", "nut"});
    CHECK(RandomAlphabet(0, kWords, 5).Tokens() ==
          std::vector<std::string>{"elder", "grape", "banana", "fig", "lemon"});
    // A smaller alphabet of the same seed is the start of the larger one.
    const Alphabet b = RandomAlphabet(7, kWords, 4);
    CHECK(std::vector<std::string>(a.Tokens().begin(), a.Tokens().begin() + 4) == b.Tokens());
    // Every word can be drawn: all of them at once is a permutation.
    const Alphabet every = RandomAlphabet(3, kWords, static_cast<int>(kWords.size()));
    CHECK(std::set<std::string>(every.Tokens().begin(), every.Tokens().end()) ==
          std::set<std::string>(kWords.begin(), kWords.end()));

    CHECK_THROWS_WITH_AS(RandomAlphabet(1, kWords, 15), "random alphabet: the vocabulary has 14 distinct tokens, 15 needed",
                         InputError);
    CHECK_THROWS_WITH_AS(RandomAlphabet(1, {"a", "a", "b"}, 3),
                         "random alphabet: the vocabulary has 2 distinct tokens, 3 needed", InputError);
    const Alphabet two = RandomAlphabet(1, {"a", "a", "b"}, 2);
    CHECK(std::set<std::string>(two.Tokens().begin(), two.Tokens().end()) == std::set<std::string>{"a", "b"});
    CHECK_THROWS_AS(RandomAlphabet(1, kWords, 0), InputError);
}

TEST_CASE("the dictionary vocabulary: ASCII letters only, no apostrophes") {
    CHECK(DictionaryWords("apple\nAaron's\nÅngström\nbanana\r\n\napple\nfoo-bar\nZulu\nx y\n") ==
          std::vector<std::string>{"apple", "banana", "apple", "Zulu"});
    CHECK(DictionaryWords("").empty());
    try {
        const auto& words = DefaultVocabulary();
        CHECK(words.size() > 50000);
        for (size_t i = 0; i < words.size(); i += 997) {
            for (const char c : words[i]) CHECK(((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z')));
        }
        CHECK(&DefaultVocabulary() == &words);  // read once
        const Alphabet a = ParseAlphabetSpec("random:5");
        CHECK(a.Name() == "random:5");
        CHECK(a.Size() == 10);
        CHECK(a == RandomAlphabet(5, words, 10));
        // Pinned for Debian 12's wamerican (74,585 words pass the filter): another word
        // list would change every random:SEED alphabet, and stored runs name them by seed.
        REQUIRE_MESSAGE(words.size() == 74585, "not Debian 12's wamerican: random:SEED alphabets differ from the stored ones");
        CHECK(RandomAlphabet(0, words, 10).Tokens() ==
              std::vector<std::string>{"Matilda", "muckraked", "angularities", "insouciant", "informant",
                                       "Cypriot", "orthopedic", "AZT", "Eniwetok", "Huygens"});
    } catch (const InputError& e) {
        gpm::test::Skip("the word list", std::string(e.what()) + "; scripts/setup installs wamerican");
    }
}

TEST_CASE("ParseAlphabetSpec: presets, random:SEED, files, and clear errors") {
    CHECK(ParseAlphabetSpec("digits") == Alphabet::Digits());
    CHECK(ParseAlphabetSpec("spaced-digits") == SpacedDigitsAlphabet());
    CHECK(ParseAlphabetSpec("letters") == LettersAlphabet(10));
    AlphabetSpecOptions options;
    options.size = 26;
    CHECK(ParseAlphabetSpec("letters", options) == LettersAlphabet(26));
    CHECK(ParseAlphabetSpec("paper") == PaperAlphabet());
    options.size = 5;
    options.vocabulary = &kWords;
    CHECK(ParseAlphabetSpec("random:0", options) == RandomAlphabet(0, kWords, 5));
    CHECK(ParseAlphabetSpec("random:18446744073709551615", options).Name() == "random:18446744073709551615");

    const std::string seed_error = ": the seed must be a decimal number 0..18446744073709551615";
    CHECK(SpecError("random:", options) == "random:" + seed_error);
    CHECK(SpecError("random:x", options) == "random:x" + seed_error);
    CHECK(SpecError("random:-1", options) == "random:-1" + seed_error);
    CHECK(SpecError("random:1.5", options) == "random:1.5" + seed_error);
    CHECK(SpecError("random: 1", options) == "random: 1" + seed_error);
    CHECK(SpecError("random:18446744073709551616", options) == "random:18446744073709551616" + seed_error);
    options.size = 20;
    CHECK(SpecError("random:1", options) == "random alphabet: the vocabulary has 14 distinct tokens, 20 needed");
    CHECK(SpecError("") == "empty alphabet: expected digits, spaced-digits, letters, paper, random:SEED or a file");
    CHECK(SpecError("digit") ==
          "alphabet \"digit\": no such preset or file (presets: digits, spaced-digits, letters, paper, random:SEED)");
    options.size = 60;
    CHECK(SpecError("letters", options) == "letters: size must be 1..52, got 60");

    test::TempDir dir;
    const auto json = dir.Write("mine.json", "{\"0\": \"x\", \"1\": \"y\"}");
    const Alphabet mine = ParseAlphabetSpec(json.string());
    CHECK(mine.Tokens() == std::vector<std::string>{"x", "y"});
    CHECK(mine.Name() == "mine");
    const auto bad = dir.Write("bad.txt", "a\n\nb\n");
    CHECK(SpecError(bad.string()) == bad.string() + ": line 2: empty token");
}

TEST_CASE("token lists a user loads") {
    test::TempDir dir;
    const auto file = dir.Write("tokens.txt", "alpha\r\n beta\n\nalpha\n慶\n+#");
    CHECK(LoadTokenList(file.string()) == std::vector<std::string>{"alpha", " beta", "慶", "+#"});
    const auto empty = dir.Write("empty.txt", "\n\n");
    CHECK_THROWS_WITH_AS(LoadTokenList(empty.string()), (empty.string() + ": no tokens (one token per line)").c_str(),
                         InputError);
    const std::string missing = (dir.Path() / "missing.txt").string();
    CHECK_THROWS_WITH_AS(LoadTokenList(missing), (missing + ": cannot be read").c_str(), InputError);
}

TEST_CASE("validation: a clean alphabet has no issues") {
    CHECK(ValidateAlphabet(Alphabet(), Rules()).empty());
    CHECK(ValidateAlphabet(PaperAlphabet(), Rules()).empty());
    CHECK(ValidateAlphabet(LettersAlphabet(52), Rules()).empty());
    CHECK(ValidateAlphabet(Alphabet({"慶", "+#", "2010"}), Rules()).empty());
    CHECK(DescribeIssues({}).empty());
}

TEST_CASE("validation: each refused problem, one message naming the symbols") {
    AlphabetIssue issue = OnlyIssue(Alphabet({"a", "", "c"}), Rules());
    CHECK(issue.severity == AlphabetSeverity::Refused);
    CHECK(issue.symbols == std::vector<int>{1});
    CHECK(issue.message == "symbol 1 has an empty token");

    issue = OnlyIssue(Alphabet({"a", "Lub", "c", "Lub"}), Rules());
    CHECK(issue.severity == AlphabetSeverity::Refused);
    CHECK(issue.symbols == std::vector<int>{1, 3});
    CHECK(issue.message == "symbols 1 and 3 are both \"Lub\"");
    issue = OnlyIssue(Alphabet({"x", "a", "x", "x"}), Rules());
    CHECK(issue.message == "symbols 0, 2 and 3 are all \"x\"");

    issue = OnlyIssue(Alphabet({"a", "b,c"}), Rules());
    CHECK(issue.severity == AlphabetSeverity::Refused);
    CHECK(issue.symbols == std::vector<int>{1});
    CHECK(issue.message == "symbol 1 (\"b,c\") contains the separator \",\"");
    issue = OnlyIssue(Alphabet({"a;b,", "c"}), Rules());
    CHECK(issue.message == "symbol 0 (\"a;b,\") contains the separators \",\" and \";\"");
    issue = OnlyIssue(Alphabet({"a\nb", "c"}), Rules());
    CHECK(issue.message == "symbol 0 (\"a\\nb\") contains the separator \"\\n\"");

    issue = OnlyIssue(Alphabet({"a", "b"}), Rules({}, 10));
    CHECK(issue.severity == AlphabetSeverity::Refused);
    CHECK(issue.symbols.empty());
    CHECK(issue.message == "the alphabet has 2 tokens, the task needs 10");
    CHECK(OnlyIssue(Alphabet({"a"}), Rules({}, 2)).message == "the alphabet has 1 token, the task needs 2");
    AlphabetRules small = Rules();
    small.max_size = 2;
    CHECK(OnlyIssue(Alphabet({"a", "b", "c"}), small).message == "the alphabet has 3 tokens, at most 2 can be used");

    issue = OnlyIssue(Alphabet({"a", std::string("\xC3\x28", 2)}), Rules());
    CHECK(issue.severity == AlphabetSeverity::Refused);
    CHECK(issue.message == "symbol 1 (\"\xC3(\") is not valid UTF-8");

    AlphabetRules adjacent = Rules();
    adjacent.tokens_adjacent = true;
    issue = OnlyIssue(Alphabet({"1", "10", "2"}), adjacent);
    CHECK(issue.severity == AlphabetSeverity::Refused);
    CHECK(issue.symbols == std::vector<int>{0, 1});
    CHECK(issue.message == "symbol 0 (\"1\") is a prefix of symbol 1 (\"10\"): written side by side they cannot be told apart");
}

TEST_CASE("validation: each warned problem") {
    AlphabetIssue issue = OnlyIssue(Alphabet({"cat", "b", "catalog"}), Rules());
    CHECK(issue.severity == AlphabetSeverity::Warned);
    CHECK(issue.symbols == std::vector<int>{0, 2});
    CHECK(issue.message ==
          "symbol 0 (\"cat\") is a prefix of symbol 2 (\"catalog\"): a model that leaves out a separator will be misread");
    // Every pair is named: "a" < "ab" < "abc".
    CHECK(ValidateAlphabet(Alphabet({"abc", "a", "ab"}), Rules()).size() == 3);

    issue = OnlyIssue(Alphabet({" 0", "1"}), Rules());
    CHECK(issue.severity == AlphabetSeverity::Warned);
    CHECK(issue.message == "symbol 0 (\" 0\") begins with whitespace");
    CHECK(OnlyIssue(Alphabet({"0", "1\t"}), Rules()).message == "symbol 1 (\"1\\t\") ends with whitespace");
    issue = OnlyIssue(Alphabet({"a\x01", "b"}), Rules());
    CHECK(issue.severity == AlphabetSeverity::Warned);
    CHECK(issue.message == "symbol 0 (\"a\\x01\") contains a control character");
    issue = OnlyIssue(Alphabet({"a", "\xF0\x9F\x98\x80"}), Rules());
    CHECK(issue.severity == AlphabetSeverity::Warned);
    CHECK(issue.message == "symbol 1 (\"\xF0\x9F\x98\x80\") has characters above U+FFFF, which the UI cannot draw");
}

TEST_CASE("validation: issues in symbol order, described, and required") {
    const Alphabet messy({"b,", "a", "", "a", " z"}, "messy");
    const std::vector<AlphabetIssue> issues = ValidateAlphabet(messy, Rules({","}, 6));
    CHECK(DescribeIssues(issues) ==
          "refused: the alphabet has 5 tokens, the task needs 6\n"
          "refused: symbol 0 (\"b,\") contains the separator \",\"\n"
          "refused: symbols 1 and 3 are both \"a\"\n"
          "refused: symbol 2 has an empty token\n"
          "warning: symbol 4 (\" z\") begins with whitespace");
    CHECK(HasRefusal(issues));
    CHECK_THROWS_WITH_AS(RequireUsableAlphabet(messy, Rules({","}, 6), "scene.json"),
                         "scene.json: alphabet \"messy\" cannot be used: the alphabet has 5 tokens, the task needs 6; "
                         "symbol 0 (\"b,\") contains the separator \",\"; symbols 1 and 3 are both \"a\"; "
                         "symbol 2 has an empty token",
                         InputError);
    const std::vector<AlphabetIssue> warnings = RequireUsableAlphabet(SpacedDigitsAlphabet(), Rules());
    CHECK(warnings.size() == 10);
    CHECK_FALSE(HasRefusal(warnings));
}

TEST_CASE("grid formats: separators and adjacency") {
    const AlphabetRules listing = GridAlphabetRules(*FindGridFormat("listing"));
    CHECK(listing.separators == std::vector<std::string>{",", "\n"});
    CHECK_FALSE(listing.tokens_adjacent);
    CHECK(listing.min_size == 10);
    const AlphabetRules spaced = GridAlphabetRules(*FindGridFormat("spaced"), 4);
    CHECK(spaced.separators == std::vector<std::string>{"\n"});
    CHECK_FALSE(spaced.tokens_adjacent);
    CHECK(spaced.min_size == 4);
    const AlphabetRules dense = GridAlphabetRules(*FindGridFormat("dense"));
    CHECK(dense.tokens_adjacent);
    // The paper's words work side by side; "1" and "10" do not.
    CHECK(ValidateAlphabet(PaperAlphabet(), dense).empty());
    CHECK(HasRefusal(ValidateAlphabet(
        Alphabet({"0", "1", "2", "3", "4", "5", "6", "7", "8", "10"}), dense)));
    CHECK_FALSE(HasRefusal(ValidateAlphabet(
        Alphabet({"0", "1", "2", "3", "4", "5", "6", "7", "8", "10"}), listing)));
}
