// SPDX-License-Identifier: GPL-3.0-or-later
// The station's Catalog view on a real SQLite file filled through the
// Catalog API, used as a person would: batches listed, the outlier board
// highlighted (and the count following k), a board's history with its plot,
// two batches compared, a calibration exported byte-exact, an Allan JSON
// imported through the dialog, a PDF report written and one cancelled, and a
// corrupt or newer database shown as one error line.
#include <QApplication>
#include <QDialog>
#include <QDialogButtonBox>
#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QProgressDialog>
#include <QPushButton>
#include <QSignalSpy>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QTabWidget>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QUrl>

#include "PgTestDb.h"
#include "SyntheticAllan.h"
#include "calib/Calibration.h"
#include "catalog/Catalog.h"
#include "fusion/EqualWeights.h"
#include "plot/CurvePlot.h"
#include "station/CatalogView.h"

using namespace rimu;
using namespace rimu::catalog;
using rimu::station::CatalogView;

namespace {
int rowOf(QTableWidget* t, const QString& first) {
  for (int r = 0; r < t->rowCount(); ++r)
    if (t->item(r, 0) && t->item(r, 0)->text() == first) return r;
  return -1;
}
int outlierCells(QTableWidget* t) {
  int n = 0;
  for (int r = 0; r < t->rowCount(); ++r)
    for (int c = 3; c < t->columnCount(); ++c)
      if (t->item(r, c) && t->item(r, c)->data(CatalogView::kOutlierRole).toBool()) ++n;
  return n;
}
}  // namespace

class TestCatalogView : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  QString db_;
  std::string calText_;
  int outliersAt2_ = 0, outliersAt6_ = 0;

 private slots:
  void initTestCase() {
    // Never the user's catalog.
    qputenv("RIMU_CATALOG", tmp_.filePath("default.sqlite").toUtf8());
    db_ = tmp_.filePath("cat.sqlite");
    auto c = Catalog::open(db_);
    QVERIFY2(c.ok(), c.ok() ? "" : c.error().message.c_str());
    ImportOptions o;
    o.batch = "A";
    o.file = "first.json";
    // Board 3 of batch A is 3x noisier: the outlier.
    QVERIFY(c->importAllan(rimu::test::syntheticAllan(6, 0.2, 5, 2, 3.0), o).ok());
    o.file = "second.json";
    QVERIFY(c->importAllan(rimu::test::syntheticAllan(6, 0.21, 5, 2, 3.0), o).ok());
    o.batch = "B";
    o.file = "b.json";
    QVERIFY(c->importAllan(rimu::test::syntheticAllan(6, 0.4), o).ok());
    calib::Calibration cal;
    cal.source = "tumble.rimu";
    cal.board("b1").latency_ms = 1.5;
    calText_ = calib::toJson(cal) + "\r\n";
    QVERIFY(c->importCalibration(calText_, {"CUBE-1", 1, "2026-12-01T08:00:00Z", "cal.json"}).ok());
    outliersAt2_ = c->batch("A", 2)->outliers();
    outliersAt6_ = c->batch("A", 6)->outliers();
    QVERIFY(outliersAt2_ > 0);
  }

  void showsBatchesBoardsOutliersHistoryAndComparison() {
    CatalogView v;
    v.setOpenFolderWhenDone(false);
    v.resize(1400, 800);
    v.openDatabase(db_);
    v.show();  // opened already: the first show does not open the default
    QTRY_VERIFY(v.isOpen() && v.pending() == 0);
    QVERIFY2(v.errorText().isEmpty(), qPrintable(v.errorText()));
    QCOMPARE(v.batchesTable()->rowCount(), 2);
    QCOMPARE(v.batchesTable()->item(0, 0)->text(), QString("A"));
    QCOMPARE(v.batchesTable()->item(0, 2)->text(), QString("2"));  // sessions

    v.selectBatch("A");
    QTRY_VERIFY(v.pending() == 0 && v.boardsTable()->rowCount() == 6);
    QTableWidget* b = v.boardsTable();
    const int odd = rowOf(b, "A-b3");
    QVERIFY(odd >= 0);
    QVERIFY(b->item(odd, 0)->data(CatalogView::kOutlierRole).toBool());
    QCOMPARE(b->item(odd, 0)->background().color(), QColor(255, 205, 205));
    for (int r = 0; r < b->rowCount(); ++r)
      if (r != odd) QVERIFY(!b->item(r, 0)->data(CatalogView::kOutlierRole).toBool());
    QCOMPARE(outlierCells(b), outliersAt2_);
    // Units in the headers, values in display units (gyr N of b1 = 0.21 * 1.02).
    QStringList headers;
    for (int c = 0; c < b->columnCount(); ++c) headers << b->horizontalHeaderItem(c)->text();
    const int gyrN = int(headers.indexOf("gyr.x N\n[deg/sqrt(h)]"));
    QVERIFY2(gyrN >= 0, qPrintable(headers.join(" | ")));
    QCOMPARE(b->item(rowOf(b, "A-b1"), gyrN)->text(), QString("0.2142"));
    // k follows the spin box.
    v.setSigma(6);
    QTRY_VERIFY(v.pending() == 0 && outlierCells(v.boardsTable()) == outliersAt6_);
    v.setSigma(2);
    QTRY_VERIFY(v.pending() == 0 && outlierCells(v.boardsTable()) == outliersAt2_);

    // A board's history: two sessions, a curve per axis.
    v.selectBoard("A-b3");
    QTRY_VERIFY(v.pending() == 0 && v.historyTable()->rowCount() == 2);
    QCOMPARE(v.historyTable()->item(0, 0)->text(), QString("1"));
    QCOMPARE(v.historyTable()->item(1, 0)->text(), QString("2"));
    QCOMPARE(v.historyPlot()->curveCount(), 3);
    QVERIFY(v.findChild<QLabel*>("boardTitle")->text().contains("A-b3"));

    // A against B: B's N is twice A's.
    v.compareBatches("A", "B");
    QTRY_VERIFY(v.pending() == 0 && v.compareTable()->rowCount() > 0);
    bool differs = false;
    for (int r = 0; r < v.compareTable()->rowCount(); ++r)
      differs = differs || v.compareTable()->item(r, 10)->text() == "DIFFERS";
    QVERIFY(differs);

    // Calibrations listed and exported byte-exact.
    QCOMPARE(v.calibrationsTable()->rowCount(), 1);
    QCOMPARE(v.calibrationsTable()->item(0, 1)->text(), QString("CUBE-1"));
    QVERIFY(v.calibrationsTable()->item(0, 6)->text().contains("b1 (latency)"));
    const QString out = tmp_.filePath("export.json");
    v.exportCalibration(1, out);
    QTRY_VERIFY(v.pending() == 0 && QFile::exists(out));
    QFile f(out);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QCOMPARE(f.readAll().toStdString(), calText_);
  }

  // Issue #17 item 10: the outlier flag offers to exclude the board: "Exclude from the fusion"
  // (enabled on an outlier row only) gives the batch's weights with its slot at weight 0.
  void outlierOffersToExcludeTheBoard() {
    // A copy: the weight table added here must not change the other tests' batch A.
    const QString db = tmp_.filePath("exclude.sqlite");
    QVERIFY(QFile::copy(db_, db));
    {
      auto c = Catalog::open(db);
      QVERIFY(c.ok());
      const auto w = fusion::equalWeightTable(fusion::Mounting::defaultCube(6), "test");
      QVERIFY(c->importWeights(w, "A", 0, "w.json").ok());
    }
    CatalogView v;
    v.setOpenFolderWhenDone(false);
    v.resize(1400, 800);
    v.openDatabase(db);
    v.show();
    QTRY_VERIFY(v.isOpen() && v.pending() == 0);
    v.selectBatch("A");
    QTRY_VERIFY(v.pending() == 0 && v.boardsTable()->rowCount() == 6);
    auto* exclude = v.findChild<QPushButton*>("excludeOutlier");
    QVERIFY(exclude);
    QTableWidget* b = v.boardsTable();
    b->selectRow(rowOf(b, "A-b1"));
    QVERIFY(!exclude->isEnabled());  // not an outlier
    b->selectRow(rowOf(b, "A-b3"));
    QTRY_VERIFY(v.pending() == 0);
    QVERIFY(exclude->isEnabled());
    QSignalSpy offered(&v, &CatalogView::excludeOffered);
    QTest::mouseClick(exclude, Qt::LeftButton);
    QTRY_COMPARE(offered.count(), 1);
    const auto w = offered.at(0).at(0).value<rimu::station::CatalogWeights>();
    QCOMPARE(w.batch, std::string("A"));
    QCOMPARE(w.table.excluded, std::vector<std::string>{"b3"});
    QCOMPARE(w.table.weights[0][2][0], 0.0);
    QVERIFY(std::abs(w.table.weights[0][0][0] - 0.2) < 1e-12);  // equal over five
    QVERIFY(offered.at(0).at(1).toString().contains("A-b3 (b3) excluded from batch A"));
    // A batch without a weight table: one error line saying what to do.
    v.selectBatch("B");
    QTRY_VERIFY(v.pending() == 0 && v.boardsTable()->rowCount() == 6);
    v.boardsTable()->selectRow(0);
    QTRY_VERIFY(v.pending() == 0);
    v.excludeSelectedBoard();
    QTRY_VERIFY(v.pending() == 0 && !v.errorText().isEmpty());
    QVERIFY2(v.errorText().contains("batch B has no weight table in the catalog"),
             qPrintable(v.errorText()));
  }

  void importsAnAllanFileThroughTheDialog() {
    const QString db = tmp_.filePath("import.sqlite");
    CatalogView v;
    v.setOpenFolderWhenDone(false);
    v.openDatabase(db);
    QTRY_VERIFY(v.isOpen() && v.pending() == 0);
    QCOMPARE(v.batchesTable()->rowCount(), 0);
    v.importAllanFile(QStringLiteral(RIMU_TEST_DATA "/fusion/allan-cube.json"));
    QDialog* dlg = nullptr;
    QTRY_VERIFY((dlg = v.findChild<QDialog*>("catalogImportDialog")) != nullptr);
    auto* batch = dlg->findChild<QLineEdit*>("batchEdit");
    auto* serials = dlg->findChild<QTableWidget*>("serialTable");
    auto* ok = dlg->findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Ok);
    QCOMPARE(serials->rowCount(), 6);
    QVERIFY(!ok->isEnabled());  // no batch yet
    batch->setText("C");
    QVERIFY(ok->isEnabled());
    serials->item(0, 1)->setText("SN-C1");
    serials->item(0, 2)->setText("up");  // not a face: the dialog says so and stays
    ok->click();
    QVERIFY(dlg->isVisible());
    QVERIFY(dlg->findChild<QLabel*>("importProblem")->text().contains("+X -X +Y -Y +Z -Z"));
    serials->item(0, 2)->setText("+X");
    ok->click();
    QTRY_VERIFY(v.pending() == 0 && v.batchesTable()->rowCount() == 1);
    QTRY_VERIFY(v.pending() == 0 && v.boardsTable()->rowCount() == 6);
    const int r = rowOf(v.boardsTable(), "SN-C1");
    QVERIFY(r >= 0);
    QCOMPARE(v.boardsTable()->item(r, 1)->text(), QString("+X"));
    QVERIFY(rowOf(v.boardsTable(), "C-b6") >= 0);  // the default serial
    QVERIFY(v.errorText().isEmpty());
    // Without a characterization session, one clear line.
    v.importCharacterization();
    QVERIFY(v.errorText().contains("no characterization session"));
  }

  // Import calibration: a good file becomes the next version of its cube and
  // the list refreshes; a corrupt one is one error line naming the problem,
  // and nothing is stored.
  void importsACalibrationAndRefusesACorruptOne() {
    const QString db = tmp_.filePath("calimport.sqlite");
    {
      auto c = Catalog::open(db);
      QVERIFY(c.ok());
      QVERIFY(
          c->importCalibration(calText_, {"CUBE-1", 0, "2026-12-01T08:00:00Z", "cal.json"}).ok());
    }
    CatalogView v;
    v.setOpenFolderWhenDone(false);
    v.openDatabase(db);
    QTRY_VERIFY(v.isOpen() && v.pending() == 0);
    QCOMPARE(v.calibrationsTable()->rowCount(), 1);
    QVERIFY(v.findChild<QPushButton*>("importCalibration")->isEnabled());

    calib::Calibration cal;
    cal.source = "tumble-2.rimu";
    calib::AccCal acc;
    acc.bias_mg = {1, 2, 3};
    cal.board("b2").acc = acc;
    const QString good = tmp_.filePath("good-cal.json");
    {
      QFile f(good);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write(QByteArray::fromStdString(calib::toJson(cal)));
    }
    QSignalSpy status(&v, &CatalogView::status);
    v.importCalibrationFile(good, "CUBE-1");
    QTRY_VERIFY(v.pending() == 0 && v.calibrationsTable()->rowCount() == 2);
    QVERIFY2(v.errorText().isEmpty(), qPrintable(v.errorText()));
    QCOMPARE(v.calibrationsTable()->item(1, 1)->text(), QString("CUBE-1"));
    QCOMPARE(v.calibrationsTable()->item(1, 2)->text(), QString("2"));  // the next version
    QCOMPARE(v.calibrationsTable()->item(1, 7)->text(), QString("tumble-2.rimu"));
    QVERIFY(v.calibrationsTable()->item(1, 6)->text().contains("b2"));
    QVERIFY(!status.isEmpty());
    QVERIFY2(status.last().at(0).toString().contains("cube CUBE-1, version 2"),
             qPrintable(status.last().at(0).toString()));
    QVERIFY(!status.last().at(1).toBool());

    // Corrupt: a latency that is not a number.
    const QString bad = tmp_.filePath("bad-cal.json");
    {
      QFile f(bad);
      QVERIFY(f.open(QIODevice::WriteOnly));
      std::string text = calib::toJson(cal);
      const auto at = text.find("\"b2\"");
      QVERIFY(at != std::string::npos);
      text.insert(at + 4, ", \"latency_ms\": \"soon\"");  // after the id "b2"
      f.write(QByteArray::fromStdString(text));
    }
    status.clear();
    v.importCalibrationFile(bad, "CUBE-1");
    QTRY_VERIFY(v.pending() == 0 && !v.errorText().isEmpty());
    QVERIFY2(v.errorText().startsWith("Calibration not imported: catalog import-calibration: "),
             qPrintable(v.errorText()));
    QVERIFY2(v.errorText().contains("bad-cal.json") && v.errorText().contains("latency_ms"),
             qPrintable(v.errorText()));
    QVERIFY(!v.errorText().contains('\n'));
    int errors = 0;
    for (const auto& s : status) errors += s.at(1).toBool() ? 1 : 0;
    QCOMPARE(errors, 1);
    QCOMPARE(v.calibrationsTable()->rowCount(), 2);  // nothing stored
    // A file that is not there: one line too.
    v.importCalibrationFile(tmp_.filePath("missing.json"), "CUBE-1");
    QTRY_VERIFY(v.pending() == 0 && v.errorText().contains("cannot read"));
  }

  void writesAReportAndCancelsOne() {
    CatalogView v;
    v.setOpenFolderWhenDone(false);
    v.openDatabase(db_);
    QTRY_VERIFY(v.isOpen() && v.pending() == 0);
    v.selectBatch("A");
    QTRY_VERIFY(v.pending() == 0 && v.boardsTable()->rowCount() == 6);
    QSignalSpy done(&v, &CatalogView::reportDone);
    const QString pdf = tmp_.filePath("A.pdf");
    v.generateReport(pdf);
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 60000);
    QVERIFY2(done.at(0).at(0).toBool(), qPrintable(done.at(0).at(1).toString()));
    // Summary + one page per board (no weight table, no temperatures here).
    QVERIFY2(done.at(0).at(1).toString().contains("(7 pages)"),
             qPrintable(done.at(0).at(1).toString()));
    QFile f(pdf);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QCOMPARE(f.read(5), QByteArray("%PDF-"));
    QVERIFY(f.size() > 10000);

    // Cancelled at once: no file, no error line.
    const QString gone = tmp_.filePath("cancelled.pdf");
    v.generateReport(gone);
    auto* progress = v.findChild<QProgressDialog*>("reportProgress");
    QVERIFY(progress);
    auto* cancel = progress->findChild<QPushButton*>();  // what a user clicks
    QVERIFY(cancel);
    cancel->click();
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 2, 60000);
    QVERIFY(!done.at(1).at(0).toBool());
    QCOMPARE(done.at(1).at(1).toString(), QString("Report cancelled."));
    QVERIFY(!QFile::exists(gone));
    QVERIFY(v.errorText().isEmpty());
  }

  void corruptOrNewerDatabaseIsOneError() {
    const QString corrupt = tmp_.filePath("corrupt.sqlite");
    {
      QFile f(corrupt);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write(QByteArray("SQLite format 3\0", 16) + QByteArray(5000, char(0x11)));
    }
    CatalogView v;
    v.openDatabase(db_);
    QTRY_VERIFY(v.isOpen() && v.pending() == 0);
    QCOMPARE(v.batchesTable()->rowCount(), 2);
    QSignalSpy status(&v, &CatalogView::status);
    v.openDatabase(corrupt);
    QTRY_VERIFY(v.pending() == 0);
    QVERIFY(!v.isOpen());
    QVERIFY2(v.errorText().contains("corrupt"), qPrintable(v.errorText()));
    QVERIFY(!v.errorText().contains('\n'));
    QCOMPARE(v.batchesTable()->rowCount(), 0);  // nothing of the previous catalog stays
    int errors = 0;
    for (const auto& s : status) errors += s.at(1).toBool() ? 1 : 0;
    QCOMPARE(errors, 1);
    QVERIFY(!v.findChild<QPushButton*>("generateReport")->isEnabled());

    const QString newer = tmp_.filePath("newer.sqlite");
    { QVERIFY(Catalog::open(newer).ok()); }
    {
      QSqlDatabase db = QSqlDatabase::addDatabase("QSQLITE", "newer");
      db.setDatabaseName(newer);
      QVERIFY(db.open());
      QSqlQuery q(db);
      QVERIFY(q.exec("INSERT INTO schema_version VALUES (99, '2099-01-01T00:00:00Z')"));
      db.close();
    }
    QSqlDatabase::removeDatabase("newer");
    v.openDatabase(newer);
    QTRY_VERIFY(v.pending() == 0);
    QVERIFY(!v.isOpen());
    QVERIFY2(v.errorText().contains("newer than this program"), qPrintable(v.errorText()));
    // A good database again clears the error.
    v.openDatabase(db_);
    QTRY_VERIFY(v.isOpen() && v.pending() == 0);
    QVERIFY(v.errorText().isEmpty());
  }

  // Issue 22: a second bench points the station at the lab's PostgreSQL
  // server and sees the first bench's batch (the "postgresql" fixture's
  // cluster; run as test_catalog_view_postgresql).
  void aSecondBenchSeesTheLabServersBatches() {
    const QString pg = qEnvironmentVariable("RIMU_TEST_PG");
    if (pg.isEmpty()) QSKIP("needs RIMU_TEST_PG (test_catalog_view_postgresql)");
    QVERIFY(rimu::test::pgResetSchema(pg));
    { QVERIFY(Catalog::open(pg).ok()); }  // the owner creates the schema
    QUrl writerUrl(pg), readerUrl(pg);
    writerUrl.setUserName("rimu_writer");
    readerUrl.setUserName("rimu_reader");
    {
      auto bench1 = Catalog::open(writerUrl.toString());
      QVERIFY2(bench1.ok(), bench1.ok() ? "" : bench1.error().message.c_str());
      ImportOptions o;
      o.batch = "LAB-B7";
      o.file = "bench1.json";
      QVERIFY(bench1->importAllan(rimu::test::syntheticAllan(6, 0.2, 5, 2, 3.0), o).ok());
    }
    CatalogView v;
    v.resize(1400, 800);
    v.openDatabase(readerUrl.toString());
    v.show();
    QTRY_VERIFY_WITH_TIMEOUT(v.pending() == 0 && (v.isOpen() || !v.errorText().isEmpty()), 30000);
    QVERIFY2(v.isOpen(), qPrintable(v.errorText()));
    QCOMPARE(v.batchesTable()->rowCount(), 1);
    QCOMPARE(v.batchesTable()->item(0, 0)->text(), QString("LAB-B7"));
    v.selectBatch("LAB-B7");
    QTRY_VERIFY(v.pending() == 0 && v.boardsTable()->rowCount() == 6);
    QVERIFY(rowOf(v.boardsTable(), "LAB-B7-b3") >= 0);
  }
};

QTEST_MAIN(TestCatalogView)
#include "TestCatalogView.moc"
