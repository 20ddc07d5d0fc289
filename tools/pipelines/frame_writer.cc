#include "tools/pipelines/frame_writer.h"

#include <algorithm>

namespace gtforge {

FrameWriter::FrameWriter(int threads, int queued)
    : threads_(std::max(1, threads)), queued_(static_cast<size_t>(std::max(1, queued))), thread_([this] { Loop(); }) {}

FrameWriter::~FrameWriter() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    queue_.clear();
  }
  changed_.notify_all();
  thread_.join();
}

void FrameWriter::RethrowError() {
  if (error_) std::rethrow_exception(error_);
}

void FrameWriter::Push(Frame frame) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return error_ || queue_.size() < queued_; });
  RethrowError();
  queue_.push_back(std::move(frame));
  changed_.notify_all();
}

void FrameWriter::Finish() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return error_ || (queue_.empty() && !busy_); });
  RethrowError();
}

void FrameWriter::Loop() {
  for (;;) {
    Frame frame;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      frame = std::move(queue_.front());
      queue_.pop_front();
      busy_ = true;
    }
    changed_.notify_all();  // room in the queue
    std::exception_ptr error;
    try {
      WriteFrameFiles(frame.files, threads_);
      if (frame.done) frame.done();
    } catch (...) {
      error = std::current_exception();
    }
    frame = Frame();  // release the frame's buffers before waiting for the next one
    {
      std::lock_guard<std::mutex> lock(mutex_);
      busy_ = false;
      if (error && !error_) error_ = error;
      if (error_) queue_.clear();
    }
    changed_.notify_all();
  }
}

}  // namespace gtforge
