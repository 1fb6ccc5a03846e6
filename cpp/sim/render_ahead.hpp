// Renders camera frames ahead of the loop on a persistent worker thread (the overlap).
//
// Why it is valid: a command reaches the rotor delay_steps dynamics steps after it is given
// (the servo delay line, Td = 40 ms), so at frame k the pose of the frames up to
// k + delay_steps / steps_per_frame is already decided by commands given before frame k. A
// copy of the helicopter, advanced with the last command (whatever is given meanwhile stays
// in the delay line) over the same winds (sim/wind_schedule.hpp), reaches that pose bit for
// bit. The invariant lookahead * steps_per_frame <= delay_steps is checked here, and every
// prediction is compared with the real state when its frame comes (a mismatch renders that
// frame serially), so the result is the serial order's, bit for bit.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "model/helicopter.hpp"
#include "sim/wind_schedule.hpp"

namespace snaphover {

class RenderAhead {
 public:
  // Renders the image of a helicopter at time t into out (rows x cols intensities).
  using RenderFunction = std::function<void(const Helicopter&, double t, std::uint8_t* out)>;

  // The frames that can be rendered ahead: delay_steps / steps_per_frame whole frames, at
  // most max_frames.
  static int lookahead_frames(int delay_steps, int steps_per_frame, int max_frames);
  // The invariant the overlap rests on (lookahead >= 1 frames whose poses the delay decides:
  // lookahead * steps_per_frame <= delay_steps); throws std::invalid_argument naming it.
  static void check_invariant(int lookahead, int delay_steps, int steps_per_frame);

  // lookahead >= 1 frames ahead; throws if lookahead * steps_per_frame > delay_steps.
  RenderAhead(int lookahead, int delay_steps, int steps_per_frame, double frame_rate, std::size_t pixels,
              RenderFunction render);
  ~RenderAhead();
  RenderAhead(const RenderAhead&) = delete;
  RenderAhead& operator=(const RenderAhead&) = delete;

  int lookahead() const { return lookahead_; }

  // At the start of frame `now` (heli its state, fill the last command): queues the frames
  // up to min(now + lookahead, last_frame) not queued yet (in steady state one).
  void queue(int now, int last_frame, const Helicopter& heli, const Controls& fill, const WindSchedule& winds);

  // Time spent on a frame taken (s).
  struct Cost {
    double wait = 0.0, render = 0.0, predict = 0.0;
  };
  // Frame `frame` rendered ahead from exactly `state`: swaps its image into `image` and
  // returns true. False (nothing swapped) if it was not queued, its predicted state differs
  // or could not be rendered (the caller renders it now). Rethrows a render error.
  bool take(int frame, const ContinuousState& state, std::vector<std::uint8_t>& image, Cost& cost);

 private:
  struct Slot {
    int frame = -1;  // the frame this slot holds or is rendering; -1: free
    bool done = false;
    bool rendered = false;      // false: the predicted pose could not be rendered
    ContinuousState predicted;  // the state the image was rendered from
    std::vector<std::uint8_t> image;
    double predict_time = 0.0, render_time = 0.0;
    std::exception_ptr error;
  };

  Slot& slot(int frame) { return slots_[static_cast<std::size_t>(frame) % slots_.size()]; }
  void submit(int frame, int now, const Helicopter& heli, const Controls& fill, const WindSchedule& winds);
  void wait(Slot& s);
  void finish(Slot& s, std::exception_ptr error);
  void work();

  int lookahead_, steps_per_frame_;
  double frame_rate_;
  RenderFunction render_;
  int next_frame_ = 0;  // first frame not yet queued
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> jobs_;
  bool quit_ = false;
  std::vector<Slot> slots_;
  std::thread thread_;  // last: started only after the members it uses are constructed
};

}  // namespace snaphover
