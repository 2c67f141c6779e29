// SPDX-License-Identifier: GPL-3.0-or-later
// The History page: the selected board's terms over its sessions, a table
// and a plot of one term per axis with its interval.
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <tuple>

#include "plot/ChartsCurvePlot.h"
#include "station/CatalogView.h"
#include "station/CatalogViewParts.h"

namespace rimu::station {

using namespace rimu::catalog;
using namespace rimu::station::catalogui;

namespace {

QString tempText(const std::optional<record::TempStats>& t) {
  if (!t) return QStringLiteral("–");
  return QStringLiteral("%1 … %2 °C")
      .arg(t->min_degC, 0, 'f', 2)
      .arg(t->max_degC, 0, 'f', 2);
}

// x, y, z as in the report's plots (app/report/Report.cpp).
const QColor kAxisColor[3] = {QColor(0x1f, 0x77, 0xb4), QColor(0x2c, 0xa0, 0x2c),
                              QColor(0xd6, 0x27, 0x28)};

}  // namespace

QWidget* CatalogView::makeHistoryPage() {
  auto* historyPage = new QWidget;
  boardTitle_ = new QLabel(tr("Select a board in the Boards page."));
  boardTitle_->setObjectName("boardTitle");
  term_ = new QComboBox;
  term_->setObjectName("historyTerm");
  term_->setToolTip(tr("The term plotted over the board's sessions"));
  auto* plot = new widgets::ChartsCurvePlot;
  plot_ = plot;
  plot_->setObjectName("historyPlot");
  plot_->setMinimumHeight(220);
  plot_->setMessage(tr("no board selected"));
  history_ = makeTable("historyTable");
  auto* hrow = new QHBoxLayout;
  hrow->addWidget(boardTitle_, 1);
  hrow->addWidget(new QLabel(tr("Term")));
  hrow->addWidget(term_);
  auto* hsplit = new QSplitter(Qt::Vertical);
  hsplit->addWidget(plot_);
  hsplit->addWidget(history_);
  hsplit->setStretchFactor(0, 2);
  hsplit->setStretchFactor(1, 3);
  auto* hl = new QVBoxLayout(historyPage);
  hl->addLayout(hrow);
  hl->addWidget(hsplit, 1);
  connect(term_, &QComboBox::currentIndexChanged, this, &CatalogView::showHistory);
  return historyPage;
}

void CatalogView::loadHistory() {
  const auto sel = boards_->selectionModel()->selectedRows();
  excludeButton_->setEnabled(!sel.isEmpty() && boards_->item(sel.first().row(), 0) &&
                             boards_->item(sel.first().row(), 0)->data(kOutlierRole).toBool());
  if (sel.isEmpty() || !boards_->item(sel.first().row(), 0)) return;
  const std::string serial = boards_->item(sel.first().row(), 0)->text().toStdString();
  query<BoardHistory>([serial](Catalog& c) { return c.boardHistory(serial); },
                      [this](const BoardHistory& h) {
                        shownHistory_ = h;
                        boardTitle_->setText(tr("Board %1 — batch %2, face %3, sessions: %4")
                                                 .arg(q(h.board.serial), q(h.board.batch),
                                                      h.board.face.empty() ? QStringLiteral("–")
                                                                           : q(h.board.face))
                                                 .arg(h.sessions.size()));
                        // Terms the board has in any session, for the plot's selector.
                        std::vector<std::pair<std::string, allan::Term>> terms;
                        for (const auto& s : h.sessions)
                          for (const auto& n : s.noise)
                            if (n.value.determined &&
                                std::find(terms.begin(), terms.end(),
                                          std::make_pair(n.sensor, n.term)) == terms.end())
                              terms.emplace_back(n.sensor, n.term);
                        const QString was = term_->currentData().toString();
                        {
                          const QSignalBlocker block(term_);
                          term_->clear();
                          for (const auto& [sensor, t] : terms)
                            term_->addItem(QStringLiteral("%1 %2 [%3]")
                                               .arg(q(sensor), QLatin1String(allan::termName(t)),
                                                    unitOf(sensor, t)),
                                           q(sensor) + QLatin1Char('|') +
                                               QLatin1String(allan::termName(t)));
                          const int i = term_->findData(was);
                          term_->setCurrentIndex(i >= 0 ? i : 0);
                        }
                        showHistory();
                      });
}

void CatalogView::showHistory() {
  if (!shownHistory_) return;
  const BoardHistory& h = *shownHistory_;
  // The table: one row per session, the determined terms as columns.
  std::vector<std::tuple<std::string, std::string, allan::Term>> cols;
  for (const auto& s : h.sessions)
    for (const auto& n : s.noise)
      if (n.value.determined &&
          std::find(cols.begin(), cols.end(), std::make_tuple(n.sensor, n.axis, n.term)) ==
              cols.end())
        cols.emplace_back(n.sensor, n.axis, n.term);
  std::stable_sort(cols.begin(), cols.end(), [](const auto& a, const auto& b) {
    if (std::get<0>(a) != std::get<0>(b)) return std::get<0>(a) > std::get<0>(b);  // gyr first
    if (std::get<2>(a) != std::get<2>(b)) return int(std::get<2>(a)) < int(std::get<2>(b));
    return std::get<1>(a) < std::get<1>(b);
  });
  QStringList head{tr("Session"), tr("Kind"), tr("Start (UTC)"), tr("Slot"), tr("Temperature")};
  for (const auto& [sensor, axis, t] : cols)
    head << QStringLiteral("%1\n[%2]").arg(termKey(sensor, axis, t), unitOf(sensor, t));
  setHeaders(history_, head);
  history_->setRowCount(int(h.sessions.size()));
  for (int i = 0; i < int(h.sessions.size()); ++i) {
    const BoardSession& s = h.sessions[size_t(i)];
    history_->setItem(i, 0, cell(QString::number(s.session.id), true));
    history_->setItem(i, 1, cell(q(s.session.kind)));
    history_->setItem(i, 2, cell(s.session.start_utc.empty() ? QStringLiteral("–")
                                                             : q(s.session.start_utc)));
    history_->setItem(i, 3, cell(q(s.slot)));
    history_->setItem(i, 4, cell(tempText(s.temp)));
    for (int c = 0; c < int(cols.size()); ++c) {
      QString text = QStringLiteral("–");
      for (const auto& n : s.noise)
        if (n.value.determined && std::make_tuple(n.sensor, n.axis, n.term) == cols[size_t(c)]) {
          text = num(toDisp(n.sensor, n.term, n.value.value_si));
          break;
        }
      history_->setItem(i, 5 + c, cell(text, true));
    }
  }
  history_->resizeColumnsToContents();

  // The plot: the chosen term of each axis over the sessions, with its interval.
  const QStringList key = term_->currentData().toString().split(QLatin1Char('|'));
  if (key.size() != 2 || h.sessions.empty()) {
    plot_->setCurves({});
    plot_->setMessage(tr("no determined term in this board's sessions"));
    return;
  }
  const std::string sensor = key[0].toStdString();
  allan::Term term = allan::Term::N;
  for (allan::Term t : allan::kAllTerms)
    if (key[1] == QLatin1String(allan::termName(t))) term = t;
  std::vector<widgets::CurvePlot::Curve> curves;
  const char* axes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    widgets::CurvePlot::Curve c;
    c.name = QStringLiteral("%1.%2").arg(q(sensor), QLatin1String(axes[a]));
    c.color = kAxisColor[a];
    for (int i = 0; i < int(h.sessions.size()); ++i)
      for (const auto& n : h.sessions[size_t(i)].noise)
        if (n.value.determined && n.sensor == sensor && n.axis == axes[a] && n.term == term) {
          c.x.push_back(double(h.sessions[size_t(i)].session.id));
          c.y.push_back(toDisp(sensor, term, n.value.value_si));
          c.lo.push_back(toDisp(sensor, term, n.value.lo_si));
          c.hi.push_back(toDisp(sensor, term, n.value.hi_si));
        }
    if (!c.x.empty()) curves.push_back(std::move(c));
  }
  plot_->setTitle(tr("%1 %2 %3 over sessions")
                      .arg(q(h.board.serial), q(sensor), QLatin1String(allan::termName(term))));
  plot_->setAxes(tr("session"), widgets::CurvePlot::Scale::Linear,
                 QStringLiteral("%1 [%2]").arg(QLatin1String(allan::termName(term)),
                                               unitOf(sensor, term)),
                 widgets::CurvePlot::Scale::Linear);
  plot_->setMessage(QString());
  plot_->setCurves(std::move(curves));
  double x0, x1, y0, y1;
  plot_->fitRange();
  plot_->range(x0, x1, y0, y1);
  // One session is a point: give the axes some width around it.
  if (x1 - x0 < 1) plot_->setRange(x0 - 1, x1 + 1, y0, y1);
}

}  // namespace rimu::station
