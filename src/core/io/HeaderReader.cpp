#include "core/io/HeaderReader.h"

#include <algorithm>

#include "core/io/FieldText.h"

namespace aura {

const std::string* HeaderFields::find(std::string_view key) const {
  const auto it = fields_.find(lowerCase(key));
  return it == fields_.end() ? nullptr : &it->second;
}

HeaderReader::HeaderReader(std::string file, std::span<const std::byte> bytes)
    : file_(std::move(file)), bytes_(bytes) {}

std::optional<std::string_view> HeaderReader::line() {
  if (pos_ >= bytes_.size()) return std::nullopt;
  std::size_t nl = pos_;
  while (nl < bytes_.size() && bytes_[nl] != std::byte{'\n'}) ++nl;
  const std::string_view raw(reinterpret_cast<const char*>(bytes_.data()) + pos_, nl - pos_);
  pos_ = std::min(nl + 1, bytes_.size());
  ++lineNo_;
  return trim(raw);
}

HeaderFields HeaderReader::fields(const HeaderSyntax& syntax) {
  HeaderFields out;
  while (const std::optional<std::string_view> text = line()) {
    if (text->empty()) {
      if (syntax.blankLineEnds) break;
      continue;
    }
    if (syntax.isComment && syntax.isComment(*text)) continue;
    const std::size_t sep = text->find(syntax.separator);
    if (sep == std::string_view::npos)
      throwFieldError(file_, "line " + std::to_string(lineNo_), std::string(syntax.form),
                      quote(text->substr(0, syntax.shownBytes)));
    std::string key = lowerCase(trim(text->substr(0, sep)));
    const bool last = !syntax.lastKey.empty() && key == syntax.lastKey;
    out.set(std::move(key), std::string(trim(text->substr(sep + syntax.separator.size()))));
    if (last) break;
  }
  return out;
}

}  // namespace aura
