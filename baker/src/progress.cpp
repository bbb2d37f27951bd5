#include "limner/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace limner {

Progress::Progress(std::string label, int64_t total, bool enabled)
    : label_(std::move(label)), total_(std::max<int64_t>(total, 1)), active_(enabled && isatty(STDERR_FILENO) == 1) {}

Progress::~Progress() {
  if (active_ && !finished_ && last_permille_.load() >= 0) std::fputc('\n', stderr);
}

void Progress::set_label(std::string label) {
  std::lock_guard lock(draw_mutex_);
  label_ = std::move(label);
}

void Progress::advance(int64_t n) {
  if (!active_) return;
  const int64_t done = done_.fetch_add(n) + n;
  const int permille = static_cast<int>(std::min<int64_t>(1000, done * 1000 / total_));
  // Redraw only when the visible value changes, and never block a worker on the terminal.
  if (permille / 5 <= last_permille_.load() / 5) return;
  std::unique_lock lock(draw_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  last_permille_.store(permille);
  draw(done);
}

std::string progress_line(const std::string& label, double fraction, double elapsed_seconds) {
  constexpr int kWidth = 30;
  fraction = std::clamp(fraction, 0.0, 1.0);
  const int filled = static_cast<int>(fraction * kWidth);
  std::string bar(size_t(kWidth), '.');
  std::fill_n(bar.begin(), filled, '#');
  char line[64];
  std::snprintf(line, sizeof line, " [%s] %5.1f%%", bar.c_str(), fraction * 100.0);
  std::string out = label + line;
  if (fraction >= 0.02 && fraction < 1.0) {
    const long left = std::lround(elapsed_seconds * (1.0 - fraction) / fraction);
    std::snprintf(line, sizeof line, "  %ld:%02ld left", left / 60, left % 60);
    out += line;
  } else {
    out += "           ";  // clears the time left of the previous draw
  }
  return out;
}

void Progress::draw(int64_t done) {
  const double fraction = std::min(1.0, static_cast<double>(done) / static_cast<double>(total_));
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "\r%s", progress_line(label_, fraction, elapsed).c_str());
  std::fflush(stderr);
}

void Progress::finish() {
  if (!active_ || finished_) return;
  std::lock_guard lock(draw_mutex_);
  draw(total_);
  std::fputc('\n', stderr);
  finished_ = true;
}

}  // namespace limner
