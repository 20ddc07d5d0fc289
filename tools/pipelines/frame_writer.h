// The output half of the `gtforge render` frame loop, on its own thread: while the caller renders
// frame i+1, frame i's files are encoded and written. The queue is bounded (memory stays flat in
// the number of frames), frames are written in the order given, and each frame's files are all
// written (each atomically) before its `done` step runs, so a frame's completion record written
// there proves its files are complete: a kill at any moment leaves whole files and records only
// for whole frames (--resume redoes the rest, with the same bytes).
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "tools/pipelines/frame_files.h"

namespace gtforge {

class FrameWriter {
 public:
  struct Frame {
    std::vector<FrameFile> files;
    std::function<void()> done;  // after every file is written (the frame's record)
  };
  // `threads`: encoders per frame; `queued`: frames that may wait beside the one being written.
  FrameWriter(int threads, int queued);
  // Stops after the frame being written; frames still queued are dropped unwritten.
  ~FrameWriter();
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  // Queues a frame, waiting while the queue is full; rethrows the first error of an earlier frame.
  void Push(Frame frame);
  // Waits until every queued frame is written; rethrows the first error.
  void Finish();

 private:
  void Loop();
  void RethrowError();

  const int threads_;
  const size_t queued_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Frame> queue_;
  bool busy_ = false, stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace gtforge
