#include "motors/motor_session.hpp"

#include <cmath>

namespace sinew {

struct MotorSession::Request {
  enum class Kind { kConnect, kDisconnect, kJog, kPlay, kStop };
  Kind kind;
  std::uint64_t seq = 0;
  std::string port;
  int baud = 0;
  bool dry_run = false;
  int motor = 0;
  double delta = 0;
  PlaybackPlan plan;
};

MotorSession::MotorSession(std::vector<MotorHardware> motors, MotorSessionOptions options)
    : motors_(std::move(motors)), options_(std::move(options)) {
  snapshot_.encoders.assign(motors_.size(), 0);
  thread_ = std::thread([this] { worker(); });
}

MotorSession::~MotorSession() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
    stop_seq_ = next_seq_;
    queue_.clear();
    stop_.store(true);
  }
  cv_.notify_all();
  thread_.join();  // the worker commands stop-all on its way out
}

void MotorSession::connect(const std::string& port, int baud, bool dry_run) {
  auto r = std::make_shared<Request>();
  r->kind = Request::Kind::kConnect;
  r->port = port;
  r->baud = baud;
  r->dry_run = dry_run;
  std::lock_guard<std::mutex> lock(mutex_);
  r->seq = next_seq_++;
  queue_.push_back(r);
  cv_.notify_all();
}

void MotorSession::disconnect() {
  auto r = std::make_shared<Request>();
  r->kind = Request::Kind::kDisconnect;
  std::lock_guard<std::mutex> lock(mutex_);
  r->seq = next_seq_++;
  queue_.push_back(r);
  cv_.notify_all();
}

void MotorSession::jog(int motor, double delta) {
  auto r = std::make_shared<Request>();
  r->kind = Request::Kind::kJog;
  r->motor = motor;
  r->delta = delta;
  std::lock_guard<std::mutex> lock(mutex_);
  r->seq = next_seq_++;
  queue_.push_back(r);
  cv_.notify_all();
}

void MotorSession::play(PlaybackPlan plan) {
  auto r = std::make_shared<Request>();
  r->kind = Request::Kind::kPlay;
  r->plan = std::move(plan);
  std::lock_guard<std::mutex> lock(mutex_);
  r->seq = next_seq_++;
  queue_.push_back(r);
  cv_.notify_all();
}

void MotorSession::request_stop() {
  std::lock_guard<std::mutex> lock(mutex_);
  // everything asked for so far is cancelled; the stop itself goes first
  stop_seq_ = next_seq_;
  std::erase_if(queue_, [](const auto& q) { return q->kind == Request::Kind::kJog || q->kind == Request::Kind::kPlay; });
  auto r = std::make_shared<Request>();
  r->kind = Request::Kind::kStop;
  r->seq = next_seq_++;
  queue_.push_front(r);
  stop_.store(true);
  cv_.notify_all();
}

MotorSnapshot MotorSession::snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return snapshot_;
}

bool MotorSession::wait_idle(std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return cv_.wait_for(lock, timeout, [this] { return queue_.empty() && !busy_; });
}

void MotorSession::publish(const std::function<void(MotorSnapshot&)>& edit) {
  std::lock_guard<std::mutex> lock(mutex_);
  edit(snapshot_);
  ++snapshot_.updates;
  cv_.notify_all();
}

void MotorSession::worker() {
  for (;;) {
    std::shared_ptr<Request> r;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      busy_ = false;
      cv_.notify_all();
      cv_.wait_for(lock, options_.idle_poll, [this] { return quit_ || !queue_.empty(); });
      if (quit_) break;
      if (!queue_.empty()) {
        r = queue_.front();
        queue_.pop_front();
        // a stop requested after this request was made cancels it
        if (r->kind != Request::Kind::kStop && r->seq < stop_seq_) r.reset();
        else if (r->kind != Request::Kind::kStop) stop_.store(false);
        busy_ = static_cast<bool>(r);
      }
    }
    if (r) {
      apply(*r);
      continue;
    }
    // idle: read the encoders (also a keep-alive for the controllers' serial timeout)
    if (client_ && !client_->options().dry_run) {
      std::vector<std::int32_t> enc(motors_.size(), 0);
      for (const ControllerSlots& c : controllers_of(motors_)) {
        auto e = client_->read_encoders(c.address);
        if (!e) {
          const std::string message = e.error().message;
          const bool lost = client_->line_lost();
          client_->stop_all({c.address});
          if (lost) {
            client_.reset();
            line_.reset();
          }
          publish([&](MotorSnapshot& s) {
            s.state = MotorSnapshot::State::kFailed;
            s.last_error = message;
          });
          break;
        }
        if (c.motor[0] >= 0) enc[c.motor[0]] = e->first;
        if (c.motor[1] >= 0) enc[c.motor[1]] = e->second;
      }
      if (client_) publish([&](MotorSnapshot& s) { s.encoders = enc; });
    }
  }
  // leaving: stop every motor
  if (client_) {
    std::vector<std::uint8_t> a;
    for (const auto& c : controllers_of(motors_)) a.push_back(c.address);
    client_->stop_all(a);
  }
}

void MotorSession::apply(const Request& r) {
  std::vector<std::uint8_t> addresses;
  for (const auto& c : controllers_of(motors_)) addresses.push_back(c.address);
  auto failed = [&](const std::string& message) {
    publish([&](MotorSnapshot& s) {
      s.state = client_ ? MotorSnapshot::State::kFailed : MotorSnapshot::State::kDisconnected;
      s.last_error = message;
    });
  };
  // a request refused before anything was sent: the state stays, the message is shown
  auto refused = [&](const std::string& message) {
    publish([&](MotorSnapshot& s) { s.last_error = message; });
  };
  switch (r.kind) {
    case Request::Kind::kStop: {
      if (client_) client_->stop_all(addresses);
      publish([&](MotorSnapshot& s) {
        if (s.state == MotorSnapshot::State::kJogging || s.state == MotorSnapshot::State::kPlaying)
          s.state = MotorSnapshot::State::kIdle;
      });
      return;
    }
    case Request::Kind::kDisconnect: {
      if (client_) client_->stop_all(addresses);
      client_.reset();
      line_.reset();
      publish([&](MotorSnapshot& s) {
        s.state = MotorSnapshot::State::kDisconnected;
        s.controllers.clear();
      });
      return;
    }
    case Request::Kind::kConnect: {
      if (client_) client_->stop_all(addresses);
      client_.reset();
      line_.reset();
      publish([&](MotorSnapshot& s) {
        s.state = MotorSnapshot::State::kConnecting;
        s.port = r.dry_run ? "dry run" : r.port;
        s.last_error.clear();
      });
      if (r.dry_run) {
        line_ = std::make_unique<DryRunLine>();
      } else {
        auto port = SerialPort::open(r.port, SerialOptions{r.baud});
        if (!port) return failed(port.error().message);
        line_ = std::move(*port);
      }
      RoboclawClientOptions co = options_.client;
      co.dry_run = r.dry_run;
      client_ = std::make_unique<RoboclawClient>(*line_, co);
      if (options_.packet_logger) client_->set_logger(options_.packet_logger);
      auto info = connect_controllers(*client_, addresses, options_.connect);
      if (!info) {
        client_->stop_all(addresses);
        client_.reset();
        line_.reset();
        return failed(info.error().message);
      }
      publish([&](MotorSnapshot& s) {
        s.state = MotorSnapshot::State::kIdle;
        s.controllers = *info;
        s.encoders.assign(motors_.size(), 0);
      });
      return;
    }
    case Request::Kind::kJog: {
      if (!client_) return failed("not connected: connect to the controllers before jogging a motor");
      if (r.motor < 0 || r.motor >= static_cast<int>(motors_.size())) return refused("jog: no motor " + std::to_string(r.motor));
      const MotorHardware& m = motors_[r.motor];
      std::int32_t now = 0;
      if (!client_->options().dry_run) {
        auto e = client_->read_encoders(m.address);
        if (!e) {
          client_->stop_all(addresses);
          return failed(e.error().message);
        }
        now = m.channel == 1 ? e->first : e->second;
      } else {
        now = snapshot().encoders[r.motor];
      }
      // the target is checked like a playback set-point: a jog cannot leave the motor's limits
      auto target = contraction_to_counts(m, counts_to_contraction(m, now) + r.delta, m.name);
      if (!target) return refused("jog refused: " + target.error().message);
      roboclaw::PositionCommand c;
      c.speed = static_cast<std::uint32_t>(0.25 * max_counts_per_second(m));
      c.acceleration = c.deceleration = static_cast<std::uint32_t>(0.25 * max_counts_per_second2(m));
      c.position = *target;
      if (Status ck = check_command(m, c); !ck) return refused("jog refused: " + ck.error().message);
      publish([&](MotorSnapshot& s) { s.state = MotorSnapshot::State::kJogging; });
      if (Status st = client_->drive_to_position(m.address, m.channel, c); !st) {
        client_->stop_all(addresses);
        return failed(st.error().message);
      }
      publish([&](MotorSnapshot& s) {
        s.state = MotorSnapshot::State::kIdle;
        if (client_->options().dry_run) s.encoders[r.motor] = c.position;
      });
      return;
    }
    case Request::Kind::kPlay: {
      if (!client_) return failed("not connected: connect to the controllers before playing");
      // the plan's motors must be this session's, in order
      for (size_t i = 0; i < motors_.size(); ++i)
        if (r.plan.motors.size() != motors_.size() || r.plan.motors[i].name != motors_[i].name ||
            r.plan.motors[i].address != motors_[i].address || r.plan.motors[i].channel != motors_[i].channel)
          return refused("play: the plan was made for other motors; make it from this session's motors()");
      publish([&](MotorSnapshot& s) {
        s.state = MotorSnapshot::State::kPlaying;
        s.step = 0;
        s.steps = r.plan.steps();
      });
      PlaybackReport rep = sinew::play(*client_, r.plan, stop_, options_.playback,
                                       [&](int step, const std::vector<std::int32_t>& enc) {
                                         publish([&](MotorSnapshot& s) {
                                           s.step = step;
                                           if (!client_->options().dry_run) s.encoders = enc;
                                         });
                                       });
      const bool lost = rep.reason == StopReason::kDeviceLost;
      if (lost) {
        client_.reset();
        line_.reset();
      }
      publish([&](MotorSnapshot& s) {
        const bool fault = rep.reason == StopReason::kNoReply || lost;
        s.state = lost ? MotorSnapshot::State::kDisconnected : fault ? MotorSnapshot::State::kFailed : MotorSnapshot::State::kIdle;
        if (fault) s.last_error = rep.message;
        if (client_ && client_->options().dry_run && rep.steps_sent > 0)
          for (size_t m = 0; m < motors_.size(); ++m) s.encoders[m] = r.plan.commands[rep.steps_sent - 1][m].position;
        s.last_playback = rep;
      });
      return;
    }
  }
}

}  // namespace sinew
