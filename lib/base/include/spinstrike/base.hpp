// spinstrike/base.hpp — the few things every spinstrike target shares: the error
// result type, the world-frame constants of INTERFACES.md and unit conversions.
// Header-only, no dependencies, safe for the real-time runtime.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace spinstrike {

// An error for the user: one line naming the file, the key or row, and what was expected.
struct Error {
  std::string message;
};

// Result of an offline operation: a value or an Error. Only main() turns an Error into an
// exit code; library code never exits or aborts on bad input.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}          // NOLINT: implicit by design
  Result(Error error) : v_(std::move(error)) {}      // NOLINT: implicit by design
  bool ok() const { return std::holds_alternative<T>(v_); }
  explicit operator bool() const { return ok(); }
  const T& value() const& { return std::get<T>(v_); }
  T& value() & { return std::get<T>(v_); }
  T&& value() && { return std::get<T>(std::move(v_)); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }
  const Error& error() const { return std::get<Error>(v_); }

 private:
  std::variant<T, Error> v_;
};

// Result<void>: success or an Error.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error)) {}  // NOLINT: implicit by design
  static Status Ok() { return {}; }
  bool ok() const { return !error_.has_value(); }
  explicit operator bool() const { return ok(); }
  const Error& error() const { return *error_; }

 private:
  std::optional<Error> error_;
};

// Every violated constraint of a value, one "key: what" each; empty when the value is
// valid. The one shape of every Validate() in spinstrike: all problems, not the first.
using Violations = std::vector<std::string>;

// Appends `more` to *out, each prefixed ("refine." + "deadline_ms: ...").
inline void Append(Violations* out, const std::string& prefix, const Violations& more) {
  for (const std::string& m : more) out->push_back(prefix + m);
}

// One Error line naming `what` and every violation: "what: a: ...; b: ...".
inline Error ViolationError(const std::string& what, const Violations& violations) {
  std::string msg = what + ": ";
  for (size_t i = 0; i < violations.size(); ++i) msg += (i ? "; " : "") + violations[i];
  return Error{msg};
}

// Spin class of a served ball, as the dataset's `spin` column writes it. A ball flying
// toward -Y has topspin when w_x > 0 (w x v points down), backspin when w_x < 0.
enum class SpinClass { kTop, kBack, kNone };
inline const char* ToString(SpinClass spin) noexcept {
  switch (spin) {
    case SpinClass::kTop: return "top";
    case SpinClass::kBack: return "back";
    case SpinClass::kNone: return "none";
  }
  return "none";
}
// Parses "top", "back" or "none"; false otherwise.
inline bool SpinClassFromString(const std::string& text, SpinClass* spin) noexcept {
  if (text == "top") *spin = SpinClass::kTop;
  else if (text == "back") *spin = SpinClass::kBack;
  else if (text == "none") *spin = SpinClass::kNone;
  else return false;
  return true;
}

// One measured ball position: time t_ms on the frame clock and the position in the world
// (table) frame, cm. The one point type of logs, tracks, fits and predictions.
struct WorldPoint {
  double t_ms = 0;
  double x_cm = 0, y_cm = 0, z_cm = 0;
};

// World frame (INTERFACES.md, the paper's Fig. 3a): origin on the table surface at the
// midpoint of the robot-side end line; +X across the table, +Y toward the launcher, +Z up.
namespace table {
inline constexpr double kLengthCm = 274.0;
inline constexpr double kWidthCm = 152.5;
inline constexpr double kNetYCm = 137.0;
inline constexpr double kNetHeightCm = 15.25;
inline constexpr double kNetPostOverhangCm = 15.25;  // posts stand this far outside the side lines
inline constexpr double kDefaultHittingPlaneYCm = -42.0;
}  // namespace table

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
inline constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }
inline constexpr double CmToM(double cm) { return cm * 0.01; }
inline constexpr double MToCm(double m) { return m * 100.0; }
inline constexpr double MsToS(double ms) { return ms * 0.001; }
inline constexpr double SToMs(double s) { return s * 1000.0; }
inline constexpr double RevPerSToRadPerS(double rps) { return rps * 2.0 * kPi; }
inline constexpr double RadPerSToRevPerS(double rad_s) { return rad_s / (2.0 * kPi); }

}  // namespace spinstrike
