// An optional number that takes no more room than the number: "absent" is a value the number
// never takes (NaN for a double or a vector of doubles, the lowest long for a count), where
// std::optional adds a flag that alignment pads to another 8 bytes. For the columns a row may
// lack (a measurements row's sigma, samples, duration...; a residual's diagnostics): a file of
// 10^6 rows holds 10^6 of each (docs/benchmarks.md, "Memory of solve").
//
// It reads as std::optional<T> (has_value, *, ->, value, value_or, reset, = std::nullopt, and
// converts both ways), with one difference: a NaN stored into it is absent. Every value it holds
// where it is used is finite (the readers refuse NaN), so "NaN" and "not given" never need to be
// told apart.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <optional>
#include <type_traits>
#include <utility>

namespace dtg {

// What "absent" is for each type a PackedOptional holds.
template <typename T>
struct PackedOptionalTraits;

template <>
struct PackedOptionalTraits<double> {
  static double Absent() noexcept { return std::numeric_limits<double>::quiet_NaN(); }
  static bool IsAbsent(double v) noexcept { return std::isnan(v); }
};

template <>
struct PackedOptionalTraits<long> {
  static long Absent() noexcept { return std::numeric_limits<long>::lowest(); }
  static bool IsAbsent(long v) noexcept { return v == std::numeric_limits<long>::lowest(); }
};

template <>
struct PackedOptionalTraits<Eigen::Vector2d> {
  static Eigen::Vector2d Absent() noexcept {
    return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  static bool IsAbsent(const Eigen::Vector2d& v) noexcept { return std::isnan(v(0)); }
};

template <typename T>
class PackedOptional {
  using Traits = PackedOptionalTraits<T>;

 public:
  using value_type = T;

  PackedOptional() noexcept : value_(Traits::Absent()) {}
  PackedOptional(std::nullopt_t) noexcept : PackedOptional() {}
  PackedOptional(const T& value) : value_(value) {}
  PackedOptional(const std::optional<T>& other) : value_(other ? *other : T(Traits::Absent())) {}
  // Anything T is made from implicitly (an int for a double, an Eigen expression for a vector).
  template <
      typename U,
      typename = std::enable_if_t<
          std::is_convertible_v<U&&, T> && !std::is_same_v<std::decay_t<U>, PackedOptional> &&
          !std::is_same_v<std::decay_t<U>, std::optional<T>> &&
          !std::is_same_v<std::decay_t<U>, std::nullopt_t> && !std::is_same_v<std::decay_t<U>, T>>>
  PackedOptional(U&& value) : value_(std::forward<U>(value)) {}

  PackedOptional& operator=(std::nullopt_t) noexcept {
    reset();
    return *this;
  }

  bool has_value() const noexcept { return !Traits::IsAbsent(value_); }
  explicit operator bool() const noexcept { return has_value(); }
  const T& operator*() const noexcept { return value_; }
  T& operator*() noexcept { return value_; }
  const T* operator->() const noexcept { return &value_; }
  T* operator->() noexcept { return &value_; }
  const T& value() const {
    if (!has_value()) throw std::bad_optional_access();
    return value_;
  }
  template <typename U>
  T value_or(U&& fallback) const {
    return has_value() ? value_ : static_cast<T>(std::forward<U>(fallback));
  }
  void reset() noexcept { value_ = Traits::Absent(); }
  template <typename... A>
  T& emplace(A&&... args) {
    value_ = T(std::forward<A>(args)...);
    return value_;
  }
  operator std::optional<T>() const {
    return has_value() ? std::optional<T>(value_) : std::optional<T>();
  }

  // As std::optional compares: absent equals absent, a value equals the same value.
  friend bool operator==(const PackedOptional& a, const PackedOptional& b) {
    if (a.has_value() != b.has_value()) return false;
    return !a.has_value() || bool(a.value_ == b.value_);
  }
  friend bool operator!=(const PackedOptional& a, const PackedOptional& b) { return !(a == b); }
  // With a std::optional either side (std::optional's own templates would take this one for a
  // value and compare it with the optional's).
  friend bool operator==(const PackedOptional& a, const std::optional<T>& b) {
    return a == PackedOptional(b);
  }
  friend bool operator==(const std::optional<T>& a, const PackedOptional& b) {
    return PackedOptional(a) == b;
  }
  friend bool operator!=(const PackedOptional& a, const std::optional<T>& b) { return !(a == b); }
  friend bool operator!=(const std::optional<T>& a, const PackedOptional& b) { return !(a == b); }
  friend bool operator==(const PackedOptional& a, std::nullopt_t) noexcept { return !a; }
  friend bool operator!=(const PackedOptional& a, std::nullopt_t) noexcept { return bool(a); }

 private:
  T value_;
};

}  // namespace dtg
