#pragma once
// Autosave of unsaved work (every 5 s while the design has unsaved changes, into
// the config directory's autosave/), and the offer to recover it after a crash.
#include <cstdint>
#include <functional>
#include <string>

#include "ui/document.hpp"
#include "ui/probe.hpp"
#include "ui/services.hpp"

namespace sinew::ui {

class Autosave {
 public:
  explicit Autosave(std::string dir) : dir_(std::move(dir)) {}
  const std::string& dir() const { return dir_; }
  bool exists() const;      // a design was left here (by a crash)
  void remove() const;      // the user kept or discarded their work
  // seconds until the next autosave is due (0: now); large when there is nothing to save
  double seconds_until_due(const Document& doc, double now) const;
  // writes the design (robot file, its mesh and where it came from) when one is due
  void tick(const Document& doc, double now, Log& log);
  std::string original_path() const;  // where the autosaved design was last saved, "" if never

 private:
  std::string dir_;
  double last_ = 0;
  std::uint64_t revision_ = 0;
};

// the recovery offer: a modal while `offered`; what the user chose
enum class RecoveryChoice { kUndecided, kRecover, kDiscard };
RecoveryChoice ShowRecoveryModal(const std::string& original_path, Probe& probe);

// the unsaved-changes question before a quit, a new design or opening another;
// kSave once `save` returned true (it may ask for a path first and return false)
enum class UnsavedChoice { kUndecided, kSave, kDiscard, kCancel };
UnsavedChoice ShowUnsavedModal(const std::string& design_name, const std::function<bool()>& save, Probe& probe);

}  // namespace sinew::ui
