// The motors service (ui/services/motors.hpp): the motor session made for the design's wiring.
#include "ui/services/motors.hpp"

#include "motors/motor_session.hpp"

namespace sinew::ui {

Motors::Motors() = default;
Motors::~Motors() = default;

void Motors::stop() {
  if (session) session->request_stop();
}

}  // namespace sinew::ui
