#pragma once
// Byte-level BPE tokenizers, exact to the reference implementations: OpenAI's
// tiktoken encodings (r50k_base, p50k_base — text-davinci-003's —, p50k_edit,
// cl100k_base, o200k_base) and Hugging Face `tokenizer.json` files whose model is
// byte-level BPE (GPT-2, Llama 3, Qwen 2 style).
//
// Sources it reads (tokenizer_load.cpp):
//   tiktoken JSON  the files of the npm package `tiktoken` (encoders/NAME.json):
//                  {"pat_str", "special_tokens", "bpe_ranks", "explicit_n_vocab"?}
//                  where bpe_ranks is lines of "! FIRST_RANK TOKEN TOKEN ..." (base64
//                  tokens with consecutive ranks) or of "TOKEN RANK".
//   .tiktoken      lines "BASE64 RANK"; the file holds no pattern, so its name must be
//                  a known encoding's (cl100k_base.tiktoken) to supply pattern and
//                  special tokens.
//   tokenizer.json model.type "BPE" with a ByteLevel pre-tokenizer; merges as "a b"
//                  or ["a", "b"]; optional Split pre-tokenizers before ByteLevel.
//
// Encoding: the text is cut by the pattern (bpe_split.h), each piece becomes one
// token if it is one, else it is byte-pair merged (bpe_merge.h). Special tokens are
// plain text to Encode(); EncodeWithSpecials() turns them into their ids. Nothing is
// added around the text (no BOS/EOS: Hugging Face's post-processor is not applied).
//
// Invalid UTF-8 (a decision: the reference takes a JS string, which cannot hold it):
// a run of bytes that are not valid UTF-8 is a piece of its own, byte-pair merged,
// and the valid text on either side is cut as if the run were the end or the start
// of the text. So Encode(a + junk + b) == Encode(a) + merge(junk) + Encode(b) for
// valid a and b, and Decode(Encode(text)) == text for every byte string (with " "
// before it where a Hugging Face ByteLevel step adds a prefix space: AddsPrefixSpace).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tasks/prompt/bpe_merge.h"
#include "tasks/prompt/bpe_split.h"

namespace gpm {

using TokenId = std::uint32_t;

enum class TokenizerFormat { TiktokenJson, TiktokenFile, HuggingFace };

// The encodings tiktoken defines, with their patterns and special tokens (a
// .tiktoken file needs them).
struct KnownEncoding {
    std::string name;
    std::string pattern;
    std::vector<std::pair<std::string, TokenId>> special_tokens;
    size_t vocabulary_size;  // ordinary + special tokens
};
const std::vector<KnownEncoding>& KnownEncodings();
const KnownEncoding* FindKnownEncoding(std::string_view name);

// Ids and where each token begins in the text: offsets[i] for token i, and
// offsets[ids.size()] == text.size(). A token covers [offsets[i], offsets[i+1]).
struct TokenizedText {
    std::vector<TokenId> ids;
    std::vector<std::uint32_t> offsets;
};

struct TokenizerBuilder;  // tokenizer_load.cpp

class Tokenizer {
public:
    // ---- loading (tokenizer_load.cpp). `label` names the source in messages. All
    // throw InputError naming the label and the line, item or field at fault.
    static Tokenizer FromTiktokenJson(std::string_view json_text, const std::string& label, std::string name);
    static Tokenizer FromTiktokenFile(std::string_view text, const std::string& label, std::string name);
    static Tokenizer FromHuggingFaceJson(std::string_view json_text, const std::string& label, std::string name);
    // By content: tiktoken JSON (has "bpe_ranks"), tokenizer.json (has "model"), else
    // .tiktoken lines. The name is the file's stem ("p50k_base"), or for a file called
    // tokenizer.json its folder's name.
    static Tokenizer LoadFile(const std::filesystem::path& file);

    Tokenizer(Tokenizer&&) noexcept;
    Tokenizer& operator=(Tokenizer&&) noexcept;
    ~Tokenizer();

    const std::string& Name() const { return m_name; }
    const std::string& Source() const { return m_source; }
    TokenizerFormat Format() const { return m_format; }
    const std::vector<SplitPattern>& Patterns() const { return m_patterns; }
    // Hugging Face ByteLevel add_prefix_space (its default when the field is missing):
    // a text not starting with " " is encoded with one before it.
    bool AddsPrefixSpace() const { return m_add_prefix_space; }

    // ---- encoding
    std::vector<TokenId> Encode(std::string_view text) const;
    void EncodeInto(std::string_view text, std::vector<TokenId>& out) const;
    TokenizedText EncodeWithOffsets(std::string_view text) const;
    size_t Count(std::string_view text) const;
    // Special tokens found in the text become their ids: those named in `allowed`,
    // or every one when `allowed` is empty. Throws InputError for an unknown name.
    std::vector<TokenId> EncodeWithSpecials(std::string_view text, const std::vector<std::string>& allowed = {}) const;

    // ---- decoding and the vocabulary
    // Throws InputError for an id that is not in the vocabulary.
    std::string Decode(const std::vector<TokenId>& ids) const;
    std::string_view TokenBytes(TokenId id) const;
    bool Contains(TokenId id) const { return id < m_kind.size() && m_kind[id] != Kind::Absent; }
    bool IsSpecial(TokenId id) const { return id < m_kind.size() && m_kind[id] == Kind::Special; }
    // The merge priority of the token: its rank in tiktoken (the id itself); for
    // Hugging Face the index of the first merge rule that makes it. None for single
    // bytes under Hugging Face and for special tokens.
    std::optional<std::uint32_t> Rank(TokenId id) const;
    size_t VocabularySize() const { return m_vocabulary_size; }
    TokenId MaxId() const { return static_cast<TokenId>(m_kind.size() - 1); }
    const std::vector<std::pair<std::string, TokenId>>& SpecialTokens() const { return m_specials; }
    // The id of the whole byte string as one ordinary token, if it is one.
    std::optional<TokenId> Find(std::string_view bytes) const;

private:
    friend struct TokenizerBuilder;
    enum class Kind : std::uint8_t { Absent, Ordinary, Special };
    enum class Rule : std::uint8_t { Rank, Pairs };
    Tokenizer() = default;

    // Checks that all 256 bytes are tokens, fills the byte table and the size.
    void Finish(const std::string& label);  // checks bytes 0..255, builds tables
    void EncodeSegment(std::string_view text, size_t base, std::vector<TokenId>& ids,
                       std::vector<std::uint32_t>* offsets) const;
    void SplitAndEncode(std::string_view text, size_t base, size_t level, std::vector<TokenId>& ids,
                        std::vector<std::uint32_t>* offsets) const;
    void EncodePiece(std::string_view piece, std::vector<TokenId>& ids) const;
    void EncodeSpecialsImpl(std::string_view text, const std::vector<std::string>& allowed, std::vector<TokenId>& ids,
                            std::vector<std::uint32_t>* offsets) const;

    std::string m_name, m_source;
    TokenizerFormat m_format = TokenizerFormat::TiktokenJson;
    Rule m_rule = Rule::Rank;
    std::vector<SplitPattern> m_patterns;  // applied in order, each to the previous one's pieces
    std::vector<std::string> m_bytes;      // by id
    std::vector<Kind> m_kind;              // by id
    std::vector<std::uint32_t> m_rank;     // by id (Hugging Face); tiktoken's rank is the id
    bpe::BytesToId m_ids;                  // ordinary token bytes -> id
    bpe::PairToMerge m_merges;             // Hugging Face only
    TokenId m_byte_id[256] = {};
    std::vector<std::pair<std::string, TokenId>> m_specials;
    size_t m_vocabulary_size = 0;
    bool m_ignore_merges = false;    // Hugging Face: a piece that is a token is kept whole
    bool m_add_prefix_space = false; // Hugging Face ByteLevel: " " before a text not starting with one
};

}  // namespace gpm
