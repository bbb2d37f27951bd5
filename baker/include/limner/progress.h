// A small progress bar on stderr, drawn only when stderr is a terminal (quiet in pipes, logs
// and tests). Thread-safe: workers call advance() from tbb tasks.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace limner {

// One line of the bar: "label [####......]  42.0%  1:05 left" (the time left at the rate so far,
// from 2% done; "" before), 30 characters of bar.
std::string progress_line(const std::string& label, double fraction, double elapsed_seconds);

class Progress {
 public:
  // enabled = false keeps it quiet even on a terminal.
  Progress(std::string label, int64_t total, bool enabled = true);
  ~Progress();  // finishes the line if anything was drawn
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(int64_t n);  // adds n units of work done
  void set_label(std::string label);
  void finish();  // draws 100% and ends the line
  bool active() const { return active_; }

 private:
  void draw(int64_t done);
  std::string label_;
  int64_t total_;
  bool active_;
  bool finished_ = false;
  std::atomic<int64_t> done_{0};
  std::atomic<int> last_permille_{-1};
  std::mutex draw_mutex_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace limner
