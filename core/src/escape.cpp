#include "cine/escape.h"

namespace cine {

std::string escaped(std::string_view text) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    const auto next = i + 1 < text.size() ? static_cast<unsigned char>(text[i + 1]) : 0;
    auto put_hex = [&](unsigned char b) { out += "\\x"; out += hex[b >> 4]; out += hex[b & 15]; };
    if ((c < 0x20 && c != '\n' && c != '\t') || c == 0x7f) {
      put_hex(c);
    } else if (c == 0xc2 && next >= 0x80 && next <= 0x9f) {  // U+0080..U+009F, the C1 controls
      put_hex(c);
      put_hex(next);
      ++i;
    } else {
      out += char(c);
    }
  }
  return out;
}

}  // namespace cine
