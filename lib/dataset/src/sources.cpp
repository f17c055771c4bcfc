#include <cmath>
#include <sstream>

#include "spinstrike/dataset.hpp"

namespace spinstrike {
namespace {

// Checks strictly increasing times and frame numbers; the message names file:line.
class OrderCheck {
 public:
  Status Check(const std::string& where, long long frame, bool has_frame, double t_ms) {
    if (seen_) {
      if (!(t_ms > last_t_)) {
        std::ostringstream ss;
        ss.precision(10);
        ss << where << ": column 't_ms': " << t_ms << " is not after the previous row's " << last_t_
           << " (rows must be in time order, without duplicate times)";
        return Error{ss.str()};
      }
      if (has_frame && frame <= last_frame_)
        return Error{where + ": column 'frame': " + std::to_string(frame) + " is not after the previous row's " +
                     std::to_string(last_frame_) + " (duplicate or unsorted frames)"};
    }
    seen_ = true;
    last_t_ = t_ms;
    last_frame_ = frame;
    return Status::Ok();
  }

 private:
  bool seen_ = false;
  double last_t_ = 0;
  long long last_frame_ = 0;
};

Result<long long> FrameNumber(const CsvReader& r, int col, long long fallback) {
  if (col < 0) return fallback;
  auto f = r.FiniteNumber(col);
  if (!f) return f.error();
  if (*f != std::floor(*f) || std::abs(*f) > 9e15)
    return Error{r.file() + ":" + std::to_string(r.line()) + ": column 'frame': expected an integer"};
  return static_cast<long long>(*f);
}

class PositionsSource : public SampleSource {
 public:
  explicit PositionsSource(CsvReader reader) : r_(std::move(reader)) {
    frame_ = r_.Column("frame");
    t_ = r_.Column("t_ms");
    x_ = r_.Column("x_cm");
    y_ = r_.Column("y_cm");
    z_ = r_.Column("z_cm");
  }
  Result<bool> Next(LogSample* s) override {
    auto more = r_.Next();
    if (!more) return more.error();
    if (!*more) return false;
    const std::string where = r_.file() + ":" + std::to_string(r_.line());
    auto t = r_.FiniteNumber(t_);
    if (!t) return t.error();
    auto frame = FrameNumber(r_, frame_, stats_.frames);
    if (!frame) return frame.error();
    if (Status st = order_.Check(where, *frame, frame_ >= 0, *t); !st) return st.error();
    s->frame = *frame;
    s->t_ms = *t;
    double v[3];
    const int cols[3] = {x_, y_, z_};
    for (int k = 0; k < 3; ++k) {
      auto n = r_.Number(cols[k]);
      if (!n) return n.error();
      v[k] = *n;
    }
    s->valid = std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
    s->p_cm = {v[0], v[1], v[2]};
    ++stats_.frames;
    stats_.measured += s->valid;
    return true;
  }
  const SourceStats& stats() const override { return stats_; }
  std::string name() const override { return r_.file(); }

 private:
  CsvReader r_;
  int frame_, t_, x_, y_, z_;
  OrderCheck order_;
  SourceStats stats_;
};

class StereoSource : public SampleSource {
 public:
  StereoSource(std::string name, DetectionProvider provider, StereoTriangulator tri)
      : name_(std::move(name)), provider_(std::move(provider)), tri_(std::move(tri)) {}
  Result<bool> Next(LogSample* s) override {
    auto more = provider_(&d_);
    if (!more) return more.error();
    if (!*more) return false;
    if (!std::isfinite(d_.t_ms)) return Error{d_.where + ": column 't_ms': expected a finite time"};
    if (Status st = order_.Check(d_.where, d_.frame, true, d_.t_ms); !st) return st.error();
    const double w = tri_.image_width(), h = tri_.image_height();
    const char* names[4] = {"lu", "lv", "ru", "rv"};
    const double vals[4] = {d_.lu, d_.lv, d_.ru, d_.rv};
    for (int k = 0; k < 4; ++k) {
      const double lim = (k % 2 == 0) ? w : h;
      if (std::isfinite(vals[k]) && (vals[k] < -0.5 || vals[k] > lim - 0.5)) {
        std::ostringstream ss;
        ss << d_.where << ": column '" << names[k] << "': " << vals[k] << " px is outside the "
           << tri_.image_width() << "x" << tri_.image_height()
           << " image of the stereo calibration (wrong stereo.yml for this log?)";
        return Error{ss.str()};
      }
    }
    s->frame = d_.frame;
    s->t_ms = d_.t_ms;
    s->valid = false;
    ++stats_.frames;
    const bool has_l = std::isfinite(d_.lu) && std::isfinite(d_.lv);
    const bool has_r = std::isfinite(d_.ru) && std::isfinite(d_.rv);
    stats_.missing_left += !has_l;
    stats_.missing_right += !has_r;
    if (!has_l || !has_r) return true;
    const StereoPoint p = tri_.Triangulate(d_.lu, d_.lv, d_.ru, d_.rv);
    if (p.status == StereoStatus::kEpipolar) ++stats_.epipolar_rejected;
    if (p.status == StereoStatus::kBehindCamera) ++stats_.behind_camera;
    if (p.ok()) {
      s->valid = true;
      s->p_cm = p.world_cm;
      ++stats_.measured;
    }
    return true;
  }
  const SourceStats& stats() const override { return stats_; }
  std::string name() const override { return name_; }

 private:
  std::string name_;
  DetectionProvider provider_;
  StereoTriangulator tri_;
  DetectionFrame d_;
  OrderCheck order_;
  SourceStats stats_;
};

}  // namespace

Result<std::unique_ptr<SampleSource>> OpenPositionsLog(const std::string& path) {
  auto r = CsvReader::Open(path, {"t_ms", "x_cm", "y_cm", "z_cm"});
  if (!r) return r.error();
  return std::unique_ptr<SampleSource>(new PositionsSource(std::move(*r)));
}

namespace {

class MemorySource : public SampleSource {
 public:
  MemorySource(std::string name, std::vector<LogSample> samples) : name_(std::move(name)), samples_(std::move(samples)) {}
  Result<bool> Next(LogSample* out) override {
    if (next_ >= samples_.size()) return false;
    *out = samples_[next_++];
    out->frame = static_cast<long long>(next_);
    ++stats_.frames;
    stats_.measured += out->valid;
    return true;
  }
  const SourceStats& stats() const override { return stats_; }
  std::string name() const override { return name_; }

 private:
  std::string name_;
  std::vector<LogSample> samples_;
  size_t next_ = 0;
  SourceStats stats_;
};

}  // namespace

Result<std::unique_ptr<PositionsTee>> PositionsTee::Open(std::unique_ptr<SampleSource> in, const std::string& path) {
  auto w = CsvWriter::Open(path, {"frame", "t_ms", "x_cm", "y_cm", "z_cm"}, 12);
  if (!w) return w.error();
  return std::unique_ptr<PositionsTee>(new PositionsTee(std::move(in), std::move(*w)));
}

Result<bool> PositionsTee::Next(LogSample* s) {
  auto more = in_->Next(s);
  if (more && *more && s->valid) out_.Row({s->frame, s->t_ms, s->p_cm.x(), s->p_cm.y(), s->p_cm.z()});
  return more;
}

std::unique_ptr<SampleSource> SamplesFromMemory(std::string name, std::vector<LogSample> samples) {
  return std::make_unique<MemorySource>(std::move(name), std::move(samples));
}

namespace {

// What a camera at `hz` would have seen of a faster log: frame times t_first + k / hz; each
// frame keeps the measured sample nearest its time within half a frame, with that sample's
// own time and position (the noise of the log stays as it was; nothing is interpolated).
// Frames without a sample near them are left out (the extraction splits throws at gaps).
class ResampledSource : public SampleSource {
 public:
  ResampledSource(std::unique_ptr<SampleSource> in, double hz) : in_(std::move(in)), period_ms_(1000.0 / hz) {}
  Result<bool> Next(LogSample* out) override {
    while (true) {
      if (!have_next_) {
        auto more = NextMeasured(&next_);
        if (!more) return more.error();
        if (!*more) {
          if (!have_best_) return false;
          return Emit(out);
        }
        have_next_ = true;
        if (!started_) {
          t0_ms_ = next_.t_ms;
          started_ = true;
        }
      }
      const long long k = std::llround((next_.t_ms - t0_ms_) / period_ms_);
      if (have_best_ && k != best_frame_) return Emit(out);  // `next_` belongs to a later frame
      const double off = std::abs(next_.t_ms - (t0_ms_ + static_cast<double>(k) * period_ms_));
      if (!have_best_ || off < best_offset_ms_) {
        best_ = next_;
        best_frame_ = k;
        best_offset_ms_ = off;
        have_best_ = true;
      }
      have_next_ = false;
    }
  }
  const SourceStats& stats() const override { return stats_; }
  std::string name() const override { return in_->name(); }

 private:
  Result<bool> NextMeasured(LogSample* s) {
    while (true) {
      auto more = in_->Next(s);
      if (!more || !*more) return more;
      if (s->valid) return true;
    }
  }
  bool Emit(LogSample* out) {
    *out = best_;
    out->frame = best_frame_ + 1;
    have_best_ = false;
    ++stats_.frames;
    ++stats_.measured;
    return true;
  }
  std::unique_ptr<SampleSource> in_;
  double period_ms_;
  double t0_ms_ = 0, best_offset_ms_ = 0;
  bool started_ = false, have_next_ = false, have_best_ = false;
  long long best_frame_ = 0;
  LogSample next_, best_;
  SourceStats stats_;
};

}  // namespace

std::unique_ptr<SampleSource> ResampleToFrameRate(std::unique_ptr<SampleSource> source, double hz) {
  return std::make_unique<ResampledSource>(std::move(source), hz);
}

Result<std::unique_ptr<SampleSource>> TriangulateDetections(std::string name, DetectionProvider provider,
                                                            const StereoCalibration& calib,
                                                            const TriangulationOptions& options) {
  auto tri = MakeStereoTriangulator(calib, options);
  if (!tri) return tri.error();
  return std::unique_ptr<SampleSource>(new StereoSource(std::move(name), std::move(provider), std::move(*tri)));
}

Result<std::unique_ptr<SampleSource>> OpenDetectionsLog(const std::string& path, const StereoCalibration& calib,
                                                        const TriangulationOptions& options) {
  auto opened = CsvReader::Open(path, {"frame", "t_ms", "lu", "lv", "ru", "rv"});
  if (!opened) return opened.error();
  auto reader = std::make_shared<CsvReader>(std::move(*opened));
  const int cf = reader->Column("frame"), ct = reader->Column("t_ms");
  const int cols[4] = {reader->Column("lu"), reader->Column("lv"), reader->Column("ru"), reader->Column("rv")};
  DetectionProvider provider = [reader, cf, ct, cols](DetectionFrame* d) -> Result<bool> {
    auto more = reader->Next();
    if (!more) return more.error();
    if (!*more) return false;
    d->where = reader->file() + ":" + std::to_string(reader->line());
    auto t = reader->FiniteNumber(ct);
    if (!t) return t.error();
    auto frame = FrameNumber(*reader, cf, 0);
    if (!frame) return frame.error();
    d->t_ms = *t;
    d->frame = *frame;
    double* out[4] = {&d->lu, &d->lv, &d->ru, &d->rv};
    for (int k = 0; k < 4; ++k) {
      auto v = reader->Number(cols[k]);
      if (!v) return v.error();
      *out[k] = *v;
    }
    return true;
  };
  return TriangulateDetections(path, std::move(provider), calib, options);
}

}  // namespace spinstrike
