// Tracking files: the plain CSV and OptiTrack Motive's export, missing data, errors that
// name the line and column.
#include "calib/tracking.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace sinew {
namespace {

TEST(Tracking, PlainCsvGroupsRowsIntoFramesAndKeepsBlanksMissing) {
  const std::string text =
      "t,marker,x,y,z\n"
      "0,m1,0.01,0.02,0.03\n"
      "0,m2,0.11,0.12,0.13\n"
      "0.01,m1,0.015,0.02,0.03\n"
      "0.01,m2,,,\n";
  auto d = parse_tracking(text, "a.csv");
  ASSERT_TRUE(d) << d.error().message;
  EXPECT_EQ(d->format, "csv");
  ASSERT_EQ(d->frames(), 2);
  ASSERT_EQ(d->markers.size(), 2u);
  EXPECT_EQ(d->markers[1], "m2");
  EXPECT_DOUBLE_EQ(d->positions(1, 0), 0.015);
  EXPECT_TRUE(d->seen(0, 1));
  EXPECT_FALSE(d->seen(1, 1));  // blank: missing, not zero
  EXPECT_EQ(d->observations(), 3);
  // written and read back: the same data
  auto again = parse_tracking(tracking_to_csv(*d), "b.csv");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->observations(), 3);
  EXPECT_DOUBLE_EQ(again->positions(0, 5), 0.13);
}

TEST(Tracking, PlainCsvErrorsNameTheLineAndColumn) {
  auto bad = parse_tracking("t,marker,x,y,z\n0,m1,0,0,0\n0.1,m1,0.2,abc,0\n", "walk.csv");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("walk.csv: line 3, column 4"), std::string::npos) << bad.error().message;
  auto partial = parse_tracking("t,marker,x,y,z\n0,m1,0,,0\n", "walk.csv");
  ASSERT_FALSE(partial);
  EXPECT_NE(partial.error().message.find("line 2"), std::string::npos);
  auto header = parse_tracking("time,name,x,y,z\n", "walk.csv");
  ASSERT_FALSE(header);
  EXPECT_NE(header.error().message.find("t,marker,x,y,z"), std::string::npos);
  auto order = parse_tracking("t,marker,x,y,z\n0.1,m1,0,0,0\n0.1,m2,0,0,0\n", "walk.csv");
  ASSERT_TRUE(order);  // one frame
  EXPECT_EQ(order->frames(), 1);
  EXPECT_FALSE(parse_tracking("", "empty.csv"));
}

// the layout of Motive 2.x/3.x CSV exports: take settings, a blank line, Type / Name / ID
// rows, the Position/Rotation group row, then Frame, Time (Seconds), X, Y, Z
const char* kMotive =
    "Format Version,1.23,Take Name,walk_01,Capture Frame Rate,120.000000,Export Frame Rate,120.000000,Rotation Type,Quaternion,Length Units,Millimeters,Coordinate Space,Global\n"
    "\n"
    ",Type,Rigid Body,Rigid Body,Rigid Body,Marker,Marker,Marker,Marker,Marker,Marker\n"
    ",Name,Base,Base,Base,Puppy:m1,Puppy:m1,Puppy:m1,Puppy:m2,Puppy:m2,Puppy:m2\n"
    ",ID,1,1,1,2,2,2,3,3,3\n"
    ",Parent,,,,,,,,,\n"
    ",,Position,Position,Position,Position,Position,Position,Position,Position,Position\n"
    "Frame,Time (Seconds),X,Y,Z,X,Y,Z,X,Y,Z\n"
    "0,0.000000,1,2,3,10.0,20.0,30.0,40.0,50.0,60.0\n"
    "1,0.008333,1,2,3,11.0,20.0,30.0,,,\n"
    "2,0.016667,1,2,3,12.0,20.5,30.0,41.0,50.0,60.0\n";

TEST(Tracking, MotiveExportUnitsNamesAndOcclusions) {
  auto d = parse_tracking(kMotive, "take.csv");
  ASSERT_TRUE(d) << d.error().message;
  EXPECT_EQ(d->format, "motive");
  ASSERT_EQ(d->markers.size(), 2u);  // the rigid body's columns are not markers
  EXPECT_EQ(d->markers[0], "Puppy:m1");
  ASSERT_EQ(d->frames(), 3);
  EXPECT_NEAR(d->times[2], 0.016667, 1e-12);
  EXPECT_NEAR(d->positions(2, 0), 0.012, 1e-15);  // millimetres to metres
  EXPECT_NEAR(d->positions(2, 1), 0.0205, 1e-15);
  EXPECT_FALSE(d->seen(1, 1));                     // blank cells: occluded
  EXPECT_TRUE(d->seen(2, 1));
  EXPECT_EQ(d->observations(), 5);
}

// older exports: no row labels, the type row then the name row
TEST(Tracking, MotiveExportWithoutRowLabels) {
  const std::string text =
      "Format Version,1.23,Take Name,t1,Capture Frame Rate,120.000000\n"
      "\n"
      ",,Marker,Marker,Marker,Marker,Marker,Marker\n"
      ",,Hand:Thumb,Hand:Thumb,Hand:Thumb,Hand:Index,Hand:Index,Hand:Index\n"
      ",,1,1,1,2,2,2\n"
      ",,Position,Position,Position,Position,Position,Position\n"
      "Frame,Time (Seconds),X,Y,Z,X,Y,Z\n"
      "0,0.0,0.1,0.2,0.3,,,\n"
      "1,0.1,0.1,0.2,0.3,0.4,0.5,0.6\n";
  auto d = parse_tracking(text, "old.csv");
  ASSERT_TRUE(d) << d.error().message;
  ASSERT_EQ(d->markers.size(), 2u);
  EXPECT_EQ(d->markers[1], "Hand:Index");
  EXPECT_FALSE(d->seen(0, 1));
  EXPECT_DOUBLE_EQ(d->positions(1, 5), 0.6);  // no unit given: metres
}

TEST(Tracking, MotiveErrorsSayWhatToDo) {
  std::string bad = kMotive;
  bad.replace(bad.find("12.0"), 4, "1x.0");
  auto e = parse_tracking(bad, "take.csv");
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("line 11, column 6"), std::string::npos) << e.error().message;
  // exported without the header: no names
  auto headless = parse_tracking("Format Version,1.23\nFrame,Time (Seconds),X,Y,Z\n0,0,1,2,3\n", "take.csv");
  ASSERT_FALSE(headless);
  EXPECT_NE(headless.error().message.find("header"), std::string::npos) << headless.error().message;
  std::string units = kMotive;
  units.replace(units.find("Millimeters"), 11, "Furlongs");
  auto u = parse_tracking(units, "take.csv");
  ASSERT_FALSE(u);
  EXPECT_NE(u.error().message.find("Furlongs"), std::string::npos);
}

}  // namespace
}  // namespace sinew
