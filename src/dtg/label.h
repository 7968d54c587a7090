// A name that many rows share: a start, a stand position, a gyro. One pointer to an immutable,
// reference-counted text instead of a std::string per row and field, so that a measurements file
// of 10^6 rows holds each distinct name once (three std::strings were 96 of a row's 272 bytes;
// docs/benchmarks.md, "Memory of solve"). Rows read from one file share their names through a
// LabelPool; a Label made from a string on its own holds its own copy.
//
// A Label reads as the const std::string it holds (implicit conversion, str(), comparisons,
// concatenation, hashing and streaming by its text), so code written for std::string names keeps
// working; copies are cheap (an atomic count), the text never changes.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <iosfwd>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>

namespace dtg {

class Label {
 public:
  Label() noexcept = default;  // ""
  explicit Label(std::string_view text);
  Label(const std::string& text) : Label(std::string_view(text)) {}
  Label(const char* text) : Label(std::string_view(text)) {}
  Label(std::string&& text);
  Label(const Label& other) noexcept : rep_(other.rep_) {
    if (rep_) rep_->refs.fetch_add(1, std::memory_order_relaxed);
  }
  Label(Label&& other) noexcept : rep_(std::exchange(other.rep_, nullptr)) {}
  Label& operator=(const Label& other) noexcept {
    Label(other).swap(*this);
    return *this;
  }
  Label& operator=(Label&& other) noexcept {
    Label(std::move(other)).swap(*this);
    return *this;
  }
  ~Label() { Release(); }

  const std::string& str() const noexcept { return rep_ ? rep_->text : Empty(); }
  operator const std::string&() const noexcept { return str(); }
  std::string_view view() const noexcept { return str(); }
  bool empty() const noexcept { return rep_ == nullptr; }
  std::size_t size() const noexcept { return str().size(); }
  const char* c_str() const noexcept { return str().c_str(); }
  // Both the same shared text (a pool's labels of one name): equal without comparing the text.
  bool SharesText(const Label& other) const noexcept { return rep_ == other.rep_; }
  // A new text (the old one stays with the labels that share it).
  Label& operator+=(std::string_view tail) { return *this = Label(str() + std::string(tail)); }
  Label& operator+=(const std::string& tail) { return *this = Label(str() + tail); }
  Label& operator+=(const char* tail) { return *this = Label(str() + tail); }
  void swap(Label& other) noexcept { std::swap(rep_, other.rep_); }

  friend bool operator==(const Label& a, const Label& b) noexcept {
    return a.rep_ == b.rep_ || a.str() == b.str();
  }
  friend bool operator<(const Label& a, const Label& b) noexcept { return a.str() < b.str(); }

 private:
  struct Rep {
    explicit Rep(std::string t) : text(std::move(t)) {}
    std::atomic<std::size_t> refs{1};
    const std::string text;
  };
  static const std::string& Empty() noexcept;
  void Release() noexcept {
    if (rep_ && rep_->refs.fetch_sub(1, std::memory_order_acq_rel) == 1) delete rep_;
  }
  Rep* rep_ = nullptr;
};

// The comparisons with text, either side (a Label reads as its string).
inline bool operator!=(const Label& a, const Label& b) noexcept { return !(a == b); }
inline bool operator>(const Label& a, const Label& b) noexcept { return b < a; }
inline bool operator<=(const Label& a, const Label& b) noexcept { return !(b < a); }
inline bool operator>=(const Label& a, const Label& b) noexcept { return !(a < b); }
inline bool operator==(const Label& a, const std::string& b) noexcept { return a.str() == b; }
inline bool operator==(const std::string& a, const Label& b) noexcept { return a == b.str(); }
inline bool operator==(const Label& a, const char* b) noexcept { return a.str() == b; }
inline bool operator==(const char* a, const Label& b) noexcept { return b.str() == a; }
inline bool operator!=(const Label& a, const std::string& b) noexcept { return !(a == b); }
inline bool operator!=(const std::string& a, const Label& b) noexcept { return !(a == b); }
inline bool operator!=(const Label& a, const char* b) noexcept { return !(a == b); }
inline bool operator!=(const char* a, const Label& b) noexcept { return !(a == b); }
inline bool operator<(const Label& a, const std::string& b) noexcept { return a.str() < b; }
inline bool operator<(const std::string& a, const Label& b) noexcept { return a < b.str(); }

inline std::string operator+(const Label& a, const Label& b) { return a.str() + b.str(); }
inline std::string operator+(const Label& a, const std::string& b) { return a.str() + b; }
inline std::string operator+(const std::string& a, const Label& b) { return a + b.str(); }
inline std::string operator+(const Label& a, const char* b) { return a.str() + b; }
inline std::string operator+(const char* a, const Label& b) { return a + b.str(); }
inline std::string operator+(const Label& a, char b) { return a.str() + b; }
inline std::string operator+(char a, const Label& b) { return a + b.str(); }

std::ostream& operator<<(std::ostream& out, const Label& label);

// fmt formats a Label as its text: to_string_view is what fmt 9 finds by argument-dependent
// lookup, format_as what fmt 10 and later use (neither needs fmt's headers here).
inline std::string_view to_string_view(const Label& label) noexcept { return label.view(); }
inline std::string_view format_as(const Label& label) noexcept { return label.view(); }

// Labels of one text share it: the reader of a large file makes each distinct name once.
class LabelPool {
 public:
  Label operator()(std::string_view text);
  Label operator()(const std::string& text) { return (*this)(std::string_view(text)); }
  Label operator()(const char* text) { return (*this)(std::string_view(text)); }
  Label operator()(const Label& label) { return (*this)(label.view()); }

 private:
  // Keyed by views of the labels' own (immutable) texts.
  std::unordered_map<std::string_view, Label> labels_;
};

}  // namespace dtg

template <>
struct std::hash<dtg::Label> {
  std::size_t operator()(const dtg::Label& label) const noexcept {
    return std::hash<std::string_view>()(label.view());
  }
};
