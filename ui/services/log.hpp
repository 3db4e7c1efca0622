#pragma once
// The log service: the log panel's lines and the status bar's last message.
#include <deque>
#include <string>
#include <utility>

namespace sinew::ui {

// the log panel's lines and the status bar's last message
class Log {
 public:
  void add(const std::string& message, bool error = false);
  void clear() { lines_.clear(); }
  const std::deque<std::pair<std::string, bool>>& lines() const { return lines_; }  // message, is error
  const std::string& status() const { return status_; }
  bool status_is_error() const { return status_error_; }

 private:
  std::deque<std::pair<std::string, bool>> lines_;
  std::string status_;
  bool status_error_ = false;
};

}  // namespace sinew::ui
