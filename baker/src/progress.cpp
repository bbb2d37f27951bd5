#include "limner/progress.h"

#include <unistd.h>

#include <algorithm>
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

void Progress::draw(int64_t done) {
  constexpr int kWidth = 30;
  const double fraction = std::min(1.0, static_cast<double>(done) / static_cast<double>(total_));
  const int filled = static_cast<int>(fraction * kWidth);
  char bar[kWidth + 1];
  for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '.';
  bar[kWidth] = '\0';
  std::fprintf(stderr, "\r%s [%s] %5.1f%%", label_.c_str(), bar, fraction * 100.0);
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
