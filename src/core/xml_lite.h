// A small pull tokenizer for the XML of 3MF and AMF files. It reads elements, attributes and
// text; skips comments and processing instructions; decodes the predefined and numeric entities;
// refuses DTDs (so no entity expansion, no external references) and checks that tags nest.
#pragma once
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace fab {

class XmlReader {
  public:
    enum class Token { Start, End, Text, Eof };

    // `text` must outlive the reader; `file` names it in errors.
    XmlReader(std::string_view text, std::string file);

    // Advances to the next token. `<a/>` gives Start then End. Whitespace-only text is skipped.
    Token next();
    std::string_view name() const { return name_; }            // element of the current Start/End
    const std::string* attribute(std::string_view key) const;  // of the current Start
    const std::string& text() const { return text_; }          // of the current Text
    int depth() const { return int(stack_.size()); }           // open elements after this token

    // Throws InputError(file, "line N: what") for the current position.
    [[noreturn]] void fail(const std::string& what) const;

  private:
    void skip_past(std::string_view end, const char* what);
    std::string_view read_name();
    void decode(std::string_view raw, std::string& out);
    void read_start_tag();

    std::string_view s_;
    std::string file_;
    size_t pos_ = 0;
    bool pending_end_ = false, seen_root_ = false;
    std::string_view name_;
    std::string text_;
    std::vector<std::pair<std::string_view, std::string>> attrs_;
    std::vector<std::string_view> stack_;
};

// Parses a whole attribute or text value as a finite number; false when it is not one.
bool parse_double(std::string_view s, double& out);
bool parse_int(std::string_view s, long long& out);

}  // namespace fab
