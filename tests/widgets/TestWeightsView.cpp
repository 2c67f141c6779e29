// SPDX-License-Identifier: GPL-3.0-or-later
// The weights view over a known noise set: every method computed with its
// predicted fused noise, editing with undo/redo and normalise, validity,
// the difference against a file, save in every format (read back by core),
// and the upload request / result.
#include <QFile>
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>
#include <cmath>

#include "fusion/WeightFiles.h"
#include "weights/WeightsView.h"

using namespace rimu;
using namespace rimu::widgets;
using fusion::Method;
using fusion::Sensor;

namespace {
// Board i has N = (i + 1) * 1e-4 and B = 1e-5 on gyro and accelerometer.
fusion::NoiseSet noiseSet(int boards) {
  fusion::NoiseSet n;
  n.source = "test";
  n.rate_hz = 125;
  n.present = {true, true, false};
  for (int b = 0; b < boards; ++b) {
    fusion::BoardSensorNoise bs;
    bs.id = "b" + std::to_string(b + 1);
    for (int s = 0; s < 2; ++s)
      for (int a = 0; a < 3; ++a) {
        bs.axes[size_t(s)][size_t(a)].N = (b + 1) * 1e-4;
        bs.axes[size_t(s)][size_t(a)].B = 1e-5;
        bs.axes[size_t(s)][size_t(a)].K = 1e-6;
      }
    n.boards.push_back(bs);
  }
  return n;
}

std::string readAll(const QString& path) {
  QFile f(path);
  f.open(QIODevice::ReadOnly);
  const QByteArray b = f.readAll();
  return std::string(b.constData(), size_t(b.size()));
}
}  // namespace

class TestWeightsView : public QObject {
  Q_OBJECT
 private slots:
  void computesEveryMethodWithItsPrediction() {
    WeightsView v;
    v.setNoise(noiseSet(6), fusion::Mounting::defaultCube(6));
    QVERIFY(v.hasTable());
    QCOMPARE(v.method(), Method::InverseVariance);
    QTableWidget* g = v.weightTable();
    QCOMPARE(g->rowCount(), 7);  // six boards and the sum
    // Inverse variance: w_i ~ 1/N_i^2, so b1 gets the most.
    const double w1 = g->item(0, 0)->data(Qt::EditRole).toDouble();
    const double w6 = g->item(5, 0)->data(Qt::EditRole).toDouble();
    QVERIFY(std::abs(w1 / w6 - 36) < 1e-6);
    QCOMPARE(g->item(6, 0)->text(), QString("1.000000"));
    QVERIFY(v.valid());
    // Predicted fused N per method: inverse variance <= paper <= equal.
    QTableWidget* m = v.methodTable();
    const double iv = m->item(1, 0)->text().toDouble(), eq = m->item(2, 0)->text().toDouble();
    const double paper = m->item(0, 0)->text().toDouble();
    QVERIFY(iv > 0 && iv <= paper + 1e-12 && paper <= eq + 1e-12);
    // Inverse variance: N_fused = (sum N_i^-2)^-1/2, shown in deg/sqrt(h).
    double s = 0;
    for (int i = 1; i <= 6; ++i) s += 1.0 / (i * 1e-4 * i * 1e-4);
    QVERIFY2(std::abs(iv / (std::sqrt(1 / s) * 60 * 180 / M_PI) - 1) < 1e-3,
             qPrintable(m->item(1, 0)->text()));
    QVERIFY(m->horizontalHeaderItem(0)->text().contains("deg/sqrt(h)"));
    v.setMethod(Method::Equal);
    QVERIFY(std::abs(g->item(3, 4)->data(Qt::EditRole).toDouble() - 1.0 / 6) < 1e-12);
  }

  void refusesAMethodWithoutItsInputs() {
    fusion::NoiseSet n = noiseSet(3);
    for (auto& b : n.boards)
      for (auto& s : b.axes)
        for (auto& a : s) {
          a.B.reset();
          a.B_why = "flicker floor not reached";
        }
    WeightsView v;
    v.setMethod(Method::Paper);
    v.setNoise(n, fusion::Mounting::defaultCube(3));
    QVERIFY(v.predictionText(Method::Paper).contains("not determined") ||
            v.predictionText(Method::Paper).contains("B"));
    QVERIFY(v.method() != Method::Paper);  // fell back to a method that works
    QVERIFY(!v.predictionText(Method::InverseVariance).isEmpty());
  }

  void editsUndoRedoAndNormalise() {
    WeightsView v;
    v.setNoise(noiseSet(4), fusion::Mounting::defaultCube(4));
    v.setMethod(Method::Equal);
    QTableWidget* g = v.weightTable();
    // A user types into a cell: the axis no longer sums to 1.
    g->item(0, 0)->setData(Qt::EditRole, 0.5);
    QCOMPARE(v.table().weights[0][0][0], 0.5);
    QCOMPARE(v.undoStack()->count(), 1);
    QString why;
    QVERIFY(!v.valid(&why));
    QVERIFY2(why.contains("sum"), qPrintable(why));
    QVERIFY(!v.findChild<QPushButton*>("upload")->isEnabled());
    QCOMPARE(g->item(4, 0)->text(), QString("1.250000"));
    v.undoStack()->undo();
    QCOMPARE(v.table().weights[0][0][0], 0.25);
    QVERIFY(v.valid());
    v.undoStack()->redo();
    QCOMPARE(v.table().weights[0][0][0], 0.5);
    v.normalize();
    QVERIFY(std::abs(v.table().weights[0][0][0] - 0.4) < 1e-12);
    QVERIFY(v.valid());
    QCOMPARE(v.undoStack()->count(), 2);
    v.undoStack()->undo();
    QCOMPARE(v.table().weights[0][0][0], 0.5);
    QVERIFY(!v.editWeight(Sensor::Gyr, 9, 0, 0.1));  // no such board
  }

  // Issue #17 item 10: a user selects a bad board's row and presses "Exclude board": its
  // weights become 0, the others are renormalised, the table stays valid (and uploadable,
  // blob included), and Undo brings it back.
  void excludesTheSelectedBoard() {
    WeightsView v;
    v.resize(900, 700);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    v.setNoise(noiseSet(6), fusion::Mounting::defaultCube(6));
    QTableWidget* g = v.weightTable();
    auto* exclude = v.findChild<QPushButton*>("exclude");
    QVERIFY(exclude && exclude->isEnabled());
    const double before = v.table().weights[0][0][0];
    // Click a cell of b5's row, then the button.
    QTest::mouseClick(g->viewport(), Qt::LeftButton, {},
                      g->visualItemRect(g->item(4, 2)).center());
    QCOMPARE(g->currentRow(), 4);
    QTest::mouseClick(exclude, Qt::LeftButton);
    QCOMPARE(v.table().excluded, std::vector<std::string>{"b5"});
    for (int s = 0; s < 3; ++s)
      for (int a = 0; a < 3; ++a) QCOMPARE(v.table().weights[size_t(s)][4][size_t(a)], 0.0);
    QVERIFY(v.table().weights[0][0][0] > before);  // renormalised over five boards
    QCOMPARE(g->item(6, 0)->text(), QString("1.000000"));
    QCOMPARE(g->item(4, 0)->data(Qt::EditRole).toDouble(), 0.0);
    QCOMPARE(g->verticalHeaderItem(4)->text(), QString("b5 (excluded)"));
    QVERIFY(v.valid());
    QVERIFY2(v.findChild<QLabel*>("status")->text().contains("excluded: b5"),
             qPrintable(v.findChild<QLabel*>("status")->text()));
    QVERIFY(v.findChild<QPushButton*>("upload")->isEnabled());
    auto b = v.blob();
    QVERIFY(b);
    auto back = fusion::parseBlob(b->data(), b->size());
    QVERIFY(back && back->excluded == std::vector<std::string>{"b5"});
    // The same board again: refused with the reason.
    QTest::mouseClick(exclude, Qt::LeftButton);
    QVERIFY(v.findChild<QLabel*>("status")->text().contains("b5 is excluded already"));
    // Undo restores it.
    v.findChild<QPushButton*>("undo")->click();
    QVERIFY(v.table().excluded.empty());
    QCOMPARE(v.table().weights[0][0][0], before);
    QCOMPARE(g->verticalHeaderItem(4)->text(), QString("b5"));
  }

  void undoAndRedoFromTheKeyboard() {
    WeightsView v;
    v.resize(900, 700);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    v.setNoise(noiseSet(4), fusion::Mounting::defaultCube(4));
    v.setMethod(Method::Equal);
    QVERIFY(v.editWeight(Sensor::Gyr, 0, 0, 0.5));
    v.weightTable()->setFocus();
    QTest::keyClick(v.weightTable(), Qt::Key_Z, Qt::ControlModifier);  // Ctrl+Z
    QCOMPARE(v.table().weights[0][0][0], 0.25);
    QTest::keyClick(v.weightTable(), Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    QCOMPARE(v.table().weights[0][0][0], 0.5);
    QTest::keyClick(v.weightTable(), Qt::Key_Z, Qt::ControlModifier);
    QTest::keyClick(v.weightTable(), Qt::Key_Y, Qt::ControlModifier);  // Ctrl+Y redoes too
    QCOMPARE(v.table().weights[0][0][0], 0.5);
    QCOMPARE(v.findChild<QPushButton*>("save")->shortcut(), QKeySequence(QKeySequence::Save));
  }

  void savesEveryFormatAndDiffsAgainstAFile() {
    WeightsView v;
    v.setNoise(noiseSet(6), fusion::Mounting::defaultCube(6));
    QTemporaryDir dir;
    QString error;
    QVERIFY2(v.saveTo(dir.filePath("w.json"), fusion::WeightFormat::Json, &error),
             qPrintable(error));
    QVERIFY(v.saveTo(dir.filePath("w.h"), fusion::WeightFormat::CHeader, &error));
    QVERIFY(v.saveTo(dir.filePath("w.bin"), fusion::WeightFormat::Blob, &error));
    QVERIFY2(v.saveTo(dir.filePath("w.yaml"), fusion::WeightFormat::Kalibr, &error),
             qPrintable(error));
    auto json = fusion::parseWeightsJson(readAll(dir.filePath("w.json")));
    QVERIFY(json);
    QCOMPARE(json->weights, v.table().weights);
    QVERIFY(fusion::parseCHeader(readAll(dir.filePath("w.h"))));
    const std::string blob = readAll(dir.filePath("w.bin"));
    QCOMPARE(blob.size(), fusion::blobSize(6));
    QVERIFY(fusion::parseKalibrYaml(readAll(dir.filePath("w.yaml"))));
    QVERIFY(!v.saveTo("/nonexistent/w.json", fusion::WeightFormat::Json, &error));
    QVERIFY(error.contains("/nonexistent/w.json"));

    // Compare with the saved equal-weights table after switching method.
    v.setMethod(Method::Equal);
    QVERIFY(v.saveTo(dir.filePath("equal.json"), fusion::WeightFormat::Json, &error));
    v.setMethod(Method::InverseVariance);
    QVERIFY2(v.loadReference(dir.filePath("equal.json"), &error), qPrintable(error));
    const double d = v.maxDifference();
    QVERIFY(std::abs(d - std::abs(v.table().weights[0][0][0] - 1.0 / 6)) < 1e-9);
    QCOMPARE(v.differenceTable()->rowCount(), 6);
    QVERIFY(v.findChild<QLabel*>("diffLabel")->text().contains("equal.json"));
    // A corrupt file: one clear message, nothing changes.
    QFile bad(dir.filePath("bad.json"));
    bad.open(QIODevice::WriteOnly);
    bad.write("{\"schema_version\": 1, \"weights\": ");
    bad.close();
    QVERIFY(!v.loadReference(dir.filePath("bad.json"), &error));
    QVERIFY2(error.contains("bad.json"), qPrintable(error));
    QCOMPARE(v.maxDifference(), d);
  }

  // "Open…": a saved file in any format becomes the table (edits cleared);
  // a corrupt or missing file is one message naming it, the table kept.
  void opensAWeightFileAsTheTable() {
    WeightsView source;
    source.setNoise(noiseSet(6), fusion::Mounting::defaultCube(6));
    QTemporaryDir dir;
    QString error;
    QVERIFY(source.saveTo(dir.filePath("w.bin"), fusion::WeightFormat::Blob, &error));
    QVERIFY(source.saveTo(dir.filePath("w.h"), fusion::WeightFormat::CHeader, &error));
    WeightsView v;
    QVERIFY(!v.hasTable());
    QVERIFY2(v.openTable(dir.filePath("w.bin"), &error), qPrintable(error));
    QVERIFY(v.hasTable());
    QCOMPARE(int(v.table().boards()), 6);
    QVERIFY(std::abs(v.table().weights[0][2][1] - source.table().weights[0][2][1]) < 1e-6);
    QVERIFY2(v.noteText().contains("Opened w.bin: 6 boards"), qPrintable(v.noteText()));
    QVERIFY(v.valid());
    QVERIFY(v.editWeight(fusion::Sensor::Gyr, 0, 0, 0.3));
    QVERIFY(v.undoStack()->canUndo());
    QVERIFY2(v.openTable(dir.filePath("w.h"), &error), qPrintable(error));
    QVERIFY(!v.undoStack()->canUndo());  // a new table, no edits to undo
    const auto kept = v.table().weights;
    QFile bad(dir.filePath("bad.bin"));
    QVERIFY(bad.open(QIODevice::WriteOnly));
    bad.write("RIMW\x01garbage");
    bad.close();
    QVERIFY(!v.openTable(dir.filePath("bad.bin"), &error));
    QVERIFY2(error.startsWith(dir.filePath("bad.bin") + ": "), qPrintable(error));
    QVERIFY(!v.openTable(dir.filePath("missing.json"), &error));
    QVERIFY2(error.contains("missing.json"), qPrintable(error));
    QVERIFY(v.table().weights == kept);
  }

  void uploadIsRequestedWithTheBlob() {
    WeightsView v;
    v.setNoise(noiseSet(6), fusion::Mounting::defaultCube(6));
    QSignalSpy spy(&v, &WeightsView::uploadRequested);
    v.findChild<QPushButton*>("upload")->click();
    QCOMPARE(spy.count(), 1);
    const QByteArray blob = spy.at(0).at(0).toByteArray();
    auto back =
        fusion::parseBlob(reinterpret_cast<const uint8_t*>(blob.constData()), size_t(blob.size()));
    QVERIFY(back);
    QVERIFY(std::abs(back->weights[0][0][0] - v.table().weights[0][0][0]) < 1e-6);
    v.showUploadResult(true, "CRC 0x1234 read back");
    QVERIFY(v.uploadText().contains("verified"));
    v.showUploadResult(false, "timed out");
    QVERIFY(v.uploadText().contains("failed") && v.uploadText().contains("timed out"));
  }
};

QTEST_MAIN(TestWeightsView)
#include "TestWeightsView.moc"
