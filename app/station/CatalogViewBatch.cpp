// SPDX-License-Identifier: GPL-3.0-or-later
// The Boards page: the selected batch's boards with their newest terms,
// outliers highlighted, and "Exclude from the fusion" for an outlier.
#include <QDoubleSpinBox>
#include <QFont>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <map>

#include "fusion/WeightTable.h"
#include "station/CatalogView.h"
#include "station/CatalogViewParts.h"

namespace rimu::station {

using namespace rimu::catalog;
using namespace rimu::station::catalogui;

QWidget* CatalogView::makeBoardsPage() {
  auto* boardsPage = new QWidget;
  sigma_ = new QDoubleSpinBox;
  sigma_->setObjectName("sigma");
  sigma_->setRange(0.5, 10);
  sigma_->setSingleStep(0.5);
  sigma_->setDecimals(1);
  sigma_->setValue(2);
  sigma_->setSuffix(tr(" σ"));
  sigma_->setToolTip(tr("A value further than k robust sigmas (1.4826·MAD) from the batch median "
                        "is an outlier"));
  batchSummary_ = new QLabel(tr("Choose a batch."));
  batchSummary_->setObjectName("batchSummary");
  boards_ = makeTable("boardsTable");
  auto* sigmaRow = new QHBoxLayout;
  sigmaRow->addWidget(new QLabel(tr("Outliers beyond")));
  sigmaRow->addWidget(sigma_);
  sigmaRow->addWidget(batchSummary_, 1);
  excludeButton_ = new QPushButton(tr("E&xclude from the fusion"));
  excludeButton_->setObjectName("excludeOutlier");
  excludeButton_->setToolTip(
      tr("The batch's newest weight table without the selected outlier board (weight 0, the "
         "others renormalised), opened in the Weights view"));
  excludeButton_->setEnabled(false);
  connect(excludeButton_, &QPushButton::clicked, this, &CatalogView::excludeSelectedBoard);
  auto* bl = new QVBoxLayout(boardsPage);
  bl->addLayout(sigmaRow);
  bl->addWidget(boards_, 1);
  auto* brow = new QHBoxLayout;
  brow->addWidget(
      new QLabel(tr("Each board's newest session; select a board for its history.")), 1);
  brow->addWidget(excludeButton_);
  bl->addLayout(brow);
  connect(sigma_, &QDoubleSpinBox::valueChanged, this, &CatalogView::loadBatch);
  return boardsPage;
}

void CatalogView::setSigma(double k) { sigma_->setValue(k); }

void CatalogView::loadBatch() {
  const QString name = selectedBatch();
  reportButton_->setEnabled(open_ && !name.isEmpty());
  if (name.isEmpty()) return;
  const double k = sigma_->value();
  const std::string n = name.toStdString();
  query<BatchView>([n, k](Catalog& c) { return c.batch(n, k); },
                   [this](const BatchView& v) {
                     if (q(v.batch.name) != selectedBatch()) return;  // a newer selection
                     // Columns: serial, face, sessions, then every term some board has.
                     QStringList h{tr("Serial"), tr("Face"), tr("Sessions")};
                     for (const auto& t : v.terms)
                       h << QStringLiteral("%1\n[%2]").arg(termKey(t.sensor, t.axis, t.term),
                                                           unitOf(t.sensor, t.term));
                     const QString keepBoard =
                         boards_->currentRow() >= 0 && boards_->item(boards_->currentRow(), 0)
                             ? boards_->item(boards_->currentRow(), 0)->text()
                             : QString();
                     const QSignalBlocker block(boards_);
                     setHeaders(boards_, h);
                     boards_->setRowCount(int(v.boards.size()));
                     std::map<std::string, int> row;
                     for (int i = 0; i < int(v.boards.size()); ++i) {
                       const BoardRow& b = v.boards[size_t(i)];
                       row[b.serial] = i;
                       boards_->setItem(i, 0, cell(q(b.serial)));
                       boards_->setItem(i, 1, cell(b.face.empty() ? QStringLiteral("–") : q(b.face)));
                       boards_->setItem(i, 2, cell(QString::number(b.sessions), true));
                       for (int c = 3; c < int(h.size()); ++c) boards_->setItem(i, c, cell(QString()));
                     }
                     for (int c = 0; c < int(v.terms.size()); ++c) {
                       const TermSpread& t = v.terms[size_t(c)];
                       if (auto* hi = boards_->horizontalHeaderItem(c + 3))
                         hi->setToolTip(tr("median %1, robust sigma %2 %3 (n = %4)")
                                            .arg(num(toDisp(t.sensor, t.term, t.median_si)),
                                                 num(toDisp(t.sensor, t.term, t.sigma_si)),
                                                 unitOf(t.sensor, t.term))
                                            .arg(t.values.size()));
                       for (const auto& x : t.values) {
                         auto it = row.find(x.serial);
                         if (it == row.end()) continue;
                         QTableWidgetItem* item =
                             cell(num(toDisp(t.sensor, t.term, x.value_si)), true);
                         item->setToolTip(tr("z = %1 robust sigmas from the batch median")
                                              .arg(x.z, 0, 'f', 2));
                         if (x.outlier) {
                           item->setBackground(kOutlierBg);
                           item->setForeground(kOutlierFg);
                           QFont f = item->font();
                           f.setBold(true);
                           item->setFont(f);
                           item->setData(kOutlierRole, true);
                           item->setToolTip(tr("OUTLIER: z = %1 (beyond %2 robust sigmas)")
                                                .arg(x.z, 0, 'f', 2)
                                                .arg(v.k_sigma, 0, 'g', 3));
                           QTableWidgetItem* serial = boards_->item(it->second, 0);
                           serial->setBackground(kOutlierBg);
                           serial->setForeground(kOutlierFg);
                           serial->setData(kOutlierRole, true);
                         }
                         boards_->setItem(it->second, c + 3, item);
                       }
                     }
                     boards_->resizeColumnsToContents();
                     batchSummary_->setText(
                         tr("%1 — boards: %2, sessions: %3, weight tables: %4; outliers: %5")
                             .arg(q(v.batch.name))
                             .arg(v.boards.size())
                             .arg(v.batch.sessions)
                             .arg(v.batch.weight_tables)
                             .arg(v.outliers()));
                     for (int i = 0; i < boards_->rowCount(); ++i)
                       if (boards_->item(i, 0)->text() == keepBoard) boards_->selectRow(i);
                   });
}

void CatalogView::selectBoard(const QString& serial) {
  for (int r = 0; r < boards_->rowCount(); ++r)
    if (boards_->item(r, 0) && boards_->item(r, 0)->text() == serial) {
      boards_->selectRow(r);
      return;
    }
}

void CatalogView::excludeSelectedBoard() {
  const auto sel = boards_->selectionModel()->selectedRows();
  if (sel.isEmpty() || !boards_->item(sel.first().row(), 0)) {
    showError(tr("Exclude: select a board first."));
    return;
  }
  const std::string serial = boards_->item(sel.first().row(), 0)->text().toStdString();
  const std::string batch = selectedBatch().toStdString();
  struct Offer {
    CatalogWeights weights;
    std::string slot;
  };
  query<Offer>(
      [serial, batch](Catalog& c) -> Result<Offer> {
        auto h = c.boardHistory(serial);
        if (!h) return h.error();
        if (h->sessions.empty()) return Error{serial + " has no session in the catalog"};
        const std::string slot = h->sessions.back().slot;
        auto w = c.latestWeights(batch);
        if (!w) return w.error();
        if (!*w)
          return Error{"batch " + batch + " has no weight table in the catalog: make one without " +
                       serial + " with rimu weights ALLAN.json --method inverse-variance "
                       "--exclude " + slot + ", or import one first"};
        auto t = fusion::excludeBoards((*w)->second, {slot});
        if (!t)
          return Error{"batch " + batch + "'s weight table version " +
                       std::to_string((*w)->first) + ": " + t.error().message};
        return Offer{CatalogWeights{batch, (*w)->first, std::move(*t)}, slot};
      },
      [this, serial](const Offer& o) {
        emit excludeOffered(o.weights,
                            tr("%1 (%2) excluded from batch %3's weight table version %4")
                                .arg(q(serial), q(o.slot), q(o.weights.batch))
                                .arg(o.weights.version));
      },
      [this](const Error& e) { showError(tr("Exclude: %1").arg(q(e.message))); });
}

}  // namespace rimu::station
