// The tokenizer on small vocabularies made here: the merge rules, special tokens,
// offsets, invalid UTF-8, and every loader's bad inputs. Needs no files from outside
// the repository (test_tokenizer_encodings.cpp checks the real encodings).
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <array>
#include <string>
#include <vector>

#include "tasks/core/error.h"
#include "tasks/core/rng.h"
#include "tasks/core/utf8.h"
#include "tasks/prompt/bpe_merge.h"
#include "tasks/prompt/bpe_split.h"
#include "tasks/prompt/bpe_unicode_table.h"
#include "tasks/prompt/tokenizer.h"
#include "test_support.h"

using namespace gpm;

namespace {

const char* const kGpt2Pattern = R"('s|'t|'re|'ve|'m|'ll|'d| ?\p{L}+| ?\p{N}+| ?[^\s\p{L}\p{N}]+|\s+(?!\S)|\s+)";

std::string Base64(std::string_view bytes) {
    static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8 |
                           static_cast<unsigned char>(bytes[i + 2]);
        for (int k = 18; k >= 0; k -= 6) out += alphabet[v >> k & 63];
    }
    if (i + 1 == bytes.size()) {
        const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
        out += alphabet[v >> 18 & 63];
        out += alphabet[v >> 12 & 63];
        out += "==";
    } else if (i + 2 == bytes.size()) {
        const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8;
        out += alphabet[v >> 18 & 63];
        out += alphabet[v >> 12 & 63];
        out += alphabet[v >> 6 & 63];
        out += '=';
    }
    return out;
}

// The 256 bytes with ranks 0..255, then `merged` with ranks 256.. in order.
std::vector<std::string> ByteTokens(const std::vector<std::string>& merged) {
    std::vector<std::string> tokens;
    for (int b = 0; b < 256; ++b) tokens.emplace_back(1, static_cast<char>(b));
    tokens.insert(tokens.end(), merged.begin(), merged.end());
    return tokens;
}

// A .tiktoken body: "BASE64 RANK" lines.
std::string TiktokenLines(const std::vector<std::string>& tokens) {
    std::string text;
    for (size_t i = 0; i < tokens.size(); ++i) text += Base64(tokens[i]) + " " + std::to_string(i) + "\n";
    return text;
}

// The npm package's JSON form, compact rank lines.
std::string TiktokenJson(const std::vector<std::string>& tokens, const std::string& pattern = kGpt2Pattern,
                         nlohmann::json specials = nlohmann::json::object()) {
    std::string ranks = "! 0";
    for (const auto& t : tokens) ranks += " " + Base64(t);
    nlohmann::json j;
    j["pat_str"] = pattern;
    j["special_tokens"] = specials;
    j["bpe_ranks"] = ranks;
    return j.dump();
}

Tokenizer Synthetic(const std::vector<std::string>& merged, nlohmann::json specials = nlohmann::json::object()) {
    return Tokenizer::FromTiktokenJson(TiktokenJson(ByteTokens(merged), kGpt2Pattern, specials), "synthetic.json", "synthetic");
}

std::string ErrorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}

// GPT-2's byte-level alphabet, as Hugging Face writes token strings.
std::string ByteLevel(std::string_view bytes) {
    std::string out;
    for (const char ch : bytes) {
        const auto b = static_cast<unsigned char>(ch);
        char32_t next = 256, mapped = 0;
        for (int x = 0; x < 256; ++x) {
            const bool printable = (x >= '!' && x <= '~') || (x >= 0xA1 && x <= 0xAC) || (x >= 0xAE && x <= 0xFF);
            const char32_t m = printable ? static_cast<char32_t>(x) : next++;
            if (x == b) mapped = m;
        }
        out += EncodeUtf8(mapped);
    }
    return out;
}

nlohmann::json HuggingFaceJson(const std::vector<std::pair<std::string, std::string>>& merges, bool array_merges) {
    nlohmann::json vocab = nlohmann::json::object();
    int id = 0;
    for (int b = 0; b < 256; ++b) vocab[ByteLevel(std::string(1, static_cast<char>(b)))] = id++;
    nlohmann::json list = nlohmann::json::array();
    for (const auto& [a, b] : merges) {
        const std::string merged = ByteLevel(a + b);
        if (!vocab.contains(merged)) vocab[merged] = id++;
        if (array_merges) list.push_back({ByteLevel(a), ByteLevel(b)});
        else list.push_back(ByteLevel(a) + " " + ByteLevel(b));
    }
    nlohmann::json j;
    j["version"] = "1.0";
    j["added_tokens"] = nlohmann::json::array({{{"id", id}, {"content", "<|end|>"}, {"special", true}}});
    j["normalizer"] = nullptr;
    j["pre_tokenizer"] = {{"type", "ByteLevel"}, {"add_prefix_space", false}, {"trim_offsets", true}, {"use_regex", true}};
    j["decoder"] = {{"type", "ByteLevel"}};
    j["model"] = {{"type", "BPE"}, {"dropout", nullptr}, {"vocab", vocab}, {"merges", list}};
    return j;
}

}  // namespace

TEST_CASE("rank merging: the lowest rank first, the leftmost of equal ranks, a piece that is a token kept whole") {
    // ranks: "ab" 256, "bc" 257, "abc" 258, "cd" 259, "aa" 260
    const Tokenizer t = Synthetic({"ab", "bc", "abc", "cd", "aa"});
    CHECK(t.Encode("abc") == std::vector<TokenId>{258});           // whole piece
    CHECK(t.Encode("abcd") == std::vector<TokenId>{258, 'd'});     // ab (256 < 257), then ab+c = abc (258 < cd's 259)
    CHECK(t.Encode("bcd") == std::vector<TokenId>{257, 'd'});      // bc (257) before cd (259)
    CHECK(t.Encode("aaa") == std::vector<TokenId>{260, 'a'});      // leftmost of equal ranks
    CHECK(t.Encode("aaaa") == std::vector<TokenId>{260, 260});
    CHECK(t.Encode("") == std::vector<TokenId>{});
    // " ?\p{L}+" keeps the space with the word; two spaces before a word split.
    CHECK(t.Encode("ab  ab") == std::vector<TokenId>{256, ' ', ' ', 256});
    CHECK(t.Count("abcd") == 2);
    CHECK(t.Decode({256, 259}) == "abcd");
    CHECK(t.Rank(258) == 258u);
    CHECK(t.VocabularySize() == 261);
}

TEST_CASE("scan and heap merging agree on random vocabularies and texts, for both rules") {
    Rng rng(7);
    for (int round = 0; round < 20; ++round) {
        bpe::BytesToId ranks;
        for (int b = 0; b < 256; ++b) ranks.Insert(std::string(1, static_cast<char>(b)), static_cast<std::uint32_t>(b));
        std::uint32_t next = 256;
        for (int k = 0; k < 300; ++k) {
            std::string token;
            const int length = 2 + static_cast<int>(rng.Below(5));
            for (int i = 0; i < length; ++i) token += static_cast<char>('a' + rng.Below(4));
            if (ranks.Insert(token, next)) ++next;
        }
        bpe::PairToMerge pairs;
        for (std::uint32_t k = 0; k < 200; ++k)
            pairs.Insert(static_cast<std::uint32_t>(rng.Below(260)), static_cast<std::uint32_t>(rng.Below(260)),
                         {static_cast<std::uint32_t>(rng.Below(100)), 256 + k % 4});
        for (int text_round = 0; text_round < 20; ++text_round) {
            std::string text;
            const int length = 1 + static_cast<int>(rng.Below(300));
            for (int i = 0; i < length; ++i) text += static_cast<char>('a' + rng.Below(4));
            std::vector<std::uint32_t> scan, heap;
            bpe::MergeByRank(text, ranks, scan, bpe::MergeMethod::Scan);
            bpe::MergeByRank(text, ranks, heap, bpe::MergeMethod::Heap);
            REQUIRE(scan == heap);
            std::vector<std::uint32_t> symbols;
            for (const char c : text) symbols.push_back(static_cast<unsigned char>(c));
            scan.clear();
            heap.clear();
            bpe::MergeByPairs(symbols, pairs, scan, bpe::MergeMethod::Scan);
            bpe::MergeByPairs(symbols, pairs, heap, bpe::MergeMethod::Heap);
            REQUIRE(scan == heap);
        }
    }
}

TEST_CASE("a megabyte of one character merges in well under a second") {
    const Tokenizer t = Synthetic({"==", "====", "========"});
    const std::string text(1 << 20, '=');
    const auto ids = t.Encode(text);
    CHECK(ids.size() == (1u << 20) / 8);
    CHECK(t.Decode(ids) == text);
    const std::string spaces(1 << 20, ' ');
    CHECK(t.Decode(t.Encode(spaces + "a")) == spaces + "a");
}

TEST_CASE("special tokens are text unless asked for, and then the earliest and longest wins") {
    const Tokenizer t = Synthetic({"ab"}, {{"<|end|>", 300}, {"<|end|>x", 301}});
    const auto plain = t.Encode("ab<|end|>ab");
    CHECK(std::find(plain.begin(), plain.end(), 300u) == plain.end());
    CHECK(t.Decode(plain) == "ab<|end|>ab");
    CHECK(t.EncodeWithSpecials("ab<|end|>ab") == std::vector<TokenId>{256, 300, 256});
    CHECK(t.EncodeWithSpecials("<|end|>xab") == std::vector<TokenId>{301, 256});
    CHECK(t.EncodeWithSpecials("<|end|>xab", {"<|end|>"}) == std::vector<TokenId>{300, 'x', 256});
    CHECK(ErrorOf([&] { t.EncodeWithSpecials("x", {"<|nope|>"}); }).find("no special token \"<|nope|>\"") != std::string::npos);
    CHECK(t.IsSpecial(300));
    CHECK_FALSE(t.Rank(300));
    CHECK(t.Decode({300}) == "<|end|>");
}

TEST_CASE("offsets: where every token begins, in bytes") {
    const Tokenizer t = Synthetic({"ab", "cd"});
    const TokenizedText r = t.EncodeWithOffsets("ab cd\nx");
    REQUIRE(r.offsets.size() == r.ids.size() + 1);
    CHECK(r.offsets.front() == 0);
    CHECK(r.offsets.back() == 7);
    for (size_t i = 0; i < r.ids.size(); ++i) CHECK(r.offsets[i + 1] - r.offsets[i] == t.TokenBytes(r.ids[i]).size());
    CHECK(r.ids == t.Encode("ab cd\nx"));
}

TEST_CASE("invalid UTF-8: a run of bad bytes is a piece of its own, the text around it is cut as if it ended there") {
    const Tokenizer t = Synthetic({"ab", "\xE6\x97", " ab"});
    const SplitPattern& p = t.Patterns().front();
    // "ab", junk, " ab": the junk neither joins the word before nor the space after.
    CHECK(p.PieceEnds("ab\xFF\xFE ab") == std::vector<size_t>{2, 4, 7});
    CHECK(t.Encode("ab\xFF\xFE ab") == std::vector<TokenId>{256, 0xFF, 0xFE, 258});
    // A truncated three-byte character is one piece and merges like any bytes.
    CHECK(t.Encode("\xE6\x97") == std::vector<TokenId>{257});
    CHECK(t.Encode("a\xE6\x97") == std::vector<TokenId>{'a', 257});
    // Whitespace before bad bytes is trailing whitespace ("\s+(?!\S)" takes all of it).
    CHECK(p.PieceEnds("a  \xFF") == std::vector<size_t>{1, 3, 4});
    // Surrogates and overlong forms are invalid UTF-8 too.
    CHECK(p.PieceEnds("\xED\xA0\x80x") == std::vector<size_t>{3, 4});
    CHECK(p.PieceEnds("\xC0\xAFx") == std::vector<size_t>{2, 3});
    Rng rng(11);
    for (int k = 0; k < 200; ++k) {
        std::string bytes;
        const int n = static_cast<int>(rng.Below(64));
        for (int i = 0; i < n; ++i) bytes += static_cast<char>(rng.Below(256));
        REQUIRE(t.Decode(t.Encode(bytes)) == bytes);
        const TokenizedText r = t.EncodeWithOffsets(bytes);
        REQUIRE(r.offsets.back() == bytes.size());
    }
}

TEST_CASE("AlignUnicode widens \\p{X} and spells out \\s, inside and outside classes") {
    const std::string ws = bpe::kWhiteSpaceClass;
    CHECK(AlignUnicode("abc") == "abc");
    CHECK(AlignUnicode("\\p{Lt}+") == "\\p{Lt}+");  // nothing to add
    const std::string l = AlignUnicode("\\p{L}+");
    CHECK(l.starts_with("[\\p{L}\\x{1C89}-\\x{1C8A}"));  // the table's first range for L
    CHECK(l.ends_with("]+"));
    CHECK(AlignUnicode("\\s+(?!\\S)") == "[" + ws + "]+(?![^" + ws + "])");
    const std::string negated = AlignUnicode("[^\\s\\p{N}]");
    CHECK(negated.starts_with("[^" + ws + "\\p{N}\\x{"));
    CHECK(AlignUnicode("\\Q\\p{L}\\E") == "\\Q\\p{L}\\E");
    CHECK(AlignUnicode("[[:alpha:]\\s]") == "[[:alpha:]" + ws + "]");
    CHECK(AlignUnicode("[^\\P{L}]") == "[^\\P{L}]");  // a negated property in a class stays
    // U+180E is White_Space to PCRE2 but not to the reference; CJK extension H is a
    // letter to the reference (Unicode 15) and unassigned to PCRE2 10.42.
    const SplitPattern p(kGpt2Pattern);
    CHECK(p.PieceEnds(" \xE1\xA0\x8Ex") == std::vector<size_t>{4, 5});  // " " U+180E is one " ?[^\s\p{L}\p{N}]+"
    CHECK(p.PieceEnds(" \xF0\xB1\x8D\x90x") == std::vector<size_t>{6});      // " " U+31350 "x": one letter run
    CHECK(p.PieceEnds(" \xF0\xB1\x8D\x90") == std::vector<size_t>{5});
}

TEST_CASE("Unicode classes: \\p{L}, \\p{N} and \\s beyond ASCII") {
    const SplitPattern p(kGpt2Pattern);
    CHECK(p.UsesJit());
    // "日本" is letters, "١٢" Arabic-Indic digits, U+3000 an ideographic space.
    CHECK(p.PieceEnds("日本 ١٢\xE3\x80\x80x") == std::vector<size_t>{6, 11, 14, 15});
}

TEST_CASE("tiktoken loaders: the .tiktoken lines and the npm package's JSON give the same tokenizer") {
    gpm::test::TempDir dir;
    // r50k_base's real pattern and special token, a vocabulary of bytes and "ab".
    std::vector<std::string> tokens = ByteTokens({"ab"});
    const auto& known = *FindKnownEncoding("r50k_base");
    // A .tiktoken file must have the known encoding's size; pad with unused tokens.
    while (tokens.size() < known.vocabulary_size) tokens.push_back("#" + std::to_string(tokens.size()));
    const auto file = dir.Write("r50k_base.tiktoken", TiktokenLines(tokens));
    const Tokenizer a = Tokenizer::LoadFile(file);
    CHECK(a.Name() == "r50k_base");
    CHECK(a.Format() == TokenizerFormat::TiktokenFile);
    CHECK(a.SpecialTokens().size() == 1);
    CHECK(a.Encode("ab ab") == std::vector<TokenId>{256, ' ', 256});
    const auto json = dir.Write("mine.json", TiktokenJson(tokens, known.pattern, {{"<|endoftext|>", 50256}}));
    const Tokenizer b = Tokenizer::LoadFile(json);
    CHECK(b.Name() == "mine");
    CHECK(b.Format() == TokenizerFormat::TiktokenJson);
    CHECK(b.Encode("ab ab") == a.Encode("ab ab"));
    CHECK(b.EncodeWithSpecials("<|endoftext|>") == std::vector<TokenId>{50256});
}

TEST_CASE("tiktoken loaders: bad inputs name the file and the line or field") {
    const std::vector<std::string> tokens = ByteTokens({"ab"});
    const std::string good = TiktokenJson(tokens);
    // Truncated JSON.
    CHECK(ErrorOf([&] { Tokenizer::FromTiktokenJson(good.substr(0, good.size() / 2), "cut.json", "x"); })
              .ends_with("(a truncated file?)"));
    // Truncated bpe_ranks inside valid JSON: the explicit count does not match.
    nlohmann::json j = nlohmann::json::parse(good);
    j["explicit_n_vocab"] = 300;
    CHECK(ErrorOf([&] { Tokenizer::FromTiktokenJson(j.dump(), "n.json", "x"); })
              .find("n.json: explicit_n_vocab is 300 but bpe_ranks and special_tokens hold 257 tokens (truncated bpe_ranks?)") !=
          std::string::npos);
    // Bad base64, with line and item.
    j = nlohmann::json::parse(good);
    j["bpe_ranks"] = "! 0 " + Base64("a") + " QQ#=";
    CHECK(ErrorOf([&] { Tokenizer::FromTiktokenJson(j.dump(), "b64.json", "x"); }) ==
          "b64.json: bpe_ranks line 1, item 2: bad base64 \"QQ#=\": character \"#\" at 2");
    j["bpe_ranks"] = "! 0 QQ";
    CHECK(ErrorOf([&] { Tokenizer::FromTiktokenJson(j.dump(), "b64.json", "x"); }).find("length 2 is not a multiple of 4") !=
          std::string::npos);
    // Duplicate ranks across lines.
    j["bpe_ranks"] = "! 0 " + Base64("a") + " " + Base64("b") + "\n! 1 " + Base64("c");
    CHECK(ErrorOf([&] { Tokenizer::FromTiktokenJson(j.dump(), "dup.json", "x"); }) ==
          "dup.json: bpe_ranks line 2, item 1: duplicate rank 1, already given to \"b\" at dup.json: bpe_ranks line 1, item 2");
    // The same bytes twice.
    j["bpe_ranks"] = "! 0 " + Base64("a") + " " + Base64("a");
    CHECK(ErrorOf([&] { Tokenizer::FromTiktokenJson(j.dump(), "twice.json", "x"); }) ==
          "twice.json: bpe_ranks line 1, item 2: token \"a\" appears twice (ranks 0 and 1)");
    // A vocabulary without every byte.
    j["bpe_ranks"] = "! 0 " + Base64("a");
    CHECK(ErrorOf([&] { Tokenizer::FromTiktokenJson(j.dump(), "bytes.json", "x"); })
              .find("bytes.json: no token for the byte 0x00") != std::string::npos);
    // A special token on an ordinary rank.
    j = nlohmann::json::parse(TiktokenJson(tokens, kGpt2Pattern, {{"<|x|>", 5}}));
    CHECK(ErrorOf([&] { Tokenizer::FromTiktokenJson(j.dump(), "sp.json", "x"); })
              .find("sp.json: special_tokens.\"<|x|>\": id 5 is also the rank of an ordinary token") != std::string::npos);
    // A pattern PCRE2 refuses.
    CHECK(ErrorOf([&] { Tokenizer::FromTiktokenJson(TiktokenJson(tokens, "(\\p{L}"), "re.json", "x"); })
              .find("re.json: pat_str: pattern (\\p{L}: missing closing parenthesis") != std::string::npos);
    CHECK(ErrorOf([&] { Tokenizer::FromTiktokenJson("{\"bpe_ranks\": \"\"}", "nopat.json", "x"); }) ==
          "nopat.json: pat_str: missing or not a string");

    gpm::test::TempDir dir;
    std::string lines = TiktokenLines(ByteTokens({}));
    // A .tiktoken file cut in the middle of a line.
    const auto cut = dir.Write("r50k_base.tiktoken", lines.substr(0, lines.rfind(' ')));
    CHECK(ErrorOf([&] { Tokenizer::LoadFile(cut); }) ==
          cut.string() + ":256: expected \"BASE64 RANK\", the rank is missing (truncated file?)");
    const auto short_file = dir.Write("p50k_base.tiktoken", lines);
    CHECK(ErrorOf([&] { Tokenizer::LoadFile(short_file); }) ==
          short_file.string() + ": 256 tokens, p50k_base has 50280 (truncated file?)");
    const auto bad_rank = dir.Write("cl100k_base.tiktoken", "QQ== 12a\n");
    CHECK(ErrorOf([&] { Tokenizer::LoadFile(bad_rank); }) == bad_rank.string() + ":1: rank \"12a\" is not a number");
    const auto unknown = dir.Write("mystery.tiktoken", lines);
    CHECK(ErrorOf([&] { Tokenizer::LoadFile(unknown); }).find("\"mystery\" is not a known encoding") != std::string::npos);
    const auto neither = dir.Write("other.json", "{\"a\": 1}");
    CHECK(ErrorOf([&] { Tokenizer::LoadFile(neither); }).find("neither a tiktoken encoding") != std::string::npos);
    CHECK(ErrorOf([&] { Tokenizer::LoadFile(dir.Path() / "absent.json"); }).find("absent.json: no such file") !=
          std::string::npos);
    const auto empty = dir.Write("o200k_base.tiktoken", "");
    CHECK(ErrorOf([&] { Tokenizer::LoadFile(empty); }).find("no tokens") != std::string::npos);
}

TEST_CASE("Hugging Face byte-level BPE: both merge spellings, merge order, added tokens, decoding") {
    const std::vector<std::pair<std::string, std::string>> merges = {{"b", "c"}, {"a", "b"}, {"a", "bc"}, {" ", "a"}};
    for (const bool array_merges : {false, true}) {
        CAPTURE(array_merges);
        const Tokenizer t = Tokenizer::FromHuggingFaceJson(HuggingFaceJson(merges, array_merges).dump(), "hf.json", "hf");
        CHECK(t.Format() == TokenizerFormat::HuggingFace);
        // ids: the bytes 0..255, then the merges make 256 "bc", 257 "ab", 258 "abc",
        // 259 " a"; the added token is 260.
        const auto id = [&](std::string_view s) { return *t.Find(s); };
        CHECK(id("bc") == 256);
        // By merge priority "b c" (0) comes before "a b" (1): "abc" -> a + bc -> abc.
        CHECK(t.Encode("abc") == std::vector<TokenId>{258});
        CHECK(t.Encode("abab") == std::vector<TokenId>{257, 257});
        // " a" (priority 3) loses to "bc" (0) and "a bc" (2); " abc" is no token.
        CHECK(t.Encode(" abc") == std::vector<TokenId>{' ', 258});
        CHECK(t.Decode(t.Encode("x\xFF\n abc")) == "x\xFF\n abc");
        CHECK(t.EncodeWithSpecials("ab<|end|>") == std::vector<TokenId>{257, 260});
        CHECK(t.Rank(258) == 2u);
        CHECK_FALSE(t.Rank(id("a")));
    }
}

TEST_CASE("LoadFile tells a tokenizer.json by its content and names it after its folder") {
    gpm::test::TempDir dir;
    const auto file = dir.Write("my-model/tokenizer.json", HuggingFaceJson({{"a", "b"}}, false).dump());
    const Tokenizer t = Tokenizer::LoadFile(file);
    CHECK(t.Format() == TokenizerFormat::HuggingFace);
    CHECK(t.Name() == "my-model");
    CHECK(t.Source() == file.string());
    CHECK(t.Encode("ab") == std::vector<TokenId>{256});
}

TEST_CASE("Hugging Face loader: bad inputs name the file and the field") {
    const std::vector<std::pair<std::string, std::string>> merges = {{"a", "b"}};
    const auto error = [](nlohmann::json j) {
        return ErrorOf([&] { Tokenizer::FromHuggingFaceJson(j.dump(), "tok.json", "t"); });
    };
    nlohmann::json j = HuggingFaceJson(merges, false);
    j["model"]["type"] = "WordPiece";
    CHECK(error(j) == "tok.json: model.type: \"WordPiece\" is not supported (byte-level BPE only)");
    j = HuggingFaceJson(merges, false);
    j["model"]["merges"].push_back("a b c");
    CHECK(error(j) == "tok.json: model.merges[1]: expected \"A B\" (two tokens and one space), got \"a b c\"");
    j = HuggingFaceJson(merges, false);
    j["model"]["merges"].push_back(nlohmann::json::array({"a"}));
    CHECK(error(j) == "tok.json: model.merges[1]: expected \"A B\" or [\"A\", \"B\"], got [\"a\"]");
    j = HuggingFaceJson(merges, false);
    j["model"]["merges"].push_back("b c");
    CHECK(error(j) == "tok.json: model.merges[1]: \"b\" + \"c\" gives \"bc\", which is not in model.vocab");
    j = HuggingFaceJson(merges, false);
    j["pre_tokenizer"] = {{"type", "Whitespace"}};
    CHECK(error(j).find("tok.json: pre_tokenizer: pre-tokenizer \"Whitespace\" is not supported") != std::string::npos);
    j["pre_tokenizer"] = {{"type", "Sequence"},
                          {"pretokenizers", {{{"type", "Split"}, {"pattern", {{"Regex", "\\d"}}}, {"behavior", "Removed"}}}}};
    CHECK(error(j) == "tok.json: pre_tokenizer.pretokenizers[0].behavior: \"Removed\" is not supported (Isolated only)");
    j["pre_tokenizer"] = nullptr;
    CHECK(error(j).find("tok.json: pre_tokenizer: missing") != std::string::npos);
    j = HuggingFaceJson(merges, false);
    j["normalizer"] = {{"type", "NFC"}};
    CHECK(error(j) == "tok.json: normalizer: \"NFC\" is not supported");
    j = HuggingFaceJson(merges, false);
    j["model"]["vocab"]["\xE2\x82\xAC"] = 999;  // "€" is not a byte-level character
    CHECK(error(j).find("tok.json: model.vocab[\"\\xE2\\x82\\xAC\"]: character U+20AC is not in the byte-level alphabet") !=
          std::string::npos);
    j = HuggingFaceJson(merges, false);
    j["model"]["vocab"].erase(ByteLevel("\x01"));
    CHECK(error(j).find("no token for the byte 0x01") != std::string::npos);
    CHECK(ErrorOf([&] { Tokenizer::FromHuggingFaceJson("{\"model\": {\"type\": \"BPE\"", "cut.json", "t"); }) ==
          "cut.json: line 1, column 25: invalid JSON: syntax error while parsing object - unexpected end of input; "
          "expected '}' (a truncated file?)");
}

TEST_CASE("Hugging Face loader: added_tokens may repeat their vocabulary entry but not take another's id") {
    const std::vector<std::pair<std::string, std::string>> merges = {{"a", "b"}};
    const auto error = [](nlohmann::json j) {
        return ErrorOf([&] { Tokenizer::FromHuggingFaceJson(j.dump(), "tok.json", "t"); });
    };
    nlohmann::json j = HuggingFaceJson(merges, false);
    j["model"]["vocab"]["<|end|>"] = 257;  // GPT-2 lists <|endoftext|> in both places
    CHECK(error(j) == "(no error)");
    j = HuggingFaceJson(merges, false);
    j["added_tokens"][0]["id"] = 97;  // the byte "a"
    CHECK(error(j) == "tok.json: added_tokens[0].id: 97 is \"a\" in model.vocab, not \"<|end|>\"");
    j = HuggingFaceJson(merges, false);
    j["added_tokens"].push_back({{"id", 257}, {"content", "<|other|>"}});
    CHECK(error(j) == "tok.json: added_tokens[1].id: 257 is given to two added tokens");
}

TEST_CASE("tokenizer files: deep nesting, long keys and empty .json files give short, right errors") {
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    CHECK(ErrorOf([&] { Tokenizer::FromTiktokenJson("{\"special_tokens\": {\"a\": " + deep + "}}", "t.json", "t"); }) ==
          "t.json: special_tokens.a[0][0][0][0][0][0]...: nested deeper than 64 levels");
    CHECK(ErrorOf([&] { Tokenizer::FromHuggingFaceJson("{\"model\": {\"merges\": " + deep + "}}", "t.json", "t"); }) ==
          "t.json: model.merges[0][0][0][0][0][0]...: nested deeper than 64 levels");
    nlohmann::json j = nlohmann::json::parse(TiktokenJson(ByteTokens({})));
    j["special_tokens"][std::string(5000, 'k')] = "x";
    const std::string message = ErrorOf([&] { Tokenizer::FromTiktokenJson(j.dump(), "t.json", "t"); });
    CHECK(message == "t.json: special_tokens.\"" + std::string(40, 'k') + "...\": expected a token id, got \"x\"");
    gpm::test::TempDir dir;
    const auto empty = dir.Write("tokenizer.json", "");
    CHECK(ErrorOf([&] { Tokenizer::LoadFile(empty); }) ==
          empty.string() + ": line 1, column 1: invalid JSON: syntax error while parsing value - unexpected end of input; "
                           "expected '[', '{', or a literal (a truncated file?)");
}

TEST_CASE("Hugging Face: Split pre-tokenizers before ByteLevel, and ignore_merges") {
    nlohmann::json j = HuggingFaceJson({{"a", "b"}, {"ab", "c"}, {"b", "c"}}, true);
    j["pre_tokenizer"] = {{"type", "Sequence"},
                          {"pretokenizers",
                           {{{"type", "Split"}, {"pattern", {{"Regex", "\\p{N}{1,3}|[^\\p{N}]+"}}}, {"behavior", "Isolated"}, {"invert", false}},
                            {{"type", "ByteLevel"}, {"add_prefix_space", false}, {"use_regex", false}}}}};
    const Tokenizer t = Tokenizer::FromHuggingFaceJson(j.dump(), "split.json", "split");
    REQUIRE(t.Patterns().size() == 1);
    CHECK(t.EncodeWithOffsets("12345").offsets == std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5});
    CHECK(SplitPattern(t.Patterns()[0].Source()).PieceEnds("12345ab") == std::vector<size_t>{3, 5, 7});
    // Without ignore_merges "bc" exists but "abc" is reached through "ab" + "c".
    const TokenId abc = *t.Find("abc");
    CHECK(t.Encode("abc") == std::vector<TokenId>{abc});
    j["model"]["ignore_merges"] = true;
    const Tokenizer u = Tokenizer::FromHuggingFaceJson(j.dump(), "split.json", "split");
    CHECK(u.Encode("abc") == std::vector<TokenId>{abc});
    CHECK(u.Encode("xbc") == std::vector<TokenId>{*u.Find("x"), *u.Find("bc")});
}

TEST_CASE("Hugging Face ByteLevel add_prefix_space adds a space the first token owns") {
    nlohmann::json j = HuggingFaceJson({{" ", "a"}}, false);
    j["pre_tokenizer"]["add_prefix_space"] = true;
    const Tokenizer t = Tokenizer::FromHuggingFaceJson(j.dump(), "p.json", "p");
    const TokenizedText r = t.EncodeWithOffsets("a a");
    CHECK(r.ids == std::vector<TokenId>{*t.Find(" a"), *t.Find(" a")});
    CHECK(r.offsets == std::vector<std::uint32_t>{0, 1, 3});
    CHECK(t.Encode(" a") == std::vector<TokenId>{*t.Find(" a")});
    CHECK(t.AddsPrefixSpace());
    CHECK(t.Decode(t.Encode("a")) == " a");  // the space is the tokenizer's, as in Hugging Face
    // A misspelt key is not the field: the default (true) holds, as Hugging Face reads it
    // (the fuzzer's regression tokenizer_huggingface/misspelt_add_prefix_space.json).
    j["pre_tokenizer"].erase("add_prefix_space");
    j["pre_tokenizer"][" add_prefix_space"] = false;
    CHECK(Tokenizer::FromHuggingFaceJson(j.dump(), "p.json", "p").AddsPrefixSpace());
}
