// A number typed into a field: scientific notation is read, a number outside the range is
// clamped saying so (or refused beyond an open bound), and what is being typed waits.
#include "ui/number_entry.hpp"

#include <gtest/gtest.h>

namespace sinew::ui {
namespace {

TEST(NumberEntry, ReadsScientificNotation) {
  const NumberRange any;
  NumberEntry e = parse_number("1e9", any);
  ASSERT_EQ(e.kind, NumberEntry::Kind::kValue);
  EXPECT_EQ(e.value, 1e9) << "not 19";
  EXPECT_FALSE(e.clamped);
  EXPECT_EQ(parse_number(" -2.5e-3 ", any).value, -2.5e-3);
  EXPECT_EQ(parse_number("30", any).value, 30.0);
  EXPECT_EQ(parse_number("1E3", any).value, 1000.0);
}

TEST(NumberEntry, ClampsToTheRangeAndSaysSo) {
  NumberRange r;
  r.lo = 0, r.hi = 1e6;
  NumberEntry e = parse_number("1e9", r, "kPa");
  ASSERT_EQ(e.kind, NumberEntry::Kind::kValue);
  EXPECT_EQ(e.value, 1e6);
  EXPECT_TRUE(e.clamped);
  EXPECT_EQ(e.note, "clamped to 1e+06 (the range is [0, 1e+06] kPa)");
  e = parse_number("-5", r, "kPa");
  EXPECT_EQ(e.value, 0.0);
  EXPECT_EQ(e.note, "clamped to 0 (the range is [0, 1e+06] kPa)");
  e = parse_number("12", r);
  EXPECT_FALSE(e.clamped);
  EXPECT_TRUE(e.note.empty());
  // an open bound is not reached: refused, saying why
  NumberRange open;
  open.lo = 0, open.lo_open = true;
  e = parse_number("0", open, "kPa");
  EXPECT_EQ(e.kind, NumberEntry::Kind::kRefused);
  EXPECT_NE(e.note.find("not above 0"), std::string::npos) << e.note;
  EXPECT_EQ(open.text("kPa"), "> 0 kPa");
  // too large for a double
  EXPECT_EQ(parse_number("1e999", open).kind, NumberEntry::Kind::kRefused);
  // whole numbers
  NumberRange whole;
  whole.lo = 0, whole.hi = 100000, whole.integer = true;
  e = parse_number("4e2", whole);
  EXPECT_EQ(e.value, 400.0);
  EXPECT_FALSE(e.clamped);
  e = parse_number("2.6", whole);
  EXPECT_EQ(e.value, 3.0);
  EXPECT_TRUE(e.clamped);
}

TEST(NumberEntry, WaitsWhileANumberIsBeingTyped) {
  for (const char* t : {"", "-", "1e", "2e-", "3E+", "."}) EXPECT_EQ(parse_number(t, {}).kind, NumberEntry::Kind::kIncomplete) << t;
  for (const char* t : {"abc", "1e9x", "inf", "nan", "0x10", "1..2"})
    EXPECT_EQ(parse_number(t, {}).kind, NumberEntry::Kind::kRefused) << t;
}

}  // namespace
}  // namespace sinew::ui
