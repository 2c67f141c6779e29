// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// One colour per source across every view: boards by well separated hues
// (b1 red, b2 orange, b3 green, b4 blue, ...), the STIM300 near black, the
// AHRS brown; the axes of a source as darker (x), base (y), lighter (z).
#include <QColor>
#include <string>

namespace rimu::widgets {

QColor sourceColor(const std::string& source);
QColor channelColor(const std::string& source, const std::string& axis);

}  // namespace rimu::widgets
