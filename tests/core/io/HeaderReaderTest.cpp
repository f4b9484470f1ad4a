// The key/value header reader that MetaImage and NRRD share.
#include "core/io/HeaderReader.h"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "aura/Error.h"

namespace aura {
namespace {

std::vector<std::byte> bytesOf(const std::string& text) {
  std::vector<std::byte> out(text.size());
  std::memcpy(out.data(), text.data(), text.size());
  return out;
}

const HeaderSyntax kEquals{.separator = "=", .form = "\"Key = Value\""};

std::string errorOf(const std::string& text, const HeaderSyntax& syntax) {
  const std::vector<std::byte> bytes = bytesOf(text);
  HeaderReader reader("h.txt", bytes);
  try {
    reader.fields(syntax);
  } catch (const FileError& e) {
    return e.what();
  }
  return "no error";
}

TEST(HeaderReader, keysAreCaseInsensitiveValuesTrimmedAndALaterLineWins) {
  const std::vector<std::byte> bytes = bytesOf("NDims = 3\r\n\n  DimSize\t=  4 5 6 \nndims=2\nEmpty =\n");
  HeaderReader reader("h.txt", bytes);
  const HeaderFields fields = reader.fields(kEquals);
  ASSERT_NE(fields.find("dimsize"), nullptr);
  EXPECT_EQ(*fields.find("DIMSIZE"), "4 5 6");
  EXPECT_EQ(*fields.find("NDims"), "2");
  EXPECT_EQ(*fields.find("empty"), "");
  EXPECT_EQ(fields.find("ElementType"), nullptr);
  EXPECT_EQ(reader.position(), bytes.size());
}

TEST(HeaderReader, theValueMayHoldTheSeparator) {
  const std::vector<std::byte> bytes = bytesOf("content: a: b\n");
  HeaderReader reader("h.txt", bytes);
  EXPECT_EQ(*reader.fields({.separator = ": ", .form = "f"}).find("content"), "a: b");
}

TEST(HeaderReader, aBlankLineEndsTheHeaderWhereTheSyntaxSaysSo) {
  const std::string text = "type: int16\n# a comment\nkey:=value\n\nbinary: data";
  const std::vector<std::byte> bytes = bytesOf(text);
  HeaderReader reader("h.txt", bytes);
  const HeaderSyntax syntax{.separator = ": ",
                            .form = "\"field: value\"",
                            .blankLineEnds = true,
                            .isComment = [](std::string_view line) {
                              return line.front() == '#' || line.find(":=") != std::string_view::npos;
                            }};
  const HeaderFields fields = reader.fields(syntax);
  EXPECT_EQ(*fields.find("type"), "int16");
  EXPECT_EQ(fields.find("binary"), nullptr);
  EXPECT_EQ(reader.position(), text.find("binary"));
}

TEST(HeaderReader, theLastKeyEndsTheHeaderAfterItsLine) {
  const std::string text = "NDims = 3\nElementDataFile = LOCAL\nnot a header line";
  const std::vector<std::byte> bytes = bytesOf(text);
  HeaderReader reader("h.txt", bytes);
  HeaderSyntax syntax = kEquals;
  syntax.lastKey = "elementdatafile";
  EXPECT_EQ(*reader.fields(syntax).find("ElementDataFile"), "LOCAL");
  EXPECT_EQ(reader.position(), text.find("not"));
}

TEST(HeaderReader, linesComeOneAtATimeBeforeTheFields) {
  const std::vector<std::byte> bytes = bytesOf("MAGIC01  \nkey = v");
  HeaderReader reader("h.txt", bytes);
  EXPECT_EQ(reader.line(), std::optional<std::string_view>("MAGIC01"));
  EXPECT_EQ(*reader.fields(kEquals).find("key"), "v");
  EXPECT_EQ(reader.line(), std::nullopt);
}

TEST(HeaderReader, aLineWithoutTheSeparatorNamesFileAndLine) {
  EXPECT_EQ(errorOf("NDims = 3\n\nDimSize 4 4 4\n", kEquals),
            "h.txt: line 3: expected \"Key = Value\", got \"DimSize 4 4 4\"");
  EXPECT_EQ(errorOf("a = 1\nbad\x01line\n", kEquals), "h.txt: line 2: expected \"Key = Value\", got \"bad\\x01line\"");
}

TEST(HeaderReader, theErrorQuotesAtMostShownBytesOfTheLine) {
  HeaderSyntax syntax{.separator = ": ", .form = "\"field: value\"", .shownBytes = 5};
  EXPECT_EQ(errorOf("type: int8\nno separator here\n", syntax),
            "h.txt: line 2: expected \"field: value\", got \"no se\"");
}

}  // namespace
}  // namespace aura
