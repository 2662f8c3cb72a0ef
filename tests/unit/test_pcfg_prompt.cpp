// The sequence prompt format, its decoder, and running models on PCFG tasks.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "tasks/core/error.h"
#include "tasks/core/rng.h"
#include "tasks/model/builtin_identity.h"
#include "tasks/prompt/alphabet_presets.h"
#include "tests/skip.h"
#include "tasks/prompt/sequence_format.h"
#include "tasks/transform/pcfg_eval.h"

using namespace gpm;

namespace {

using Seq = std::vector<int>;

const SequenceFormat& Paper() {
    const SequenceFormat* format = FindSequenceFormat("paper");
    REQUIRE(format != nullptr);
    return *format;
}

const SequenceFormat& Lines() {
    const SequenceFormat* format = FindSequenceFormat("lines");
    REQUIRE(format != nullptr);
    return *format;
}

std::string DecodeError(std::string_view text, const Alphabet& alphabet = Alphabet()) {
    const SequenceDecodeResult result = DecodeSequence(text, Paper(), alphabet);
    CHECK_FALSE(result.sequence.has_value());
    return result.error;
}

Seq Decoded(std::string_view text, const Alphabet& alphabet = Alphabet(), const SequenceFormat* format = nullptr) {
    const SequenceDecodeResult result = DecodeSequence(text, format ? *format : Paper(), alphabet);
    INFO(result.error);
    REQUIRE(result.sequence.has_value());
    CHECK(result.error.empty());
    return *result.sequence;
}

// Answers with a fixed text, or throws.
class FixedModel : public Model {
public:
    explicit FixedModel(std::string text, bool fail = false) : m_text(std::move(text)), m_fail(fail) {}
    std::string Name() const override { return "fixed"; }
    bool IsBaseline() const override { return true; }
    std::vector<Completion> Complete(const CompletionRequest&) override {
        if (m_fail) throw std::runtime_error("connection refused");
        Completion c;
        c.text = m_text;
        c.finish_reason = "stop";
        return {c};
    }

private:
    std::string m_text;
    bool m_fail;
};

std::vector<std::string> SyntheticVocabulary() {
    // Words that share prefixes ("ab", "abc") on purpose.
    std::vector<std::string> words;
    for (char a = 'a'; a <= 'z'; ++a) {
        words.emplace_back(1, a);
        for (char b = 'a'; b <= 'f'; ++b) {
            words.push_back(std::string{a, b});
            words.push_back(std::string{a, b, 'c'});
        }
    }
    return words;
}

}  // namespace

TEST_CASE("sequence formats: paper and lines, each described") {
    CHECK(SequenceFormatNames() == "paper, lines");
    for (const auto& format : SequenceFormats()) {
        CHECK(FindSequenceFormat(format.name) == &format);
        CHECK(format.description.back() == '.');
    }
    CHECK(FindSequenceFormat("Paper") == nullptr);
    CHECK(SequenceStopStrings(Paper()) == std::vector<std::string>{";", "\n"});
    CHECK(SequenceStopStrings(Lines()) == std::vector<std::string>{"\n"});
}

TEST_CASE("the paper's PCFG prompt byte for byte") {
    const std::vector<SequencePair> examples = {
        {{6, 7, 7, 8, 1, 5, 9, 8, 9}, {1, 5, 9, 8, 9, 7, 7, 6, 6}},
        {{4, 3, 0, 3, 5, 0, 2, 3, 8}, {5, 0, 2, 3, 8, 3, 3, 4, 4}},
    };
    const Seq query = {1, 3, 3, 3, 7, 0, 1, 9, 9};
    CHECK(EncodeSequencePrompt(examples, query, Paper(), Alphabet()) ==
          " 6 7 7 8 1 5 9 8 9, 1 5 9 8 9 7 7 6 6; 4 3 0 3 5 0 2 3 8, 5 0 2 3 8 3 3 4 4; 1 3 3 3 7 0 1 9 9,");
    CHECK(EncodeSequencePrompt(examples, query, Lines(), Alphabet()) ==
          " 6 7 7 8 1 5 9 8 9, 1 5 9 8 9 7 7 6 6\n 4 3 0 3 5 0 2 3 8, 5 0 2 3 8 3 3 4 4\n 1 3 3 3 7 0 1 9 9,");
    CHECK(EncodeSequencePrompt({}, {1, 2}, Paper(), Alphabet()) == " 1 2,");
    CHECK(EncodeSequence({1, 5, 9}, Paper(), Alphabet()) == " 1 5 9");
    CHECK(EncodeSequenceAnswer({1, 5, 9}, Paper(), Alphabet()) == " 1 5 9;");
    CHECK(EncodeSequenceAnswer({1, 5, 9}, Lines(), Alphabet()) == " 1 5 9\n");
    CHECK(EncodeSequence({0, 9}, Paper(), PaperAlphabet()) == " offence Chromebook");
    CHECK_THROWS_WITH_AS(EncodeSequence({10}, Paper(), Alphabet()),
                         "symbol 10 has no token: alphabet \"digits\" has 10 tokens", InputError);
    CHECK_THROWS_AS(EncodeSequencePrompt({{{1}, {12}}}, {1}, Paper(), Alphabet()), InputError);
}

TEST_CASE("the decoder is tolerant of spacing and stops at ';' or a line break") {
    CHECK(Decoded(" 1 5 9;") == Seq{1, 5, 9});
    CHECK(Decoded(" 1 5 9") == Seq{1, 5, 9});  // a server cut at the stop string
    CHECK(Decoded("1 5 9") == Seq{1, 5, 9});
    CHECK(Decoded("  1  5\t9 ;") == Seq{1, 5, 9});
    CHECK(Decoded("\n\n 1 5 9") == Seq{1, 5, 9});
    CHECK(Decoded(" 1 5 9; 2 3 4, 4 3 2;") == Seq{1, 5, 9});
    CHECK(Decoded(" 1 5\n 9") == Seq{1, 5});
    CHECK(Decoded(" 1 5\r\n") == Seq{1, 5});
    CHECK(Decoded(";").empty());
    CHECK(Decoded("  ; 1 2").empty());
    // Longest match first: with "1" and "10" the text " 10" is one symbol.
    const Alphabet ten({"1", "10", "0"});
    CHECK(Decoded(" 10 1 0", ten) == Seq{1, 0, 2});
    // Tokens that begin with a space, written after the format's space or not.
    CHECK(Decoded("  0  1;", SpacedDigitsAlphabet()) == Seq{0, 1});
    CHECK(Decoded(" 0 1", SpacedDigitsAlphabet()) == Seq{0, 1});
    CHECK(Decoded("\n 7", SpacedDigitsAlphabet()) == Seq{7});
    CHECK(Decoded(" 1 2\n 3", Alphabet(), &Lines()) == Seq{1, 2});
    CHECK(Decoded(" 1 2 ; 3", Alphabet({"1", "2", "3", ";"}), &Lines()) == Seq{0, 1, 3, 2});
}

TEST_CASE("the decoder is strict about unknown tokens, with positions") {
    CHECK(DecodeError("") == "empty completion: no sequence");
    CHECK(DecodeError(" \n\t ") == "empty completion: no sequence");
    CHECK(DecodeError(" 1 x 2") == "unknown token \"x\" at position 4");
    CHECK(DecodeError(" 12 3") == "unknown token \"12\" at position 2");
    CHECK(DecodeError(" 1, 2") == "unexpected \",\" at position 3 after 1 symbol");
    CHECK(DecodeError(" 1 2, 3") == "unexpected \",\" at position 5 after 2 symbols");
    CHECK(DecodeError(" abc") == "unknown token \"abc\" at position 2");
    CHECK(DecodeError(" 1 2x;") == "unknown token \"2x\" at position 4");
    // Positions count characters, not bytes.
    const Alphabet cjk({"慶", "a"});
    CHECK(Decoded(" 慶 a 慶", cjk) == Seq{0, 1, 0});
    CHECK(DecodeError(" 慶 慶 b", cjk) == "unknown token \"b\" at position 6");
    CHECK(DecodeError(" Chromebookx", PaperAlphabet()) == "unknown token \"Chromebookx\" at position 2");
    CHECK(DecodeError(" Chrome", PaperAlphabet()) == "unknown token \"Chrome\" at position 2");
    // A long piece is cut in the message.
    CHECK(DecodeError(" 1 " + std::string(40, 'z')) == "unknown token \"" + std::string(24, 'z') + "\" at position 4");
}

TEST_CASE("encode and decode round trip under every preset and 100 random alphabets") {
    std::vector<Alphabet> alphabets = {Alphabet::Digits(), SpacedDigitsAlphabet(), LettersAlphabet(10),
                                       LettersAlphabet(52), PaperAlphabet()};
    const std::vector<std::string> synthetic = SyntheticVocabulary();
    for (std::uint64_t seed = 0; seed < 100; ++seed) alphabets.push_back(RandomAlphabet(seed, synthetic, 10));
    std::string why;
    try {
        const auto& dictionary = DefaultVocabulary();
        for (std::uint64_t seed = 0; seed < 100; ++seed) alphabets.push_back(RandomAlphabet(seed, dictionary, 10));
    } catch (const InputError& e) {
        gpm::test::Skip("the word list", std::string(e.what()) + "; scripts/setup installs wamerican");
    }
    Rng rng(11);
    int checked = 0;
    for (const Alphabet& alphabet : alphabets) {
        CAPTURE(alphabet.Name());
        for (const SequenceFormat* format : {&Paper(), &Lines()}) {
            for (int trial = 0; trial < 5; ++trial) {
                Seq sequence(static_cast<size_t>(rng.Between(1, 40)));
                for (auto& s : sequence) s = static_cast<int>(rng.Below(static_cast<std::uint64_t>(alphabet.Size())));
                const std::string answer = EncodeSequenceAnswer(sequence, *format, alphabet);
                CHECK(Decoded(answer, alphabet, format) == sequence);
                // As a server returns it, cut at the stop string; and with more after it.
                CHECK(Decoded(EncodeSequence(sequence, *format, alphabet), alphabet, format) == sequence);
                CHECK(Decoded(answer + EncodeSequence({0, 1}, *format, alphabet), alphabet, format) == sequence);
                ++checked;
            }
        }
    }
    CHECK(checked >= 105 * 10);
    // The empty sequence round-trips where the separator is visible.
    CHECK(Decoded(EncodeSequenceAnswer({}, Paper(), Alphabet())).empty());
}

TEST_CASE("alphabet rules for sequence formats") {
    const AlphabetRules paper = SequenceAlphabetRules(Paper(), 10);
    CHECK(paper.separators == std::vector<std::string>{",", ";", "\n"});
    CHECK_FALSE(paper.tokens_adjacent);
    CHECK(paper.min_size == 10);
    CHECK(SequenceAlphabetRules(Lines()).separators == std::vector<std::string>{",", "\n"});
    CHECK(ValidateAlphabet(PaperAlphabet(), paper).empty());
    CHECK(ValidateAlphabet(Alphabet(), paper).empty());
    CHECK_FALSE(HasRefusal(ValidateAlphabet(SpacedDigitsAlphabet(), paper)));
    CHECK(HasRefusal(ValidateAlphabet(Alphabet({"a", "b;"}), SequenceAlphabetRules(Paper(), 2))));
    CHECK_FALSE(HasRefusal(ValidateAlphabet(Alphabet({"a", "b;"}), SequenceAlphabetRules(Lines(), 2))));
}

TEST_CASE("one-row grids carry sequences in the structured prompt") {
    const Grid grid = SequenceToGrid({3, 0, 255});
    CHECK(grid.rows == 1);
    CHECK(grid.cols == 3);
    CHECK(GridToSequence(grid) == Seq{3, 0, 255});
    CHECK(SequenceToGrid({}).cols == 0);
    CHECK(GridToSequence(SequenceToGrid({})).empty());
    CHECK_THROWS_WITH_AS(SequenceToGrid({256}), "symbol 256 does not fit a grid cell (0..255)", InputError);
}

TEST_CASE("a PCFG request: prompt, structured prompt, stop strings, token budget") {
    const PcfgTask task = GeneratePcfgTask(8, 3, 42);
    PcfgPromptSettings settings;
    const CompletionRequest request = BuildPcfgRequest(task, settings);
    CHECK(request.prompt ==
          " 6 3 2 7 5 4 8 3, 3 3 8 4 5 7 2 3 6 6; 5 4 8 9 3 2 4 3, 3 3 4 2 3 9 8 4 5 5; 4 7 8 5 0 8 0 2, 2 2 0 8 0 5 8 "
          "7 4 4; 8 1 3 9 7 0 5 5, 5 5 5 0 7 9 3 1 8 8; 0 2 9 0 6 1 4 3, 3 3 4 1 6 0 9 2 0 0; 8 0 6 5 6 5 5 7,");
    CHECK(request.prompt == BuildPcfgPrompt(task, settings));
    CHECK(request.stop == std::vector<std::string>{";", "\n"});
    CHECK(request.max_tokens == 32 * 2 + 1 + 16);
    REQUIRE(request.structured);
    const StructuredPrompt& structured = *request.structured;
    REQUIRE(structured.examples.size() == 5);
    CHECK(structured.examples[0].input == SequenceToGrid(task.examples[0].input));
    CHECK(structured.examples[4].output == SequenceToGrid(task.examples[4].output));
    CHECK(structured.query == SequenceToGrid(task.query.input));
    CHECK(structured.alphabet_size == 10);
    const std::string answer = structured.encode_answer(SequenceToGrid(task.query.output));
    CHECK(answer == " 7 7 5 5 6 5 6 0 8 8;");
    CHECK(Decoded(answer) == task.query.output);

    settings.alphabet = PaperAlphabet();
    settings.format = "lines";
    const CompletionRequest words = BuildPcfgRequest(task, settings);
    CHECK(words.prompt.starts_with(" swung Fail Lub Ul symb Chev escalate Fail, Fail Fail escalate"));
    CHECK(words.stop == std::vector<std::string>{"\n"});
    CHECK(words.max_tokens == 32 * 11 + 1 + 16);
    CHECK(words.structured->encode_answer(SequenceToGrid({0, 9})) == " offence Chromebook\n");

    settings.format = "csv";
    CHECK_THROWS_WITH_AS(BuildPcfgRequest(task, settings),
                         "unknown sequence format \"csv\", expected one of: paper, lines", InputError);
}

TEST_CASE("RunPcfgTask scores by exact match and records what went wrong") {
    PcfgPromptSettings settings;
    IdentityModel identity;
    const PcfgTask copy = GeneratePcfgTask(8, 0, 1);
    const PcfgTaskResult ok = RunPcfgTask(copy, settings, identity);
    CHECK(ok.correct);
    CHECK(ok.k == 8);
    CHECK(ok.w == 0);
    CHECK(ok.seed == 1);
    CHECK(ok.program == "x[0:8]");
    CHECK(ok.prediction == copy.query.input);
    CHECK(ok.decode_error.empty());
    CHECK(ok.prompt == BuildPcfgPrompt(copy, settings));

    const PcfgTask shift = GeneratePcfgTask(4, 1, 7);  // shift(x[0:4])
    const PcfgTaskResult wrong = RunPcfgTask(shift, settings, identity);
    CHECK_FALSE(wrong.correct);
    CHECK(wrong.prediction == shift.query.input);
    CHECK(wrong.expected == Seq{0, 2, 2, 7});

    FixedModel right(" 0 2 2 7; 1 2");
    CHECK(RunPcfgTask(shift, settings, right).correct);
    FixedModel longer(" 0 2 2 7 7");
    CHECK_FALSE(RunPcfgTask(shift, settings, longer).correct);
    FixedModel garbage(" 0 2 two");
    const PcfgTaskResult bad = RunPcfgTask(shift, settings, garbage);
    CHECK_FALSE(bad.correct);
    CHECK(bad.decode_error == "unknown token \"two\" at position 6");
    CHECK_FALSE(bad.prediction.has_value());
    FixedModel failing("", true);
    const PcfgTaskResult failed = RunPcfgTask(shift, settings, failing);
    CHECK(failed.completion.error == "connection refused");
    CHECK(failed.completion.finish_reason == "error");
    CHECK_FALSE(failed.correct);

    const std::string line = PcfgResultToJsonLine(bad);
    CHECK(line.starts_with("{\"k\":4,\"w\":1,\"seed\":7,\"program\":\"shift(x[0:4])\",\"correct\":false,"));
    CHECK(line.find("\"decode_error\":\"unknown token \\\"two\\\" at position 6\"") != std::string::npos);
    CHECK(line.find("\"prediction\":null") != std::string::npos);
}

TEST_CASE("summaries per cell, the paper's table, and a sweep") {
    PcfgSummary summary(PcfgSweepCells(PcfgSweepOptions{}));
    CHECK(summary.cells.size() == 21);
    PcfgTaskResult r;
    r.k = 8;
    r.w = 3;
    r.correct = true;
    summary.Add(r);
    r.correct = false;
    r.decode_error = "empty completion: no sequence";
    r.completion.finish_reason = "no_program";
    summary.Add(r);
    r = {};
    r.k = 1;
    r.w = 0;
    r.correct = true;
    summary.Add(r);
    const PcfgCellSummary* cell = summary.Find(8, 3);
    REQUIRE(cell);
    CHECK(cell->tasks == 2);
    CHECK(cell->correct == 1);
    CHECK(cell->decode_errors == 1);
    CHECK(cell->no_answer == 1);
    CHECK(cell->Accuracy() == doctest::Approx(50.0));
    CHECK(summary.Tasks() == 3);
    CHECK(summary.Correct() == 2);
    CHECK(summary.MeanAccuracy() == doctest::Approx(75.0));  // cells without tasks left out
    CHECK(summary.Find(64, 0) == nullptr);
    CHECK(FormatPcfgTable(summary, {1, 8}, {0, 3, 7}) ==
          "  k\\w    0    3    7\n"
          "    1  100    -    -\n"
          "    8    -   50    -\n");
    r.k = 64;  // a cell outside the grid is added
    summary.Add(r);
    CHECK(summary.Find(64, 0) != nullptr);

    PcfgSweepOptions sweep;
    sweep.ks = {2, 4};
    sweep.ws = {0, 1};
    sweep.tasks_per_cell = 5;
    IdentityModel identity;
    int seen = 0;
    const PcfgSummary result = RunPcfgSweep(sweep, PcfgPromptSettings{}, identity, {},
                                            [&](const PcfgTask& task, const PcfgTaskResult& res) {
                                                CHECK(task.k == res.k);
                                                ++seen;
                                                return true;
                                            });
    CHECK(seen == 20);
    CHECK(result.Tasks() == 20);
    CHECK(result.Find(2, 0)->Accuracy() == doctest::Approx(100.0));
    CHECK(result.Find(4, 0)->Accuracy() == doctest::Approx(100.0));
    const PcfgSummary stopped =
        RunPcfgSweep(sweep, PcfgPromptSettings{}, identity, {}, [](const PcfgTask&, const PcfgTaskResult&) { return false; });
    CHECK(stopped.Tasks() == 1);

    PcfgPromptSettings refused;
    refused.alphabet = Alphabet({"0", "1", "2", "3", "4", "5", "6", "7", "8", "9,"}, "comma");
    CHECK_THROWS_WITH_AS(RunPcfgSweep(sweep, refused, identity),
                         "PCFG sweep: alphabet \"comma\" cannot be used: symbol 9 (\"9,\") contains the separator \",\"",
                         InputError);
    CHECK(HasRefusal(ValidatePcfgAlphabet(refused)));
    CHECK(ValidatePcfgAlphabet(PcfgPromptSettings{}).empty());
}
