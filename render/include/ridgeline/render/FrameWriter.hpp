#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/raster/Image.hpp"

namespace ridgeline::render {

/**
 * Writes PNG frames (libpng with fast settings for rendered frames, atomic) on worker threads, so that encoding one
 * frame overlaps with rendering the next. submit() blocks while `queue_capacity` frames wait, which bounds the memory;
 * the first write error is kept and returned by submit() and finish(). With threads = 0, submit() writes the frame
 * itself (no pipeline), for comparison.
 */
class FrameWriter {
 public:
  explicit FrameWriter(int threads = 1, std::size_t queue_capacity = 4);
  ~FrameWriter();  //!< finishes the queued frames
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  //! Queues one image for `path`; returns the first error seen so far (then nothing is queued).
  Status submit(raster::Image image, std::string path);
  //! Waits until every queued frame is written; returns the first error.
  Status finish();
  std::size_t written() const;

 private:
  struct Job {
    raster::Image image;
    std::string path;
  };
  void work();

  mutable std::mutex mutex_;
  std::condition_variable has_job_;
  std::condition_variable has_room_;
  std::deque<Job> queue_;
  std::size_t capacity_;
  std::size_t busy_{0};
  std::size_t written_{0};
  bool stopping_{false};
  Status first_error_;
  std::vector<std::thread> workers_;
};

}  // namespace ridgeline::render
