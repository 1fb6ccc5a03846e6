#include "sim/render_ahead.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <utility>

#include "common/check.hpp"

namespace snaphover {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}
}  // namespace

int RenderAhead::lookahead_frames(int delay_steps, int steps_per_frame, int max_frames) {
  return std::min(delay_steps / steps_per_frame, max_frames);
}

void RenderAhead::check_invariant(int lookahead, int delay_steps, int steps_per_frame) {
  if (lookahead < 1) fail("RenderAhead: lookahead must be at least one frame, got ", lookahead);
  // The invariant the overlap rests on: the poses rendered ahead are decided already.
  if (static_cast<long>(lookahead) * steps_per_frame > delay_steps)
    fail("RenderAhead: rendering ", lookahead, " frames of ", steps_per_frame,
         " steps ahead needs a command delay of at least ", static_cast<long>(lookahead) * steps_per_frame,
         " steps, the servo delay is ", delay_steps);
}

RenderAhead::RenderAhead(int lookahead, int delay_steps, int steps_per_frame, double frame_rate,
                         std::size_t pixels, RenderFunction render)
    : lookahead_((check_invariant(lookahead, delay_steps, steps_per_frame), lookahead)),
      steps_per_frame_(steps_per_frame),
      frame_rate_(frame_rate),
      render_(std::move(render)),
      slots_(static_cast<std::size_t>(std::max(lookahead, 1)) + 1) {
  for (Slot& s : slots_) s.image.assign(pixels, 0);
  thread_ = std::thread([this] { work(); });
}

RenderAhead::~RenderAhead() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;  // queued jobs are dropped; the running one finishes
  }
  cv_.notify_all();
  thread_.join();
}

void RenderAhead::queue(int now, int last_frame, const Helicopter& heli, const Controls& fill,
                        const WindSchedule& winds) {
  const int last = std::min(now + lookahead_, last_frame);
  for (int m = std::max(next_frame_, now + 1); m <= last; ++m) submit(m, now, heli, fill, winds);
  next_frame_ = std::max(next_frame_, last + 1);
}

void RenderAhead::submit(int frame, int now, const Helicopter& heli, const Controls& fill,
                         const WindSchedule& winds) {
  Slot& s = slot(frame);
  s.frame = frame;
  s.done = false;
  s.rendered = false;
  s.error = nullptr;
  // The helicopter now, advanced with the last command over the frames up to `frame` on
  // their own winds: the commands given meanwhile reach the rotor only later.
  auto predictor = std::make_shared<Helicopter>(heli);
  std::vector<Eigen::Vector3d> steps;
  steps.reserve(static_cast<std::size_t>((frame - now) * steps_per_frame_));
  for (int f = now; f < frame; ++f) {
    const std::vector<Eigen::Vector3d>& w = winds.frame(f);
    steps.insert(steps.end(), w.begin(), w.end());
  }
  const double t = static_cast<double>(frame) / frame_rate_;
  auto job = [this, &s, predictor, steps = std::move(steps), fill, t] {
    std::exception_ptr error;
    try {
      const Clock::time_point p0 = Clock::now();
      for (const Eigen::Vector3d& w : steps) predictor->step(fill, w);
      const Clock::time_point r0 = Clock::now();
      s.predict_time = std::chrono::duration<double>(r0 - p0).count();
      s.predicted = predictor->state_vector();
      if (predictor->state_is_finite() && -predictor->state().position_ned[2] > 0.0) {
        render_(*predictor, t, s.image.data());
        s.rendered = true;
      }
      s.render_time = seconds_since(r0);
    } catch (...) {
      error = std::current_exception();
    }
    finish(s, error);
  };
  {
    std::lock_guard<std::mutex> lock(mutex_);
    jobs_.push_back(std::move(job));
  }
  cv_.notify_all();
}

bool RenderAhead::take(int frame, const ContinuousState& state, std::vector<std::uint8_t>& image, Cost& cost) {
  Slot& s = slot(frame);
  if (s.frame != frame) return false;
  const Clock::time_point w0 = Clock::now();
  wait(s);
  cost.wait = seconds_since(w0);
  cost.render = s.render_time;
  cost.predict = s.predict_time;
  const bool ok = s.rendered && s.predicted == state;
  if (ok) std::swap(image, s.image);
  s.frame = -1;
  return ok;
}

void RenderAhead::wait(Slot& s) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [&s] { return s.done; });
  if (s.error) {
    std::exception_ptr e = s.error;
    s.error = nullptr;
    s.frame = -1;
    std::rethrow_exception(e);
  }
}

void RenderAhead::finish(Slot& s, std::exception_ptr error) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    s.error = error;
    s.done = true;
  }
  cv_.notify_all();
}

void RenderAhead::work() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    cv_.wait(lock, [this] { return !jobs_.empty() || quit_; });
    if (quit_) return;
    std::function<void()> f = std::move(jobs_.front());
    jobs_.pop_front();
    lock.unlock();
    f();  // catches its own exceptions (finish())
    lock.lock();
  }
}

}  // namespace snaphover
