// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Text for one-line error messages.
#include <string>
#include <vector>

namespace rimu {

// "a", "a or b", "a, b or c": the choices an option accepts.
inline std::string listWithOr(const std::vector<std::string>& items) {
  std::string s;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i > 0) s += i + 1 == items.size() ? " or " : ", ";
    s += items[i];
  }
  return s;
}

}  // namespace rimu
