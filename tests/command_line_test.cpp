#include "util/command_line.h"

#include <unistd.h>

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace vdbake {
namespace {

using Args = std::vector<std::string>;

std::string errorOf(std::string_view text) {
  try {
    parseCommandLine(text);
  } catch (const CommandLineError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(CommandLine, ParsesAnArrayOfStrings) {
  EXPECT_EQ(parseCommandLine(R"(["bake", "-", "--set", "fields.turb.frequency=2.5"])"),
            (Args{"bake", "-", "--set", "fields.turb.frequency=2.5"}));
  EXPECT_EQ(parseCommandLine(" \t[ ]\r"), Args{});
  EXPECT_EQ(parseCommandLine(R"([""])"), Args{""});  // an empty argument is an argument
}

TEST(CommandLine, DecodesEscapesAndKeepsUtf8) {
  EXPECT_EQ(parseCommandLine(R"(["a\"b\\c\/d\b\f\n\r\t"])"), Args{"a\"b\\c/d\b\f\n\r\t"});
  EXPECT_EQ(parseCommandLine(R"(["\u00e9\u20AC\ud83d\ude00"])"), Args{"\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80"});
  EXPECT_EQ(parseCommandLine("[\"\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80 dir\"]"), Args{"\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80 dir"});
}

TEST(CommandLine, RefusesWhatIsNotAnArrayOfStrings) {
  EXPECT_EQ(errorOf(""), "command line byte 1: expected [: a command line is a JSON array of strings, e.g. [\"bake\", \"marble.toml\"], found the end of the line");
  EXPECT_EQ(errorOf("bake marble.toml"), "command line byte 1: expected [: a command line is a JSON array of strings, e.g. [\"bake\", \"marble.toml\"], found `b`");
  EXPECT_EQ(errorOf(R"(["bake", 2])"), "command line byte 10: expected a string (every argument is a JSON string), found `2`");
  EXPECT_EQ(errorOf(R"(["bake",])"), "command line byte 9: expected a string (every argument is a JSON string), found `]`");
  EXPECT_EQ(errorOf(R"(["bake" "x"])"), "command line byte 9: expected , or ] after an argument, found `\"`");
  EXPECT_EQ(errorOf(R"(["bake")"), "command line byte 8: expected , or ] after an argument, found the end of the line");
  EXPECT_EQ(errorOf(R"(["bake"] ["x"])"), "command line byte 10: expected the end of the line after the closing ], found `[`");
  EXPECT_EQ(errorOf(R"(["bake)"), "command line byte 7: unterminated string, found the end of the line");
  EXPECT_EQ(errorOf(R"([["bake"]])"), "command line byte 2: expected a string (every argument is a JSON string), found `[`");
  EXPECT_EQ(errorOf(R"({"argv": []})"), "command line byte 1: expected [: a command line is a JSON array of strings, e.g. [\"bake\", \"marble.toml\"], found `{`");
  EXPECT_EQ(errorOf(R"(['bake'])"), "command line byte 2: expected a string (every argument is a JSON string), found `'`");
}

TEST(CommandLine, RefusesBadStrings) {
  EXPECT_EQ(errorOf("[\"a\tb\"]"), "command line byte 4: a control character in a string (JSON needs it escaped), found byte 0x09");
  EXPECT_EQ(errorOf(std::string("[\"a\0b\"]", 7)), "command line byte 4: a control character in a string (JSON needs it escaped), found byte 0x00");
  EXPECT_EQ(errorOf(R"(["\x"])"), "command line byte 4: an unknown escape (JSON knows \\\" \\\\ \\/ \\b \\f \\n \\r \\t \\uXXXX), found `x`");
  EXPECT_EQ(errorOf(R"(["\u00g0"])"), "command line byte 7: expected four hex digits after \\u, found `g`");
  EXPECT_EQ(errorOf(R"(["\u0000"])"), "command line byte 9: \\u0000: an argument cannot hold a NUL byte, found `\"`");
  EXPECT_EQ(errorOf(R"(["\ude00"])"), "command line byte 9: a low surrogate without a high one before it, found `\"`");
  EXPECT_EQ(errorOf(R"(["\ud83dx"])"), "command line byte 9: a high surrogate without \\u and a low one after it, found `x`");
  EXPECT_EQ(errorOf(R"(["\ud83d\u0041"])"), "command line byte 15: a high surrogate not followed by a low one, found `\"`");
}

TEST(CommandLine, RefusesMalformedUtf8) {
  for (const char* bad : {"\x80", "\xc0\xaf", "\xc1\xbf", "\xe0\x80\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "\xf5\x80\x80\x80",
                          "\xff", "\xc3", "\xe2\x82", "\xf0\x9f\x98"}) {
    const std::string text = std::string("[\"") + bad + "\"]";
    EXPECT_NE(errorOf(text).find("not UTF-8"), std::string::npos) << text;
  }
  EXPECT_EQ(errorOf("[\"\xc3\x28\"]"), "command line byte 4: not UTF-8, found `(`");
}

struct Pipe {
  int fds[2];
  Pipe() { EXPECT_EQ(::pipe(fds), 0); }
  ~Pipe() {
    ::close(fds[0]);
    if (fds[1] >= 0) ::close(fds[1]);
  }
  void write(const std::string& s) { EXPECT_EQ(::write(fds[1], s.data(), s.size()), static_cast<ssize_t>(s.size())); }
  void closeWriter() {
    ::close(fds[1]);
    fds[1] = -1;
  }
};

TEST(CommandLine, ReadLineLeavesTheRestOfTheStream) {
  Pipe p;
  p.write("[\"bake\", \"-\"]\nname = \"x\"\n");
  p.closeWriter();
  EXPECT_EQ(readLine(p.fds[0], 100), "[\"bake\", \"-\"]");
  char rest[64];
  EXPECT_EQ(::read(p.fds[0], rest, sizeof rest), 11);
  EXPECT_EQ(std::string(rest, 11), "name = \"x\"\n");
}

TEST(CommandLine, ReadLineAtEndOfStreamIsNothing) {
  Pipe p;
  p.closeWriter();
  EXPECT_EQ(readLine(p.fds[0], 100), std::nullopt);
}

TEST(CommandLine, ReadLineRefusesATruncatedOrOverlongLine) {
  Pipe truncated;
  truncated.write("[\"bake\"");
  truncated.closeWriter();
  try {
    readLine(truncated.fds[0], 100);
    ADD_FAILURE() << "accepted a line without its newline";
  } catch (const CommandLineError& e) {
    EXPECT_STREQ(e.what(), "the input ended after 7 bytes, before the command line's newline");
  }
  Pipe overlong;
  overlong.write(std::string(40, 'x') + "\n");
  try {
    readLine(overlong.fds[0], 32);
    ADD_FAILURE() << "accepted a line over the limit";
  } catch (const CommandLineError& e) {
    EXPECT_STREQ(e.what(), "the command line is longer than 32 bytes");
  }
  char next;  // it stopped at the limit: the 33rd byte is still in the pipe
  EXPECT_EQ(::read(overlong.fds[0], &next, 1), 1);
  EXPECT_EQ(next, 'x');
}

}  // namespace
}  // namespace vdbake
