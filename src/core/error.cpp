#include "core/error.h"

#include <algorithm>

namespace fab {

std::string quote(std::string_view value, size_t max) {
    std::string out(1, '\'');
    out.append(value.substr(0, max));
    if (value.size() <= max) return out.append(1, '\'');
    return out.append("...' (").append(std::to_string(value.size())).append(" bytes)");
}

std::string one_line(std::string_view text, size_t max) {
    std::string out;
    out.reserve(std::min(text.size(), max + 16));
    auto put = [&](std::string_view part) {
        for (char c : part) {
            if (c == '\n')
                out += "\\n";
            else if (c == '\r')
                out += "\\r";
            else if (static_cast<unsigned char>(c) < 0x20)
                out += ' ';
            else
                out += c;
        }
    };
    if (text.size() <= max) {
        put(text);
    } else {  // the start says what is wrong, the end often names the place
        put(text.substr(0, max - max / 4));
        out += " [... " + std::to_string(text.size() - max) + " bytes ...] ";
        put(text.substr(text.size() - max / 4));
    }
    return out;
}

}  // namespace fab
