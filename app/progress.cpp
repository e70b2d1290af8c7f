#include "progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <utility>

namespace physim::app {
namespace {

/// Seconds between redraws of the live line (10 Hz).
constexpr double kLiveRedraw = 0.1;

std::string hms(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "?";
  const auto s = static_cast<long long>(seconds + 0.5);
  char text[32];
  std::snprintf(text, sizeof text, "%lld:%02lld:%02lld", s / 3600, (s / 60) % 60, s % 60);
  return text;
}

}  // namespace

ProgressMode progress_mode(bool quiet) {
  if (quiet) return ProgressMode::kOff;
  return isatty(STDERR_FILENO) == 1 ? ProgressMode::kLive : ProgressMode::kLines;
}

ProgressMeter::ProgressMeter(ProgressMode mode, double interval, std::string what, double start, double total,
                             std::string unit, std::string count_name)
    : mode_(mode),
      interval_(mode == ProgressMode::kLive ? kLiveRedraw : interval),
      what_(std::move(what)),
      unit_(std::move(unit)),
      count_name_(std::move(count_name)),
      start_(start),
      total_(total),
      began_(Clock::now()),
      next_(began_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(interval_))) {
  // A non-positive interval in a log would print on every update: keep a floor.
  if (!(interval_ > 0.0)) interval_ = 0.0;
}

ProgressMeter::~ProgressMeter() { finish(); }

void ProgressMeter::update(double done, std::int64_t count) {
  if (mode_ == ProgressMode::kOff) return;
  if (start_count_ < 0) start_count_ = count;
  const Clock::time_point now = Clock::now();
  if (now < next_) return;
  next_ = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(interval_));
  draw(done, count, std::chrono::duration<double>(now - began_).count());
}

void ProgressMeter::draw(double done, std::int64_t count, double elapsed) {
  const double fraction = total_ > 0.0 ? done / total_ : 0.0;
  const double rate = elapsed > 0.0 ? static_cast<double>(count - start_count_) / elapsed : 0.0;
  const double speed = elapsed > 0.0 ? (done - start_) / elapsed : 0.0;  // unit per wall second
  const double eta = speed > 0.0 ? (total_ - done) / speed : NAN;
  if (mode_ == ProgressMode::kLive) {
    std::fprintf(stderr, "\r\033[K%s %5.1f %%  %s %.4g / %.4g %s  %lld %s  %.3g %s/s  ETA %s", what_.c_str(),
                 100.0 * fraction, unit_ == "s" ? "t" : "done", done, total_, unit_.c_str(),
                 static_cast<long long>(count), count_name_.c_str(), rate, count_name_.c_str(), hms(eta).c_str());
    drawn_ = true;
  } else {
    std::fprintf(stderr, "physim: progress: %s %.1f%% %s=%.6g/%.6g %s %s=%lld rate=%.4g/s elapsed=%.3g s eta=%.3g s\n",
                 what_.c_str(), 100.0 * fraction, unit_ == "s" ? "t" : "done", done, total_, unit_.c_str(),
                 count_name_.c_str(), static_cast<long long>(count), rate, elapsed, std::isfinite(eta) ? eta : -1.0);
  }
  std::fflush(stderr);
}

void ProgressMeter::finish() {
  if (mode_ == ProgressMode::kLive && drawn_) {
    std::fputs("\r\033[K", stderr);
    std::fflush(stderr);
  }
  drawn_ = false;
}

}  // namespace physim::app
