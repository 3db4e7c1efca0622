// The log service (ui/services/log.hpp): the log panel's lines and the status bar's last message.
#include "ui/services/log.hpp"

#include <cstdio>

namespace sinew::ui {

void Log::add(const std::string& message, bool error) {
  status_ = message;
  status_error_ = error;
  lines_.emplace_back(message, error);
  if (lines_.size() > 500) lines_.pop_front();
  if (error) std::fprintf(stderr, "sinew: %s\n", message.c_str());
}

}  // namespace sinew::ui
