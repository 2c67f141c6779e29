// SPDX-License-Identifier: GPL-3.0-or-later
#include "plot/Colors.h"

#include <algorithm>
#include <cstdlib>

namespace rimu::widgets {

QColor sourceColor(const std::string& source) {
  if (source == "stim") return QColor(20, 20, 20);
  if (source == "ahrs") return QColor(130, 90, 40);
  if (source == "fused") return QColor(90, 0, 130);  // not b1's red (atoi("used") is 0)
  static const int hues[] = {0, 30, 120, 210, 275, 320, 180, 60};
  const int b = source.size() > 1 ? std::max(0, std::atoi(source.c_str() + 1) - 1) : 0;
  return QColor::fromHsv(hues[b % 8], 230, b >= 8 ? 150 : 210);
}

QColor channelColor(const std::string& source, const std::string& axis) {
  const QColor base = sourceColor(source);
  if (axis == "x" || axis == "heading") return base.darker(135);
  if (axis == "z" || axis == "roll") return base.lighter(140);
  return base;
}

}  // namespace rimu::widgets
