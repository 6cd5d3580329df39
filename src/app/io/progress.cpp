#include "hydroarc/io/progress.hpp"

#include <unistd.h>

#include <cmath>

namespace hydroarc {

Progress::Progress(std::string label, long total, std::FILE* out, int tty)
    : Progress(std::move(label), total, out, tty, std::chrono::steady_clock::now()) {}

Progress::Progress(std::string label, long total, std::FILE* out, int tty,
                   std::chrono::steady_clock::time_point start)
    : label_(std::move(label)),
      total_(total > 0 ? total : 1),
      out_(out),
      tty_(tty < 0 ? (out != nullptr && ::isatty(::fileno(out)) == 1) : tty == 1),
      start_(start),
      last_line_(start) {}

Progress::~Progress() {
  finish();
}

std::string Progress::formatSeconds(double s) {
  if (!std::isfinite(s) || s < 0.0) return "?";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t % 3600) / 60);
  } else if (t >= 60) {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lds", t);
  }
  return buf;
}

void Progress::advance(long n) {
  std::lock_guard<std::mutex> lock(mu_);
  if (finished_) return;
  done_ += n;
  if (done_ > total_) done_ = total_;
  const auto now = std::chrono::steady_clock::now();
  if (tty_) {
    if (now - last_draw_ >= std::chrono::milliseconds(100) || done_ == total_) {
      last_draw_ = now;
      print(false);
    }
  } else {
    const int decile = static_cast<int>((10 * done_) / total_);
    if ((decile > last_decile_ || now - last_line_ >= log_interval_) && done_ < total_) {
      last_decile_ = decile;
      last_line_ = now;
      print(false);
    }
  }
}

void Progress::finish() {
  std::lock_guard<std::mutex> lock(mu_);
  if (finished_) return;
  print(true);
  finished_ = true;
}

void Progress::report() {
  std::lock_guard<std::mutex> lock(mu_);
  if (finished_) return;
  last_decile_ = static_cast<int>((10 * done_) / total_);
  print(false);
}

void Progress::cancel() {
  std::lock_guard<std::mutex> lock(mu_);
  if (finished_) return;
  if (tty_ && out_ != nullptr) std::fputc('\n', out_);
  finished_ = true;
}

void Progress::print(bool final_line) {
  if (out_ == nullptr) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double frac = static_cast<double>(done_) / static_cast<double>(total_);
  const double left = done_ > 0 ? elapsed * (1.0 - frac) / frac : -1.0;
  const int pct = static_cast<int>(std::lround(100.0 * frac));
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(frac * kWidth);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.append(static_cast<std::size_t>(kWidth - filled), '.');
    std::fprintf(out_, "\r%s [%s] %ld/%ld %3d%% %s %s\033[K%s", label_.c_str(), bar.c_str(), done_,
                 total_, pct, final_line ? "done in" : "left",
                 formatSeconds(final_line ? elapsed : left).c_str(), final_line ? "\n" : "");
  } else if (final_line) {
    std::fprintf(out_, "%s: %ld/%ld done in %s\n", label_.c_str(), done_, total_,
                 formatSeconds(elapsed).c_str());
  } else {
    std::fprintf(out_, "%s: %ld/%ld (%d%%), %s elapsed, about %s left\n", label_.c_str(), done_,
                 total_, pct, formatSeconds(elapsed).c_str(), formatSeconds(left).c_str());
  }
  std::fflush(out_);
}

}  // namespace hydroarc
