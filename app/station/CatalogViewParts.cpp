// SPDX-License-Identifier: GPL-3.0-or-later
#include "station/CatalogViewParts.h"

#include <QHeaderView>
#include <QTableWidget>

#include "record/AllanJson.h"

namespace rimu::station::catalogui {

namespace {

bool kindOf(const std::string& sensor, allan::SensorKind* k) {
  return record::sensorKindOf(sensor, k);
}

}  // namespace

QString q(const std::string& s) { return QString::fromStdString(s); }

double toDisp(const std::string& sensor, allan::Term t, double si) {
  allan::SensorKind k;
  return kindOf(sensor, &k) ? allan::toDisplay(k, t, si) : si;
}
QString unitOf(const std::string& sensor, allan::Term t) {
  allan::SensorKind k;
  return kindOf(sensor, &k) ? QString::fromLatin1(allan::termUnit(k, t).display)
                            : QStringLiteral("SI");
}
QString num(double v) { return QString::number(v, 'g', 4); }

QTableWidgetItem* cell(const QString& text, bool number) {
  auto* it = new QTableWidgetItem(text);
  it->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled);
  if (number) it->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  return it;
}

QTableWidget* makeTable(const char* name) {
  auto* t = new QTableWidget;
  t->setObjectName(QString::fromLatin1(name));
  t->setSelectionBehavior(QAbstractItemView::SelectRows);
  t->setSelectionMode(QAbstractItemView::SingleSelection);
  t->setEditTriggers(QAbstractItemView::NoEditTriggers);
  t->verticalHeader()->setVisible(false);
  t->horizontalHeader()->setStretchLastSection(true);
  t->setAlternatingRowColors(true);
  return t;
}

void setHeaders(QTableWidget* t, const QStringList& h) {
  t->clear();
  t->setColumnCount(int(h.size()));
  t->setHorizontalHeaderLabels(h);
  t->setRowCount(0);
}

const QColor kOutlierBg(255, 205, 205), kOutlierFg(140, 0, 0);

QString termKey(const std::string& sensor, const std::string& axis, allan::Term t) {
  return q(sensor) + QLatin1Char('.') + q(axis) + QLatin1Char(' ') +
         QLatin1String(allan::termName(t));
}

}  // namespace rimu::station::catalogui
