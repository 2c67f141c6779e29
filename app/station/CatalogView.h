// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The station's Catalog view (issue #8 item 6, docs/station.md): what `rimu
// catalog` and `rimu report --batch` offer, in one tab. A database (its
// location in QSettings, default the CLI's) → its batches → the boards of a
// batch with their newest noise terms in display units, outliers beyond
// k robust sigmas highlighted → a board's history (terms over sessions, a
// small plot) → two batches compared; the calibrations kept in the catalog
// (exported byte-exact); importing the station's current characterization
// or an Allan JSON / session directory with a batch name and board serials;
// a PDF report of the batch with a progress dialog that can cancel.
//
// Every query, import and report runs on the CatalogService thread; the
// view only shows results. It lives in app/station, not widgets/, because it
// drives a database.
#include <QMetaType>
#include <QStringList>
#include <QWidget>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "catalog/Catalog.h"
#include "catalog/SessionDir.h"
#include "protocol/Frames.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QProgressDialog;
class QPushButton;
class QSettings;
class QTabWidget;
class QTableWidget;

namespace rimu::widgets {
class CurvePlot;
}

#include "fusion/WeightTable.h"

namespace rimu::station {

class CatalogService;
class CharacterizationRunner;

// A batch's newest weight table in the catalog.
struct CatalogWeights {
  std::string batch;
  int version = 0;
  fusion::WeightTable table;
};

class CatalogView : public QWidget {
  Q_OBJECT
 public:
  // `settings` (may be null) keeps the database location ("catalog/location").
  explicit CatalogView(QSettings* settings = nullptr, QWidget* parent = nullptr);
  ~CatalogView() override;

  // Where "Import current characterization" takes its result (may be null).
  void setCharacterization(CharacterizationRunner* runner) { runner_ = runner; }
  // The connected device's DEVICE_INFO, for default serials and faces.
  void setDeviceInfoSource(std::function<std::optional<DeviceInfo>()> f) {
    deviceInfo_ = std::move(f);
  }

  // The location from the settings, else the CLI's (RIMU_CATALOG, else
  // ~/.local/share/rimu/catalog.sqlite); opened when the view is first shown.
  QString configuredLocation() const;
  // Opens a database (asynchronously); a refusal is one visible error.
  void openDatabase(const QString& location);
  QString location() const { return location_; }
  bool isOpen() const { return open_; }
  QString errorText() const;
  // Jobs sent to the worker and not answered yet.
  int pending() const { return pending_; }

  void selectBatch(const QString& name);
  QString selectedBatch() const;
  void setSigma(double k);
  void selectBoard(const QString& serial);
  void compareBatches(const QString& a, const QString& b);

  // Reads an Allan JSON or a session directory, then asks for the batch
  // name and serials (dialog "catalogImportDialog"), then imports.
  void importAllanFile(const QString& path);
  // The same from the station's characterization session.
  void importCharacterization();
  // A PDF report of the selected batch; a progress dialog with cancel.
  void generateReport(const QString& pdf_path);
  // Writes calibration `id`'s bytes to a file.
  void exportCalibration(qint64 id, const QString& path);
  // Imports a calibration file (rimu calibrate's JSON) as the next version of
  // `cube`, on the catalog thread, with the parser and checks of `rimu
  // catalog import-calibration`; the list then refreshes. A file that does not
  // parse is one error line and nothing is stored.
  void importCalibrationFile(const QString& path, const QString& cube);
  // The newest weight table of every batch that has one, for the weights
  // view's "Compare with catalog…"; the catalog is opened first when the
  // view has not opened it yet. `done` runs on `context`'s thread.
  void newestWeightTables(QObject* context,
                          std::function<void(Result<std::vector<CatalogWeights>>)> done);
  // After a report: open its folder with the desktop's file manager (off in tests).
  void setOpenFolderWhenDone(bool on) { openFolder_ = on; }
  // "Exclude from the fusion" for the selected (outlier) board: the batch's
  // newest weight table with the board's slot in its newest session excluded
  // (fusion::excludeBoards) goes out with excludeOffered(); a batch without a
  // weight table, or a board not in it, is one error line.
  void excludeSelectedBoard();

  QTableWidget* batchesTable() const { return batches_; }
  QTableWidget* boardsTable() const { return boards_; }
  QTableWidget* historyTable() const { return history_; }
  QTableWidget* compareTable() const { return compare_; }
  QTableWidget* calibrationsTable() const { return calibrations_; }
  widgets::CurvePlot* historyPlot() const { return plot_; }
  QTabWidget* pages() const { return pages_; }

  // Role of a boards-table cell: true when the value is an outlier.
  static constexpr int kOutlierRole = Qt::UserRole + 1;

 signals:
  // One line for the status bar.
  void status(const QString& text, bool error);
  // A report finished (ok) or failed/was cancelled (message says which).
  void reportDone(bool ok, const QString& message);
  // A weight table without an outlier board, for the weights view; `what`
  // says which board and table ("A-b3 (b3) excluded from batch A's weight
  // table version 1").
  void excludeOffered(const rimu::station::CatalogWeights& table, const QString& what);

 protected:
  void showEvent(QShowEvent* e) override;

 private:
  // The pages, each with its own file (CatalogViewBatch.cpp, ...History,
  // ...Compare, ...Calibrations); the constructor assembles them.
  QWidget* makeBoardsPage();
  QWidget* makeHistoryPage();
  QWidget* makeComparePage();
  QWidget* makeCalibrationsPage();
  void refresh();  // batches + calibrations
  void setCompareBatches(const QStringList& names);  // the Compare page's batch lists
  void showCalibrations(const std::vector<catalog::CalibrationRow>& cals);
  void loadBatch();
  void loadHistory();
  void showHistory();
  void fail(const QString& text);
  void showError(const QString& text);
  void askAndImport(std::shared_ptr<catalog::SessionFiles> files, const QString& kind);
  void doImport(std::shared_ptr<catalog::SessionFiles> files, catalog::ImportOptions opt);
  void chooseDatabase();
  // A lab's shared catalog: a postgresql:// location, checked before it is kept.
  void chooseServer();
  void chooseImportFile();
  void chooseReport();
  void chooseCalibrationExport();
  void chooseCalibrationImport();  // file dialog, then the cube (a list of the known ones)
  // job on the catalog thread, then ok (or failed; default: the error line) here.
  template <class T>
  void query(std::function<Result<T>(catalog::Catalog&)> job, std::function<void(const T&)> ok,
             std::function<void(const Error&)> failed = {});

  QSettings* settings_;
  std::unique_ptr<CatalogService> service_;
  CharacterizationRunner* runner_ = nullptr;
  std::function<std::optional<DeviceInfo>()> deviceInfo_;
  QString location_;
  bool open_ = false, firstShow_ = true, openFolder_ = true;
  int pending_ = 0;
  int generation_ = 0;  // bumped on every open: answers for an older database are dropped

  QLabel* where_;
  QLabel* error_;
  QPushButton* importCharButton_;
  QPushButton* importFileButton_;
  QPushButton* reportButton_;
  QTableWidget* batches_;
  QTabWidget* pages_;
  QDoubleSpinBox* sigma_;
  QLabel* batchSummary_;
  QTableWidget* boards_;
  QPushButton* excludeButton_;
  QLabel* boardTitle_;
  QComboBox* term_;
  widgets::CurvePlot* plot_;
  QTableWidget* history_;
  QComboBox* compareA_;
  QComboBox* compareB_;
  QTableWidget* compare_;
  QTableWidget* calibrations_;
  QPushButton* exportCalButton_;
  QPushButton* importCalButton_;
  QProgressDialog* progress_ = nullptr;

  std::optional<catalog::BoardHistory> shownHistory_;
  std::vector<catalog::CalibrationRow> calRows_;
};

}  // namespace rimu::station

Q_DECLARE_METATYPE(rimu::station::CatalogWeights)
