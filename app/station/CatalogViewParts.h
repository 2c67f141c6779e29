// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What the CatalogView's files share (not a public header): the cell and
// table helpers, the display units of a term, the outlier colours, and
// CatalogView::query (a job on the catalog thread, its answer here).
#include <QColor>
#include <QString>
#include <QStringList>
#include <functional>
#include <string>
#include <utility>

#include "allan/NoiseParams.h"
#include "station/CatalogService.h"
#include "station/CatalogView.h"

class QTableWidget;
class QTableWidgetItem;

namespace rimu::station {

namespace catalogui {

QString q(const std::string& s);
// Display value and unit of a term (core/allan/NoiseParams.h, the CLI's units).
double toDisp(const std::string& sensor, allan::Term t, double si);
QString unitOf(const std::string& sensor, allan::Term t);
QString num(double v);
QTableWidgetItem* cell(const QString& text, bool number = false);
QTableWidget* makeTable(const char* name);
void setHeaders(QTableWidget* t, const QStringList& h);
// The sensor-axis-term key of a term column: "gyr.x N".
QString termKey(const std::string& sensor, const std::string& axis, allan::Term t);

extern const QColor kOutlierBg, kOutlierFg;

}  // namespace catalogui

template <class T>
void CatalogView::query(std::function<Result<T>(catalog::Catalog&)> job,
                        std::function<void(const T&)> ok,
                        std::function<void(const Error&)> failed) {
  ++pending_;
  const int gen = generation_;
  service_->run<T>(std::move(job), this,
                   [this, gen, ok = std::move(ok), failed = std::move(failed)](Result<T> r) {
                     --pending_;
                     if (gen != generation_) return;  // an answer from the database before
                     if (!r) {
                       if (failed)
                         failed(r.error());
                       else
                         showError(catalogui::q(r.error().message));
                       return;
                     }
                     ok(*r);
                   });
}

}  // namespace rimu::station
