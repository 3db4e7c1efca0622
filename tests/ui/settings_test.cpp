// Settings (ui/settings.hpp): recent files survive a restart; a damaged or foreign
// settings.json is read leniently, so the editor starts with what is readable.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "ui/settings.hpp"

namespace sinew::ui {
namespace {

namespace fs = std::filesystem;

struct TempConfig {
  fs::path dir = fs::temp_directory_path() / ("sinew_settings_" + std::to_string(::getpid()));
  TempConfig() {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~TempConfig() { fs::remove_all(dir); }
  void write(const std::string& text) const { std::ofstream(dir / "settings.json") << text; }
};

TEST(Settings, RecentFilesSurviveARestart) {
  TempConfig c;
  {
    Settings s(c.dir.string());
    s.add_recent("/a/robot.json");
    s.add_recent("/b/robot.json");
    s.add_recent("/a/robot.json");
  }
  Settings again(c.dir.string());
  EXPECT_EQ(again.recent(), (std::vector<std::string>{"/a/robot.json", "/b/robot.json"}));
  EXPECT_EQ(again.last_project(), "/a/robot.json");
}

TEST(Settings, ADamagedFileIsReadLeniently) {
  TempConfig c;
  c.write(R"({"recent": ["/x.json"], "from_a_newer_sinew": 3})");  // an unknown key is skipped
  EXPECT_EQ(Settings(c.dir.string()).recent(), (std::vector<std::string>{"/x.json"}));
  c.write(R"({"recent": 7})");  // a field of the wrong type keeps its default
  EXPECT_TRUE(Settings(c.dir.string()).recent().empty());
  c.write("{\"recent\": [\"/x.json\"");  // cut short: nothing readable, no error
  EXPECT_TRUE(Settings(c.dir.string()).recent().empty());
}

}  // namespace
}  // namespace sinew::ui
