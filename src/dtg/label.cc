#include "dtg/label.h"

#include <ostream>

namespace dtg {

Label::Label(std::string_view text) {
  if (!text.empty()) rep_ = new Rep(std::string(text));
}

Label::Label(std::string&& text) {
  if (!text.empty()) rep_ = new Rep(std::move(text));
}

const std::string& Label::Empty() noexcept {
  static const std::string empty;
  return empty;
}

std::ostream& operator<<(std::ostream& out, const Label& label) { return out << label.str(); }

Label LabelPool::operator()(std::string_view text) {
  const auto it = labels_.find(text);
  if (it != labels_.end()) return it->second;
  Label label(text);
  labels_.emplace(label.view(), label);
  return label;
}

}  // namespace dtg
