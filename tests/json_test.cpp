#include "util/json.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace vdbake::json {

TEST(JsonWriter, NestsObjectsAndArrays) {
  Writer w;
  w.beginObject().key("a").value(1.5).key("b").beginArray().value(int64_t{-2}).value(true).null().end();
  w.key("c").value("x\"y\\z\n").end();
  EXPECT_EQ(w.str(), R"({"a":1.5,"b":[-2,true,null],"c":"x\"y\\z\n"})");
}

TEST(JsonWriter, NumbersRoundTripAndNonFiniteIsNull) {
  Writer w;
  w.beginArray().value(0.1).value(std::nan("")).value(uint64_t{18446744073709551615u}).end();
  EXPECT_EQ(w.str(), "[0.10000000000000001,null,18446744073709551615]");
}

TEST(JsonWriter, ControlCharactersAreEscaped) { EXPECT_EQ(quote(std::string("\x01", 1)), "\"\\u0001\""); }

TEST(JsonWriter, MisuseThrows) {
  Writer a;
  a.beginObject();
  EXPECT_THROW(a.value(1.0), std::logic_error);  // a value without a key
  Writer b;
  b.beginArray();
  EXPECT_THROW(b.str(), std::logic_error);  // not closed
  EXPECT_THROW(b.key("k"), std::logic_error);
}

}  // namespace vdbake::json
