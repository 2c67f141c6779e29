// SPDX-License-Identifier: GPL-3.0-or-later
// The Compare page: two batches per sensor and term.
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

#include "station/CatalogView.h"
#include "station/CatalogViewParts.h"

namespace rimu::station {

using namespace rimu::catalog;
using namespace rimu::station::catalogui;

QWidget* CatalogView::makeComparePage() {
  auto* comparePage = new QWidget;
  compareA_ = new QComboBox;
  compareA_->setObjectName("compareA");
  compareB_ = new QComboBox;
  compareB_->setObjectName("compareB");
  compare_ = makeTable("compareTable");
  auto* crow = new QHBoxLayout;
  crow->addWidget(new QLabel(tr("Batch A")));
  crow->addWidget(compareA_, 1);
  crow->addWidget(new QLabel(tr("Batch B")));
  crow->addWidget(compareB_, 1);
  auto* cl = new QVBoxLayout(comparePage);
  cl->addLayout(crow);
  cl->addWidget(compare_, 1);
  cl->addWidget(new QLabel(
      tr("Per sensor and term, axes and boards pooled; DIFFERS when the medians are more than two "
         "combined standard errors apart (a screening test).")));
  auto cmp = [this] { compareBatches(compareA_->currentText(), compareB_->currentText()); };
  connect(compareA_, &QComboBox::currentIndexChanged, this, cmp);
  connect(compareB_, &QComboBox::currentIndexChanged, this, cmp);
  return comparePage;
}

void CatalogView::setCompareBatches(const QStringList& names) {
  for (QComboBox* c : {compareA_, compareB_}) {
    const QSignalBlocker block(c);
    const QString was = c->currentText();
    c->clear();
    c->addItems(names);
    if (names.contains(was)) c->setCurrentText(was);
  }
  if (names.size() >= 2 && compareA_->currentText() == compareB_->currentText()) {
    const QSignalBlocker block(compareB_);
    compareB_->setCurrentIndex(1);
  }
  if (names.size() >= 2) compareBatches(compareA_->currentText(), compareB_->currentText());
}

void CatalogView::compareBatches(const QString& a, const QString& b) {
  if (a.isEmpty() || b.isEmpty() || a == b) {
    compare_->setRowCount(0);
    return;
  }
  const std::string A = a.toStdString(), B = b.toStdString();
  query<std::vector<TermComparison>>(
      [A, B](Catalog& c) { return c.compare(A, B); },
      [this, a, b](const std::vector<TermComparison>& rows) {
        if (compareA_->currentText() != a || compareB_->currentText() != b) return;
        setHeaders(compare_, {tr("Sensor"), tr("Term"), tr("Unit"), tr("n A"), tr("Median A"),
                              tr("Sigma A"), tr("n B"), tr("Median B"), tr("Sigma B"), tr("B/A"),
                              tr("Verdict")});
        compare_->setRowCount(int(rows.size()));
        for (int i = 0; i < int(rows.size()); ++i) {
          const TermComparison& t = rows[size_t(i)];
          auto d = [&](double si) { return num(toDisp(t.sensor, t.term, si)); };
          const QString verdict = t.n_a == 0 || t.n_b == 0 ? tr("only one batch")
                                  : t.differs              ? tr("DIFFERS")
                                                           : tr("same");
          const QList<QTableWidgetItem*> items{
              cell(q(t.sensor)),          cell(QLatin1String(allan::termName(t.term))),
              cell(unitOf(t.sensor, t.term)), cell(QString::number(t.n_a), true),
              cell(d(t.median_a), true),  cell(d(t.sigma_a), true),
              cell(QString::number(t.n_b), true), cell(d(t.median_b), true),
              cell(d(t.sigma_b), true),   cell(QString::number(t.ratio, 'f', 3), true),
              cell(verdict)};
          for (int c = 0; c < int(items.size()); ++c) {
            if (t.differs) {
              items[c]->setBackground(kOutlierBg);
              items[c]->setForeground(kOutlierFg);
            }
            compare_->setItem(i, c, items[c]);
          }
        }
        compare_->resizeColumnsToContents();
      });
}

}  // namespace rimu::station
