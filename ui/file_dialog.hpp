#pragma once
// A small ImGui file browser (open, save, choose a folder): a directory listing
// with filters, a path field that accepts typed or pasted paths, and the recent
// files. Returns the chosen path once.
#include <functional>
#include <string>
#include <vector>

namespace sinew::ui {

class Probe;

// what a chosen path is for: the editor routes the answer by it
enum class FilePurpose { kOpenRobot, kOpenResult, kSaveRobot, kImportMesh, kExportVtu, kExportCsv, kScreenshot, kSaveResult, kOpenSweep, kOpenTracking, kOpenControls };

class FileDialog {
 public:
  enum class Mode { kOpen, kSave, kFolder };
  // `purpose` says what the path is for (the caller routes the answer by it); an empty
  // start_dir opens the folder used last
  void open(Mode mode, FilePurpose purpose, std::string title, std::vector<std::string> extensions,
            std::string start_dir, std::string default_name = "");
  // draws the dialog if open; returns true on the frame the user confirmed (path() holds the choice)
  bool draw(Probe& probe, const std::vector<std::string>& recent);
  const std::string& path() const { return chosen_; }
  FilePurpose purpose() const { return purpose_; }
  bool is_open() const { return open_; }

 private:
  void list_directory();
  bool matches(const std::string& name) const;
  Mode mode_ = Mode::kOpen;
  bool open_ = false, just_opened_ = false;
  FilePurpose purpose_ = FilePurpose::kOpenRobot;
  std::string title_, dir_, name_, chosen_, error_;
  std::string last_dir_;  // the folder of the last confirmed path
  std::vector<std::string> extensions_;
  struct Entry {
    std::string name;
    bool is_dir;
  };
  std::vector<Entry> entries_;
};

}  // namespace sinew::ui
