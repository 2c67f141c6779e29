// SPDX-License-Identifier: GPL-3.0-or-later
#include "station/CatalogView.h"

#include <QComboBox>
#include <QDesktopServices>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QFont>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QProgressDialog>
#include <QPushButton>
#include <QSaveFile>
#include <QSettings>
#include <QSplitter>
#include <QTabWidget>
#include <QTableWidget>
#include <QUrl>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "catalog/AllanImport.h"
#include "plot/ChartsCurvePlot.h"
#include "report/CatalogReport.h"
#include "station/CatalogService.h"
#include "station/CharacterizationRunner.h"

namespace rimu::station {

using namespace rimu::catalog;

namespace {

QString q(const std::string& s) { return QString::fromStdString(s); }

// Display value and unit of a term (core/allan/NoiseParams.h, the CLI's units).
bool kindOf(const std::string& sensor, allan::SensorKind* k) { return sensorKindOf(sensor, k); }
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
QString tempText(const std::optional<TempStats>& t) {
  if (!t) return QStringLiteral("–");
  return QStringLiteral("%1 … %2 °C")
      .arg(t->min_degC, 0, 'f', 2)
      .arg(t->max_degC, 0, 'f', 2);
}

QTableWidgetItem* cell(const QString& text, bool number = false) {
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
// x, y, z as in the report's plots (app/report/Report.cpp).
const QColor kAxisColor[3] = {QColor(0x1f, 0x77, 0xb4), QColor(0x2c, 0xa0, 0x2c),
                              QColor(0xd6, 0x27, 0x28)};

// The sensor-axis-term key of a term column: "gyr.x N".
QString termKey(const std::string& sensor, const std::string& axis, allan::Term t) {
  return q(sensor) + QLatin1Char('.') + q(axis) + QLatin1Char(' ') +
         QLatin1String(allan::termName(t));
}

}  // namespace

template <class T>
void CatalogView::query(std::function<Result<T>(Catalog&)> job, std::function<void(const T&)> ok,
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
                         showError(q(r.error().message));
                       return;
                     }
                     ok(*r);
                   });
}

CatalogView::CatalogView(QSettings* settings, QWidget* parent)
    : QWidget(parent), settings_(settings), service_(std::make_unique<CatalogService>()) {
  // --- Top: database, actions, the one error line ------------------------------
  where_ = new QLabel(tr("No catalog open."));
  where_->setObjectName("catalogLocation");
  where_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  auto* openButton = new QPushButton(tr("&Open catalog…"));
  openButton->setObjectName("openCatalog");
  openButton->setToolTip(tr("Open or create an SQLite catalog file (kept in the preferences)"));
  auto* reload = new QPushButton(tr("&Reload"));
  reload->setObjectName("reloadCatalog");
  reload->setToolTip(tr("Read the catalog again (e.g. after a `rimu catalog import`)"));
  importCharButton_ = new QPushButton(tr("Import current &characterization…"));
  importCharButton_->setObjectName("importCharacterization");
  importCharButton_->setToolTip(
      tr("Import the noise parameters and Allan curves of this station's characterization session"));
  importFileButton_ = new QPushButton(tr("Import &Allan JSON…"));
  importFileButton_->setObjectName("importAllanFile");
  importFileButton_->setToolTip(
      tr("Import an Allan JSON (rimu allan --json) or a session directory"));
  reportButton_ = new QPushButton(tr("&Generate report…"));
  reportButton_->setObjectName("generateReport");
  reportButton_->setToolTip(tr("PDF report of the selected batch (each board's newest session)"));
  auto* top = new QHBoxLayout;
  top->addWidget(where_, 1);
  top->addWidget(openButton);
  top->addWidget(reload);
  top->addSpacing(12);
  top->addWidget(importCharButton_);
  top->addWidget(importFileButton_);
  top->addWidget(reportButton_);
  error_ = new QLabel;
  error_->setObjectName("catalogError");
  error_->setStyleSheet(QStringLiteral("color: #b00000; font-weight: bold"));
  error_->setWordWrap(true);
  error_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  error_->hide();

  // --- Left: batches -------------------------------------------------------------
  batches_ = makeTable("batchesTable");
  setHeaders(batches_,
             {tr("Batch"), tr("Boards"), tr("Sessions"), tr("Weight tables"), tr("Created (UTC)")});
  batches_->horizontalHeader()->setStretchLastSection(false);

  // --- Right: boards / history / compare / calibrations ---------------------------
  pages_ = new QTabWidget;
  pages_->setObjectName("catalogPages");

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
  pages_->addTab(boardsPage, tr("&Boards"));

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
  pages_->addTab(historyPage, tr("&History"));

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
  pages_->addTab(comparePage, tr("Co&mpare"));

  auto* calPage = new QWidget;
  calibrations_ = makeTable("calibrationsTable");
  setHeaders(calibrations_, {tr("Id"), tr("Cube"), tr("Version"), tr("Calibrated (UTC)"),
                             tr("Session"), tr("Reference"), tr("Boards"), tr("Source"),
                             tr("File")});
  exportCalButton_ = new QPushButton(tr("&Export calibration…"));
  exportCalButton_->setObjectName("exportCalibration");
  exportCalButton_->setToolTip(tr("Write the selected calibration's file, byte for byte as imported"));
  importCalButton_ = new QPushButton(tr("&Import calibration…"));
  importCalButton_->setObjectName("importCalibration");
  importCalButton_->setToolTip(
      tr("Store a calibration file of rimu calibrate as the next version of a cube"));
  auto* calRow = new QHBoxLayout;
  calRow->addWidget(new QLabel(tr("Calibration files (rimu catalog import-calibration), "
                                  "versioned per cube.")),
                    1);
  calRow->addWidget(importCalButton_);
  calRow->addWidget(exportCalButton_);
  auto* call = new QVBoxLayout(calPage);
  call->addWidget(calibrations_, 1);
  call->addLayout(calRow);
  pages_->addTab(calPage, tr("Ca&librations"));

  auto* split = new QSplitter(Qt::Horizontal);
  split->addWidget(batches_);
  split->addWidget(pages_);
  split->setStretchFactor(0, 1);
  split->setStretchFactor(1, 3);
  split->setSizes({380, 1000});
  auto* main = new QVBoxLayout(this);
  main->addLayout(top);
  main->addWidget(error_);
  main->addWidget(split, 1);

  connect(openButton, &QPushButton::clicked, this, &CatalogView::chooseDatabase);
  connect(reload, &QPushButton::clicked, this, [this] {
    if (!location_.isEmpty()) openDatabase(location_);
  });
  connect(importCharButton_, &QPushButton::clicked, this, &CatalogView::importCharacterization);
  connect(importFileButton_, &QPushButton::clicked, this, &CatalogView::chooseImportFile);
  connect(reportButton_, &QPushButton::clicked, this, &CatalogView::chooseReport);
  connect(exportCalButton_, &QPushButton::clicked, this, &CatalogView::chooseCalibrationExport);
  connect(importCalButton_, &QPushButton::clicked, this, &CatalogView::chooseCalibrationImport);
  connect(batches_, &QTableWidget::itemSelectionChanged, this, &CatalogView::loadBatch);
  connect(sigma_, &QDoubleSpinBox::valueChanged, this, &CatalogView::loadBatch);
  connect(boards_, &QTableWidget::itemSelectionChanged, this, &CatalogView::loadHistory);
  connect(term_, &QComboBox::currentIndexChanged, this, &CatalogView::showHistory);
  auto cmp = [this] { compareBatches(compareA_->currentText(), compareB_->currentText()); };
  connect(compareA_, &QComboBox::currentIndexChanged, this, cmp);
  connect(compareB_, &QComboBox::currentIndexChanged, this, cmp);
  for (QPushButton* b :
       {importCharButton_, importFileButton_, reportButton_, exportCalButton_, importCalButton_})
    b->setEnabled(false);
}

CatalogView::~CatalogView() { service_->shutdown(); }

QString CatalogView::configuredLocation() const {
  const QString saved =
      settings_ ? settings_->value(QStringLiteral("catalog/location")).toString() : QString();
  return saved.isEmpty() ? resolveLocation(QString()) : saved;
}

void CatalogView::newestWeightTables(
    QObject* context, std::function<void(Result<std::vector<CatalogWeights>>)> done) {
  if (firstShow_ && location_.isEmpty()) openDatabase(configuredLocation());
  // Queued behind the open on the catalog thread.
  service_->run<std::vector<CatalogWeights>>(
      [](catalog::Catalog& c) -> Result<std::vector<CatalogWeights>> {
        auto batches = c.batches();
        if (!batches) return batches.error();
        std::vector<CatalogWeights> out;
        for (const auto& b : *batches) {
          if (b.weight_tables == 0) continue;
          auto w = c.latestWeights(b.name);
          if (!w) return w.error();
          if (*w) out.push_back({b.name, (*w)->first, (*w)->second});
        }
        return out;
      },
      context, std::move(done));
}

void CatalogView::showEvent(QShowEvent* e) {
  QWidget::showEvent(e);
  if (firstShow_ && location_.isEmpty()) openDatabase(configuredLocation());
  firstShow_ = false;
}

QString CatalogView::errorText() const { return error_->isHidden() ? QString() : error_->text(); }

void CatalogView::showError(const QString& text) {
  error_->setText(text);
  error_->show();
  emit status(text, true);
}

void CatalogView::fail(const QString& text) { showError(text); }

void CatalogView::openDatabase(const QString& location) {
  ++generation_;
  firstShow_ = false;
  location_ = location;
  open_ = false;
  where_->setText(tr("Opening %1 …").arg(location));
  for (QTableWidget* t : {batches_, boards_, history_, compare_, calibrations_}) t->setRowCount(0);
  shownHistory_.reset();
  calRows_.clear();
  term_->clear();
  plot_->setCurves({});
  plot_->setMessage(tr("no board selected"));
  boardTitle_->setText(tr("Select a board in the Boards page."));
  batchSummary_->setText(tr("Choose a batch."));
  for (QPushButton* b :
       {importCharButton_, importFileButton_, reportButton_, exportCalButton_, importCalButton_})
    b->setEnabled(false);
  ++pending_;
  const int gen = generation_;
  service_->open(location, this, [this, gen, location](Result<int> r) {
    --pending_;
    if (gen != generation_) return;
    if (!r) {
      where_->setText(tr("No catalog open."));
      showError(q(r.error().message));
      return;
    }
    open_ = true;
    error_->hide();
    error_->clear();
    where_->setText(tr("Catalog: %1 (schema version %2)").arg(location).arg(*r));
    for (QPushButton* b :
         {importCharButton_, importFileButton_, exportCalButton_, importCalButton_})
      b->setEnabled(true);
    emit status(tr("Catalog %1 opened.").arg(location), false);
    refresh();
  });
}

void CatalogView::chooseDatabase() {
  QString start = location_;
  if (start.startsWith(QLatin1String("sqlite:"))) start = start.mid(7);
  const QString path = QFileDialog::getSaveFileName(
      this, tr("Open or create a catalog"), start, tr("SQLite catalogs (*.sqlite *.db);;All files (*)"),
      nullptr, QFileDialog::DontConfirmOverwrite);
  if (path.isEmpty()) return;
  if (settings_) settings_->setValue(QStringLiteral("catalog/location"), path);
  openDatabase(path);
}

void CatalogView::refresh() {
  const QString keep = selectedBatch();
  struct Lists {
    std::vector<BatchRow> batches;
    std::vector<CalibrationRow> cals;
  };
  query<Lists>(
      [](Catalog& c) -> Result<Lists> {
        auto b = c.batches();
        if (!b) return b.error();
        auto k = c.calibrations();
        if (!k) return k.error();
        return Lists{std::move(*b), std::move(*k)};
      },
      [this, keep](const Lists& l) {
        {
          const QSignalBlocker block(batches_);
          batches_->setRowCount(int(l.batches.size()));
          for (int i = 0; i < int(l.batches.size()); ++i) {
            const BatchRow& b = l.batches[size_t(i)];
            batches_->setItem(i, 0, cell(q(b.name)));
            batches_->setItem(i, 1, cell(QString::number(b.boards), true));
            batches_->setItem(i, 2, cell(QString::number(b.sessions), true));
            batches_->setItem(i, 3, cell(QString::number(b.weight_tables), true));
            batches_->setItem(i, 4, cell(q(b.created_utc)));
          }
          batches_->resizeColumnsToContents();
        }
        QStringList names;
        for (const auto& b : l.batches) names << q(b.name);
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
        calRows_ = l.cals;
        calibrations_->setRowCount(int(l.cals.size()));
        for (int i = 0; i < int(l.cals.size()); ++i) {
          const CalibrationRow& c = l.cals[size_t(i)];
          QStringList boards;
          for (const auto& b : c.boards)
            boards << QStringLiteral("%1 (%2)").arg(q(b.board), q(b.kinds));
          calibrations_->setItem(i, 0, cell(QString::number(c.id), true));
          calibrations_->setItem(i, 1, cell(q(c.cube)));
          calibrations_->setItem(i, 2, cell(QString::number(c.version), true));
          calibrations_->setItem(i, 3, cell(q(c.calibrated_utc)));
          calibrations_->setItem(
              i, 4, cell(c.session_id ? QString::number(c.session_id) : QStringLiteral("–"), true));
          calibrations_->setItem(i, 5, cell(c.reference.empty() ? QStringLiteral("–") : q(c.reference)));
          calibrations_->setItem(i, 6, cell(boards.join(QStringLiteral(", "))));
          calibrations_->setItem(i, 7, cell(q(c.source)));
          calibrations_->setItem(i, 8, cell(q(c.file)));
        }
        calibrations_->resizeColumnsToContents();
        if (!keep.isEmpty())
          selectBatch(keep);
        else if (!l.batches.empty())
          batches_->selectRow(0);
      });
}

void CatalogView::selectBatch(const QString& name) {
  for (int r = 0; r < batches_->rowCount(); ++r)
    if (batches_->item(r, 0) && batches_->item(r, 0)->text() == name) {
      if (batches_->currentRow() == r && !batches_->selectedItems().isEmpty())
        loadBatch();  // the same row again: reload its boards
      else
        batches_->selectRow(r);
      return;
    }
}

QString CatalogView::selectedBatch() const {
  const auto sel = batches_->selectionModel() ? batches_->selectionModel()->selectedRows()
                                              : QModelIndexList();
  if (sel.isEmpty()) return {};
  QTableWidgetItem* it = batches_->item(sel.first().row(), 0);
  return it ? it->text() : QString();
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

// --- Imports -------------------------------------------------------------------

void CatalogView::chooseImportFile() {
  const QString path = QFileDialog::getOpenFileName(
      this, tr("Import an Allan JSON"), QString(), tr("Allan JSON (*.json);;All files (*)"));
  if (!path.isEmpty()) importAllanFile(path);
}

void CatalogView::importAllanFile(const QString& path) {
  if (!open_) return fail(tr("No catalog is open."));
  const std::string p = path.toStdString();
  ++pending_;
  const int gen = generation_;
  service_->runFree<std::shared_ptr<SessionFiles>>(
      [p]() -> Result<std::shared_ptr<SessionFiles>> {
        auto s = loadSession(p);
        if (!s) return Error{"catalog import: " + s.error().message};
        return std::make_shared<SessionFiles>(std::move(*s));
      },
      this, [this, gen](Result<std::shared_ptr<SessionFiles>> r) {
        --pending_;
        if (gen != generation_) return;
        if (!r) return showError(q(r.error().message));
        const QString kind = !(*r)->kind.empty() ? q((*r)->kind)
                             : (*r)->is_dir      ? QStringLiteral("characterization")
                                                 : QStringLiteral("allan");
        askAndImport(*r, kind);
      });
}

void CatalogView::importCharacterization() {
  if (!open_) return fail(tr("No catalog is open."));
  if (!runner_) return fail(tr("This station has no characterization session."));
  CharacterizationRunner* runner = runner_;
  emit status(tr("Computing the noise parameters of the characterization…"), false);
  ++pending_;
  const int gen = generation_;
  service_->runFree<std::shared_ptr<SessionFiles>>(
      [runner]() -> Result<std::shared_ptr<SessionFiles>> {
        auto json = runner->allanJson();  // the engine's full analysis: slow, off the UI thread
        if (!json) return Error{"cannot import the characterization: " + json.error().message};
        auto a = parseAllanResult(*json, "station characterization");
        if (!a) return a.error();
        auto s = std::make_shared<SessionFiles>();
        s->path = "station characterization";
        s->kind = "characterization";
        s->allan = std::move(*a);
        for (const auto& c : s->allan.channels)
          if (c.rate_hz > 0 && c.samples > 0)
            s->duration_s = std::max(s->duration_s, double(c.samples) / c.rate_hz);
        return s;
      },
      this, [this, gen](Result<std::shared_ptr<SessionFiles>> r) {
        --pending_;
        if (gen != generation_) return;
        if (!r) return showError(q(r.error().message));
        askAndImport(*r, QStringLiteral("characterization"));
      });
}

void CatalogView::askAndImport(std::shared_ptr<SessionFiles> files, const QString& kind) {
  std::vector<std::string> boardSlots;
  for (const ChannelResult& c : files->allan.channels)
    if (c.isBoard() && c.has_params &&
        std::find(boardSlots.begin(), boardSlots.end(), c.source) == boardSlots.end())
      boardSlots.push_back(c.source);
  std::sort(boardSlots.begin(), boardSlots.end(), [](const std::string& a, const std::string& b) {
    return a.size() != b.size() ? a.size() < b.size() : a < b;
  });
  if (boardSlots.empty())
    return fail(tr("%1: no board gyroscope or accelerometer channels (b<N>.gyr.*, b<N>.acc.*)")
                    .arg(q(files->path)));
  // Default serials and faces: the recording's DEVICE_INFO, else the device's.
  std::optional<DeviceInfo> info;
  if (files->scan && files->scan->have_info) info = files->scan->info;
  if (!info && deviceInfo_) info = deviceInfo_();

  auto* dlg = new QDialog(this);
  dlg->setObjectName("catalogImportDialog");
  dlg->setWindowTitle(tr("Import into the catalog"));
  dlg->setAttribute(Qt::WA_DeleteOnClose);
  auto* batch = new QLineEdit(selectedBatch());
  batch->setObjectName("batchEdit");
  batch->setPlaceholderText(tr("e.g. B2025-03"));
  auto* kindEdit = new QLineEdit(kind);
  kindEdit->setObjectName("kindEdit");
  auto* table = new QTableWidget(int(boardSlots.size()), 3);
  table->setObjectName("serialTable");
  table->setHorizontalHeaderLabels({tr("Slot"), tr("Serial"), tr("Face (+X … −Z)")});
  table->verticalHeader()->setVisible(false);
  table->horizontalHeader()->setStretchLastSection(true);
  for (int i = 0; i < int(boardSlots.size()); ++i) {
    table->setItem(i, 0, cell(q(boardSlots[size_t(i)])));
    const int idx = std::atoi(boardSlots[size_t(i)].c_str() + 1) - 1;
    QString serial, face;
    if (info && idx >= 0 && size_t(idx) < info->boards.size()) {
      serial = q(info->boards[size_t(idx)].serial);
      face = q(faceName(info->boards[size_t(idx)].face));
    }
    table->setItem(i, 1, new QTableWidgetItem(serial));
    table->setItem(i, 2, new QTableWidgetItem(face));
  }
  auto* note = new QLabel(tr("An empty serial becomes BATCH-bN. A board already in another batch "
                             "is refused; nothing is imported then."));
  note->setWordWrap(true);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  buttons->button(QDialogButtonBox::Ok)->setText(tr("&Import"));
  auto* problem = new QLabel;
  problem->setObjectName("importProblem");
  problem->setStyleSheet(QStringLiteral("color: #b00000"));
  auto* form = new QFormLayout;
  form->addRow(tr("&Batch"), batch);
  form->addRow(tr("Session &kind"), kindEdit);
  auto* lay = new QVBoxLayout(dlg);
  lay->addWidget(new QLabel(tr("%1 — boards: %2").arg(q(files->path)).arg(boardSlots.size())));
  lay->addLayout(form);
  lay->addWidget(table, 1);
  lay->addWidget(note);
  lay->addWidget(problem);
  lay->addWidget(buttons);
  auto validate = [batch, buttons] {
    buttons->button(QDialogButtonBox::Ok)->setEnabled(!batch->text().trimmed().isEmpty());
  };
  validate();
  connect(batch, &QLineEdit::textChanged, dlg, validate);
  connect(buttons, &QDialogButtonBox::rejected, dlg, &QDialog::reject);
  connect(buttons, &QDialogButtonBox::accepted, dlg,
          [this, dlg, batch, kindEdit, table, problem, files] {
            ImportOptions opt;
            opt.batch = batch->text().trimmed().toStdString();
            opt.kind = kindEdit->text().trimmed().isEmpty()
                           ? std::string("allan")
                           : kindEdit->text().trimmed().toStdString();
            static const QStringList faces{"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
            for (int i = 0; i < table->rowCount(); ++i) {
              const std::string slot = table->item(i, 0)->text().toStdString();
              const QString serial = table->item(i, 1) ? table->item(i, 1)->text().trimmed() : QString();
              QString face = table->item(i, 2) ? table->item(i, 2)->text().trimmed() : QString();
              face.replace(QChar(0x2212), QLatin1Char('-'));
              if (!serial.isEmpty()) opt.serial[slot] = serial.toStdString();
              if (!face.isEmpty()) {
                if (!faces.contains(face)) {
                  problem->setText(tr("%1: face '%2': expected one of +X -X +Y -Y +Z -Z")
                                       .arg(q(slot), face));
                  return;
                }
                opt.face[slot] = face.toStdString();
              }
            }
            dlg->accept();
            doImport(files, std::move(opt));
          });
  dlg->open();
}

void CatalogView::doImport(std::shared_ptr<SessionFiles> files, ImportOptions opt) {
  opt.file = files->path;
  opt.start_utc = files->start_utc;
  opt.duration_s = files->duration_s;
  const QString batch = q(opt.batch);
  query<std::string>(
      [files, opt](Catalog& c) mutable -> Result<std::string> {
        opt.scan = files->scan ? &*files->scan : nullptr;
        auto sum = c.importAllan(files->allan, opt);
        if (!sum) return sum.error();
        std::string text = "imported session " + std::to_string(sum->session_id) + ": " +
                           std::to_string(sum->boards) + " boards, " +
                           std::to_string(sum->params) + " parameters";
        for (const auto& [f, t] : files->weights) {
          auto v = c.importWeights(t, opt.batch, sum->session_id, f);
          if (!v) return Error{text + "; but its weight table " + f + ": " + v.error().message};
          text += "; weight table version " + std::to_string(*v);
        }
        return text;
      },
      [this, batch](const std::string& text) {
        error_->hide();
        emit status(tr("Catalog: %1 into batch %2.").arg(q(text), batch), false);
        refresh();
        // Show the batch that was imported into once the list is back.
        QMetaObject::invokeMethod(this, [this, batch] { selectBatch(batch); }, Qt::QueuedConnection);
      });
}

// --- Report ----------------------------------------------------------------------

void CatalogView::chooseReport() {
  const QString batch = selectedBatch();
  if (batch.isEmpty()) return;
  const QString path = QFileDialog::getSaveFileName(
      this, tr("Report of batch %1").arg(batch), batch + QStringLiteral(".pdf"),
      tr("PDF (*.pdf)"));
  if (!path.isEmpty()) generateReport(path);
}

void CatalogView::generateReport(const QString& pdf_path) {
  const QString batch = selectedBatch();
  if (!open_ || batch.isEmpty()) return fail(tr("Choose a batch for the report."));
  delete progress_;
  progress_ = new QProgressDialog(tr("Writing the report of batch %1…").arg(batch), tr("Cancel"), 0,
                                  1, this);
  progress_->setObjectName("reportProgress");
  progress_->setWindowModality(Qt::WindowModal);
  progress_->setMinimumDuration(300);
  progress_->setAutoClose(false);
  progress_->setAutoReset(false);
  progress_->setValue(0);
  CatalogService* svc = service_.get();
  svc->cancel() = false;
  connect(progress_, &QProgressDialog::canceled, this, [svc] { svc->cancel() = true; });
  reportButton_->setEnabled(false);
  const std::string name = batch.toStdString();
  const double k = sigma_->value();
  query<int>(
      [this, svc, name, k, pdf_path](Catalog& c) -> Result<int> {
        auto in = report::batchReport(c, name, k);
        if (!in) return in.error();
        return report::writeReport(*in, pdf_path, [this, svc](int done, int total) {
          QMetaObject::invokeMethod(
              this,
              [this, done, total] {
                if (!progress_) return;
                progress_->setMaximum(total);
                progress_->setValue(done);
              },
              Qt::QueuedConnection);
          return !svc->cancel().load();
        });
      },
      [this, pdf_path](const int& pages) {
        if (progress_) progress_->hide();
        reportButton_->setEnabled(true);
        const QString msg = tr("Report written: %1 (%2 pages).").arg(pdf_path).arg(pages);
        emit status(msg, false);
        emit reportDone(true, msg);
        if (openFolder_)
          QDesktopServices::openUrl(QUrl::fromLocalFile(QFileInfo(pdf_path).absolutePath()));
      },
      [this](const Error& e) {
        if (progress_) progress_->hide();
        reportButton_->setEnabled(true);
        const std::string tail = ": cancelled";  // report::writeReport's word for a stop
        if (e.message.size() >= tail.size() &&
            e.message.compare(e.message.size() - tail.size(), tail.size(), tail) == 0) {
          // The user's choice, not an error; the partial file is gone.
          emit status(tr("Report cancelled."), false);
          emit reportDone(false, tr("Report cancelled."));
          return;
        }
        showError(q(e.message));
        emit reportDone(false, q(e.message));
      });
}

// --- Calibrations ------------------------------------------------------------------

void CatalogView::chooseCalibrationExport() {
  const int row = calibrations_->currentRow();
  if (row < 0 || row >= int(calRows_.size())) return fail(tr("Select a calibration to export."));
  const CalibrationRow& c = calRows_[size_t(row)];
  const QString path = QFileDialog::getSaveFileName(
      this, tr("Export calibration"),
      QStringLiteral("%1-v%2.json").arg(q(c.cube)).arg(c.version), tr("Calibration (*.json)"));
  if (!path.isEmpty()) exportCalibration(c.id, path);
}

void CatalogView::exportCalibration(qint64 id, const QString& path) {
  query<int64_t>(
      [id, path](Catalog& c) -> Result<int64_t> {
        auto bytes = c.calibrationBytes(id);
        if (!bytes) return bytes.error();
        QSaveFile f(path);
        if (!f.open(QIODevice::WriteOnly) ||
            f.write(bytes->data(), qint64(bytes->size())) != qint64(bytes->size()) || !f.commit())
          return Error{path.toStdString() + ": cannot write: " + f.errorString().toStdString()};
        return int64_t(bytes->size());
      },
      [this, id, path](const int64_t& n) {
        emit status(tr("Calibration %1 written to %2 (%3 bytes).").arg(id).arg(path).arg(n), false);
      });
}

void CatalogView::chooseCalibrationImport() {
  const QString start =
      settings_ ? settings_->value(QStringLiteral("catalog/calibrationFolder")).toString()
                : QString();
  const QString path = QFileDialog::getOpenFileName(this, tr("Import calibration"), start,
                                                    tr("Calibration (*.json);;All files (*)"));
  if (path.isEmpty()) return;
  if (settings_)
    settings_->setValue(QStringLiteral("catalog/calibrationFolder"),
                        QFileInfo(path).absolutePath());
  // The cube: one the catalog knows, the connected device's serial, or typed.
  QStringList cubes;
  for (const CalibrationRow& c : calRows_)
    if (!cubes.contains(q(c.cube))) cubes << q(c.cube);
  if (deviceInfo_)
    if (auto info = deviceInfo_();
        info && !info->device_serial.empty() && !cubes.contains(q(info->device_serial)))
      cubes.prepend(q(info->device_serial));
  bool ok = false;
  const QString cube =
      QInputDialog::getItem(this, tr("Import calibration"),
                            tr("Cube the calibration belongs to (a new id starts at version 1):"),
                            cubes, 0, true, &ok)
          .trimmed();
  if (!ok) return;
  if (cube.isEmpty()) return fail(tr("Import calibration: no cube id given; nothing imported."));
  importCalibrationFile(path, cube);
}

void CatalogView::importCalibrationFile(const QString& path, const QString& cube) {
  query<CalibrationRow>(
      [path, cube](Catalog& c) -> Result<CalibrationRow> {
        constexpr qint64 kMaxBytes = 64 << 20;  // far above any calibration of 16 boards
        QFile f(path);
        if (!f.open(QIODevice::ReadOnly))
          return Error{"catalog import-calibration: " + path.toStdString() +
                       ": cannot read: " + f.errorString().toStdString()};
        if (f.size() > kMaxBytes)
          return Error{"catalog import-calibration: " + path.toStdString() + ": " +
                       std::to_string(f.size()) + " bytes, expected a calibration JSON (< 64 MiB)"};
        const QByteArray bytes = f.readAll();
        CalibrationImport in;
        in.cube = cube.toStdString();
        in.file = path.toStdString();
        return c.importCalibration(bytes.toStdString(), in);
      },
      [this](const CalibrationRow& r) {
        error_->hide();
        emit status(tr("Calibration imported: cube %1, version %2, %3 boards.")
                        .arg(q(r.cube))
                        .arg(r.version)
                        .arg(r.boards.size()),
                    false);
        refresh();
      },
      [this](const Error& e) { showError(tr("Calibration not imported: %1").arg(q(e.message))); });
}

}  // namespace rimu::station
