// Internal to the text-header volume readers (MetaImage, NRRD): reads the
// "key<separator>value" lines at the front of a file's bytes.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace aura {

// How a format writes its header.
struct HeaderSyntax {
  std::string_view separator;  // between key and value: "=" (MetaImage) or ": " (NRRD)
  std::string_view form;       // a field line as errors describe it: "\"Key = Value\""
  std::size_t shownBytes = std::string_view::npos;  // how much of a bad line an error quotes
  bool blankLineEnds = false;  // NRRD: a blank line ends the header; otherwise blank lines are skipped
  std::string_view lastKey{};  // lower case; the header ends after this key's line (MetaImage's ElementDataFile)
  bool (*isComment)(std::string_view line) = nullptr;  // lines that hold no field (trimmed, not blank)
};

// A header's fields by lower-case key (the formats' keys are ASCII and
// case-insensitive); a later line with the same key wins.
class HeaderFields {
 public:
  void set(std::string key, std::string value) { fields_[std::move(key)] = std::move(value); }
  const std::string* find(std::string_view key) const;  // key in any case; null when absent

 private:
  std::map<std::string, std::string, std::less<>> fields_;
};

// Reads the header one line at a time. A line ends at '\n' and is trimmed of
// white space (a '\r' before the '\n' with it). position() is the byte after
// the last line read: where attached data starts.
class HeaderReader {
 public:
  HeaderReader(std::string file, std::span<const std::byte> bytes);

  // The next line, trimmed; nullopt when no byte is left.
  std::optional<std::string_view> line();
  // The field lines up to the end of the header (syntax: the end of the bytes,
  // a blank line or lastKey) as key (trimmed, lower case) and value
  // (trimmed). A line without the separator throws the FileError "<file>:
  // line N: expected <form>, got <the line, quoted>".
  HeaderFields fields(const HeaderSyntax& syntax);

  std::size_t position() const { return pos_; }

 private:
  std::string file_;
  std::span<const std::byte> bytes_;
  std::size_t pos_ = 0;
  int lineNo_ = 0;  // of the last line read, from 1
};

}  // namespace aura
