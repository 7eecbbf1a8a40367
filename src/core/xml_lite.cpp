#include "core/xml_lite.h"

#include <charconv>
#include <cmath>

#include "core/error.h"

namespace fab {

namespace {

constexpr size_t kMaxDepth = 256;

bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}
bool is_name_char(char c) {
    return !is_space(c) && c != '/' && c != '>' && c != '<' && c != '=' && c != '"' && c != '\'' &&
           c != '&' && c != '\0';
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
    return s;
}

void append_utf8(std::string& out, unsigned long cp) {
    if (cp < 0x80) {
        out += char(cp);
    } else if (cp < 0x800) {
        out += char(0xC0 | (cp >> 6));
        out += char(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
        out += char(0xE0 | (cp >> 12));
        out += char(0x80 | ((cp >> 6) & 0x3F));
        out += char(0x80 | (cp & 0x3F));
    } else {
        out += char(0xF0 | (cp >> 18));
        out += char(0x80 | ((cp >> 12) & 0x3F));
        out += char(0x80 | ((cp >> 6) & 0x3F));
        out += char(0x80 | (cp & 0x3F));
    }
}

}  // namespace

XmlReader::XmlReader(std::string_view text, std::string file) : s_(text), file_(std::move(file)) {
    if (s_.size() >= 3 && s_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;  // UTF-8 byte order mark
}

void XmlReader::fail(const std::string& what) const {
    size_t end = std::min(pos_, s_.size());
    long line = 1;
    for (size_t k = 0; k < end; ++k) line += s_[k] == '\n';
    throw InputError(file_, "line " + std::to_string(line) + ": " + what);
}

const std::string* XmlReader::attribute(std::string_view key) const {
    for (const auto& [k, v] : attrs_)
        if (k == key) return &v;
    return nullptr;
}

void XmlReader::skip_past(std::string_view end, const char* what) {
    size_t at = s_.find(end, pos_);
    if (at == s_.npos) fail(std::string("unterminated ") + what);
    pos_ = at + end.size();
}

std::string_view XmlReader::read_name() {
    size_t start = pos_;
    while (pos_ < s_.size() && is_name_char(s_[pos_])) ++pos_;
    if (pos_ == start) fail("expected a name");
    return s_.substr(start, pos_ - start);
}

void XmlReader::decode(std::string_view raw, std::string& out) {
    out.clear();
    for (size_t k = 0; k < raw.size(); ++k) {
        if (raw[k] != '&') {
            out += raw[k];
            continue;
        }
        size_t semi = raw.find(';', k);
        if (semi == raw.npos || semi - k > 12) fail("malformed entity reference");
        std::string_view ent = raw.substr(k + 1, semi - k - 1);
        k = semi;
        if (ent == "lt")
            out += '<';
        else if (ent == "gt")
            out += '>';
        else if (ent == "amp")
            out += '&';
        else if (ent == "quot")
            out += '"';
        else if (ent == "apos")
            out += '\'';
        else if (ent.size() >= 2 && ent[0] == '#') {
            bool hex = ent[1] == 'x';
            std::string_view digits = ent.substr(hex ? 2 : 1);
            unsigned long cp = 0;
            auto [p, ec] =
                std::from_chars(digits.data(), digits.data() + digits.size(), cp, hex ? 16 : 10);
            if (ec != std::errc() || p != digits.data() + digits.size() || digits.empty() ||
                cp == 0 || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
                fail("bad character reference '&" + std::string(ent) + ";'");
            append_utf8(out, cp);
        } else {
            fail("unknown entity '&" + std::string(ent) + ";'");
        }
    }
}

void XmlReader::read_start_tag() {
    ++pos_;  // '<'
    name_ = read_name();
    attrs_.clear();
    while (true) {
        while (pos_ < s_.size() && is_space(s_[pos_])) ++pos_;
        if (pos_ >= s_.size()) fail("unterminated tag <" + std::string(name_) + ">");
        if (s_[pos_] == '>') {
            ++pos_;
            break;
        }
        if (s_.compare(pos_, 2, "/>") == 0) {
            pos_ += 2;
            pending_end_ = true;
            break;
        }
        std::string_view key = read_name();
        while (pos_ < s_.size() && is_space(s_[pos_])) ++pos_;
        if (pos_ >= s_.size() || s_[pos_] != '=')
            fail("expected '=' after attribute " + std::string(key));
        ++pos_;
        while (pos_ < s_.size() && is_space(s_[pos_])) ++pos_;
        if (pos_ >= s_.size() || (s_[pos_] != '"' && s_[pos_] != '\''))
            fail("expected a quoted value");
        char quote = s_[pos_++];
        size_t end = s_.find(quote, pos_);
        if (end == s_.npos) fail("unterminated attribute value");
        std::string_view raw = s_.substr(pos_, end - pos_);
        if (raw.find('<') != raw.npos) fail("'<' in an attribute value");
        if (attribute(key)) fail("attribute " + std::string(key) + " given twice");
        attrs_.emplace_back(key, std::string());
        decode(raw, attrs_.back().second);
        pos_ = end + 1;
    }
    if (stack_.empty() && seen_root_) fail("more than one root element");
    if (stack_.size() >= kMaxDepth) fail("elements nested too deeply");
    seen_root_ = true;
    stack_.push_back(name_);
}

XmlReader::Token XmlReader::next() {
    if (pending_end_) {
        pending_end_ = false;
        name_ = stack_.back();
        stack_.pop_back();
        return Token::End;
    }
    while (pos_ < s_.size()) {
        if (s_[pos_] != '<') {
            size_t end = std::min(s_.find('<', pos_), s_.size());
            std::string_view raw = s_.substr(pos_, end - pos_);
            pos_ = end;
            if (trim(raw).empty()) continue;
            if (stack_.empty()) fail("text outside the root element");
            decode(raw, text_);
            return Token::Text;
        }
        if (s_.compare(pos_, 4, "<!--") == 0) {
            skip_past("-->", "comment");
        } else if (s_.compare(pos_, 2, "<?") == 0) {
            skip_past("?>", "processing instruction");
        } else if (s_.compare(pos_, 9, "<![CDATA[") == 0) {
            size_t start = pos_ + 9;
            skip_past("]]>", "CDATA section");
            if (stack_.empty()) fail("CDATA outside the root element");
            text_.assign(s_.substr(start, pos_ - 3 - start));
            return Token::Text;
        } else if (s_.compare(pos_, 2, "<!") == 0) {
            fail("DTDs and declarations are not allowed");
        } else if (s_.compare(pos_, 2, "</") == 0) {
            pos_ += 2;
            name_ = read_name();
            while (pos_ < s_.size() && is_space(s_[pos_])) ++pos_;
            if (pos_ >= s_.size() || s_[pos_] != '>') fail("malformed end tag");
            ++pos_;
            if (stack_.empty() || stack_.back() != name_)
                fail("end tag </" + std::string(name_) + "> does not match" +
                     (stack_.empty() ? std::string() : " <" + std::string(stack_.back()) + ">"));
            stack_.pop_back();
            return Token::End;
        } else {
            read_start_tag();
            return Token::Start;
        }
    }
    if (!stack_.empty()) fail("truncated XML: <" + std::string(stack_.back()) + "> is not closed");
    if (!seen_root_) fail("no XML element");
    return Token::Eof;
}

bool parse_double(std::string_view s, double& out) {
    s = trim(s);
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return !s.empty() && ec == std::errc() && p == s.data() + s.size() && std::isfinite(out);
}

bool parse_int(std::string_view s, long long& out) {
    s = trim(s);
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return !s.empty() && ec == std::errc() && p == s.data() + s.size();
}

}  // namespace fab
