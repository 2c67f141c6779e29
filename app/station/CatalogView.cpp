// SPDX-License-Identifier: GPL-3.0-or-later
#include "station/CatalogView.h"

#include <QComboBox>
#include <QFileDialog>
#include <QInputDialog>
#include <QLineEdit>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSettings>
#include <QSplitter>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>

#include "plot/CurvePlot.h"
#include "station/CatalogService.h"
#include "station/CatalogViewParts.h"

namespace rimu::station {

using namespace rimu::catalog;
using namespace rimu::station::catalogui;

CatalogView::CatalogView(QSettings* settings, QWidget* parent)
    : QWidget(parent), settings_(settings), service_(std::make_unique<CatalogService>()) {
  // --- Top: database, actions, the one error line ------------------------------
  where_ = new QLabel(tr("No catalog open."));
  where_->setObjectName("catalogLocation");
  where_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  auto* openButton = new QPushButton(tr("&Open catalog…"));
  openButton->setObjectName("openCatalog");
  openButton->setToolTip(tr("Open or create an SQLite catalog file (kept in the preferences)"));
  auto* serverButton = new QPushButton(tr("Lab &server…"));
  serverButton->setObjectName("openServer");
  serverButton->setToolTip(
      tr("Open a lab's shared PostgreSQL catalog, postgresql://USER@HOST/DB (kept in the "
         "preferences)"));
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
  top->addWidget(serverButton);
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
  pages_->addTab(makeBoardsPage(), tr("&Boards"));
  pages_->addTab(makeHistoryPage(), tr("&History"));
  pages_->addTab(makeComparePage(), tr("Co&mpare"));
  pages_->addTab(makeCalibrationsPage(), tr("Ca&librations"));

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
  connect(serverButton, &QPushButton::clicked, this, &CatalogView::chooseServer);
  connect(reload, &QPushButton::clicked, this, [this] {
    if (!location_.isEmpty()) openDatabase(location_);
  });
  connect(importCharButton_, &QPushButton::clicked, this, &CatalogView::importCharacterization);
  connect(importFileButton_, &QPushButton::clicked, this, &CatalogView::chooseImportFile);
  connect(reportButton_, &QPushButton::clicked, this, &CatalogView::chooseReport);
  connect(batches_, &QTableWidget::itemSelectionChanged, this, &CatalogView::loadBatch);
  connect(boards_, &QTableWidget::itemSelectionChanged, this, &CatalogView::loadHistory);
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

void CatalogView::chooseServer() {
  bool ok = false;
  const QString url =
      QInputDialog::getText(this, tr("Lab server"),
                            tr("PostgreSQL catalog (the password comes from ~/.pgpass or a "
                               "service file, never from here):"),
                            QLineEdit::Normal,
                            location_.startsWith(QLatin1String("postgres"))
                                ? location_
                                : QStringLiteral("postgresql://rimu_writer@lab-server/rimu?sslmode=verify-full"),
                            &ok)
          .trimmed();
  if (!ok || url.isEmpty()) return;
  if (auto c = pgConnection(url); !c || !url.startsWith(QLatin1String("postgres"))) {
    // Refused before anything is kept or sent (a password typed in the URL included).
    showError(c ? tr("expected postgresql://USER@HOST[:PORT]/DB") : q(c.error().message));
    return;
  }
  if (settings_) settings_->setValue(QStringLiteral("catalog/location"), url);
  openDatabase(url);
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
        setCompareBatches(names);
        showCalibrations(l.cals);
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

}  // namespace rimu::station
