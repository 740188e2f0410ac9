#pragma once
// Short lists in messages: a warning or an error about many runs or parameters names the first
// few and counts the rest, so that one line stays readable whatever the size of a study.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace dempack {

/// The first `limit` items joined by `separator`, then "<separator>and N more" for the rest
/// ("" for no items).
inline std::string join_first(const std::vector<std::string>& items, std::string_view separator, std::size_t limit) {
  std::string text;
  for (std::size_t k = 0; k < items.size() && k < limit; ++k) {
    if (k) text += separator;
    text += items[k];
  }
  if (items.size() > limit) {
    if (limit) text += separator;
    text += "and " + std::to_string(items.size() - limit) + " more";
  }
  return text;
}

}  // namespace dempack
