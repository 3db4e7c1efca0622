#pragma once
// The sweep service: a sweep folder opened in the editor (File > Open sweep folder) as a table
// of its tasks. Reading it opens every task's status and result, which on a sweep of hundreds
// of tasks on a shared file system takes long: it is read off the UI thread.
#include <memory>
#include <string>
#include <vector>

#include "sweep/collect.hpp"
#include "ui/background_task.hpp"

namespace sinew::ui {

struct SweepView {
  bool open = false;
  std::string dir;
  std::string error;
  std::shared_ptr<const SweepTable> table;  // the last table read (kept while a reload runs)
  std::vector<int> order;  // rows as sorted
  int sort_column = 0;
  bool sort_descending = false;
  int selected = -1;       // row
  // starts reading the folder; poll() takes the table when it is read
  void load(const std::string& folder_dir);
  void poll();
  bool loading() const { return task_.busy(); }

 private:
  BackgroundTask<SweepTable> task_;
};

}  // namespace sinew::ui
