#include "ui/services/sweep_view.hpp"

#include "sweep/sweep_folder.hpp"

namespace sinew::ui {

void SweepView::load(const std::string& folder_dir) {
  if (folder_dir != dir) selected = -1;
  dir = folder_dir;
  open = true;
  task_.start("reading the sweep folder", [folder_dir](const std::atomic<bool>&) -> Result<SweepTable> {
    auto folder = open_sweep_folder(folder_dir);
    if (!folder) return folder.error();
    return collect_sweep(*folder);
  });
}

void SweepView::poll() {
  auto done = task_.poll();
  if (!done) return;
  if (!*done) {
    error = done->error().message;
    table.reset();
    selected = -1;
    return;
  }
  error.clear();
  // the same folder read again keeps the row chosen, if it still exists
  if (!table || static_cast<size_t>(selected) >= done->value().rows.size()) selected = -1;
  table = std::make_shared<const SweepTable>(std::move(**done));
  order = sorted_sweep_rows(*table, sort_column, sort_descending);
}

}  // namespace sinew::ui
