#include "ridgeline/render/FrameWriter.hpp"

#include <algorithm>

namespace ridgeline::render {

FrameWriter::FrameWriter(int threads, std::size_t queue_capacity)
    : capacity_(std::max<std::size_t>(queue_capacity, 1)) {
  for (int i = 0; i < threads; ++i) {
    workers_.emplace_back([this] { work(); });
  }
}

FrameWriter::~FrameWriter() {
  (void)finish();  // a write error was the caller's to ask for with finish(); nothing to report here
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  has_job_.notify_all();
  for (std::thread& t : workers_) {
    t.join();
  }
}

Status FrameWriter::submit(raster::Image image, std::string path) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (workers_.empty()) {  // no pipeline: write here and now
    if (first_error_) {
      first_error_ = raster::write_png(path, image, raster::PngSpeed::kFast);
      written_ += first_error_ ? 1 : 0;
    }
    return first_error_;
  }
  has_room_.wait(lock, [this] { return queue_.size() < capacity_ || !first_error_; });
  if (!first_error_) {
    return first_error_;
  }
  queue_.push_back(Job{std::move(image), std::move(path)});
  lock.unlock();
  has_job_.notify_one();
  return {};
}

Status FrameWriter::finish() {
  std::unique_lock<std::mutex> lock(mutex_);
  has_room_.wait(lock, [this] { return queue_.empty() && busy_ == 0; });
  return first_error_;
}

std::size_t FrameWriter::written() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return written_;
}

void FrameWriter::work() {
  for (;;) {
    std::unique_lock<std::mutex> lock(mutex_);
    has_job_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) {
      return;  // stopping and nothing left
    }
    Job job = std::move(queue_.front());
    queue_.pop_front();
    ++busy_;
    const bool write = static_cast<bool>(first_error_);  // after an error, drop the rest
    lock.unlock();
    has_room_.notify_all();
    const Status s = write ? raster::write_png(job.path, job.image, raster::PngSpeed::kFast) : Status{};
    lock.lock();
    --busy_;
    if (write && s) {
      ++written_;
    } else if (write && first_error_) {
      first_error_ = s;
    }
    lock.unlock();
    has_room_.notify_all();
  }
}

}  // namespace ridgeline::render
