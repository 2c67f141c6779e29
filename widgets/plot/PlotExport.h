// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// PNG / SVG export of any widget (a plot of ours or a Qt Charts view): PNG
// at the widget's device pixel ratio, SVG through QSvgGenerator. Errors name
// the file and the reason.
#include <QString>

class QWidget;

namespace rimu::widgets {

bool renderWidgetTo(QWidget* w, const QString& path, const QString& title, QString* error);

}  // namespace rimu::widgets
