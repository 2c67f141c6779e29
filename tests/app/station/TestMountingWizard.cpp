// SPDX-License-Identifier: GPL-3.0-or-later
// Tools > Check mounting: the wizard driven by the simulated turntable (turns
// about body x, then y, then z): on the default cube every board is OK; with
// one board mounted turned on its face that board is named and the others
// stay OK. The wizard moves through its steps by itself.
#include <QAbstractButton>
#include <QLabel>
#include <cmath>
#include <QTableWidget>
#include <QTest>

#include "SimFeed.h"
#include "station/MountingWizard.h"

using namespace rimu;
using station::MountingWizard;

namespace {

// The turntable turns about +X, +Y and +Z (and back, and faster) while the
// wizard is open. nextAfter: how many axes the check has found when the user
// presses Next on the intro page: 0 at once, 1 after the +X turn, 3 only
// once the turntable has done everything (the documented demo: `--tool
// mounting` opens the wizard while the turntable already turns, issue 17
// item 14: the turns made before Next count).
void drive(MountingWizard& w, const sim::SimConfig& cfg, int nextAfter) {
  w.show();
  QVERIFY(QTest::qWaitForWindowExposed(&w));
  QCOMPARE(w.currentId(), int(MountingWizard::Intro));
  QAbstractButton* next = w.button(QWizard::NextButton);
  bool pressed = false, sawIgnored = false;
  auto press = [&] {
    QTest::mouseClick(next, Qt::LeftButton);
    pressed = true;
    QCOMPARE(w.currentId(), int(MountingWizard::StepX));
  };
  if (nextAfter == 0) {
    press();
    QVERIFY(!w.currentPage()->isComplete());  // the +X page waits for its turn
  }
  const Status st = test::feedSimulation(
      cfg, "turntable", *w.sink(),
      [&w] { return w.check().state() == calib::MountingCheck::State::Finished; },
      [&] {
        QCoreApplication::processEvents();
        w.poll();
        if (!pressed && w.check().found() >= nextAfter && nextAfter < 3) press();
        if (w.currentId() == MountingWizard::StepY && w.stepText(1).contains("about -X ignored"))
          sawIgnored = true;
      });
  QVERIFY2(st, st ? "" : st.error().message.c_str());
  if (nextAfter < 3) {
    QTRY_COMPARE(w.currentId(), int(MountingWizard::Result));
    QVERIFY(sawIgnored);  // the turntable turns back about x before y: shown, not counted
  } else {
    // Everything happened on the intro page; Next goes straight to the result.
    QCOMPARE(w.currentId(), int(MountingWizard::Intro));
    press();
    w.poll();
    QCOMPARE(w.currentId(), int(MountingWizard::Result));
  }
  // ~110 deg about +X: the first +10 deg/s plateau of 10 s and its ramps.
  const QString done = w.stepText(0);
  QVERIFY2(done.startsWith("Done: ") && done.contains("about +X"), qPrintable(done));
  QVERIFY(std::abs(w.check().stepAbout(0).angle_deg - 110) < 5);
  for (int k = 0; k < 3; ++k) QVERIFY(w.check().have(k));
}

QString cell(MountingWizard& w, int row, int col) {
  auto* it = w.resultTable()->item(row, col);
  return it ? it->text() : QString();
}

}  // namespace

class TestMountingWizard : public QObject {
  Q_OBJECT
 private slots:
  void defaultCubePasses() {
    MountingWizard w(nullptr);
    drive(w, sim::defaultConfig(), 1);
    QCOMPARE(w.resultTable()->rowCount(), 6);
    for (int r = 0; r < 6; ++r) {
      QCOMPARE(cell(w, r, 0), QString("b%1").arg(r + 1));
      QCOMPARE(cell(w, r, 1), QString("OK"));
      for (int c = 2; c < 5; ++c) QCOMPARE(cell(w, r, c), QString("OK"));
    }
    QVERIFY(w.findChild<QLabel*>("mountingResult")->text().startsWith("Every board matches"));
    // The tooltip carries the measured matrix.
    QVERIFY(w.resultTable()->item(0, 2)->toolTip().contains("measured"));
  }

  // The documented demo: the turntable turns before Next is pressed.
  void turnsBeforeNextCount() {
    MountingWizard w(nullptr);
    drive(w, sim::defaultConfig(), 3);
    QCOMPARE(w.resultTable()->rowCount(), 6);
    for (int r = 0; r < 6; ++r) QCOMPARE(cell(w, r, 1), QString("OK"));
  }

  void turnedBoardIsNamed() {
    MountingWizard w(nullptr);
    drive(w, test::turnedBoardConfig(2), 0);
    QCOMPARE(w.resultTable()->rowCount(), 6);
    QCOMPARE(cell(w, 2, 0), QString("b3"));
    QVERIFY2(cell(w, 2, 1).startsWith("gyro, accelerometer: turned 180 deg about z"),
             qPrintable(cell(w, 2, 1)));
    QCOMPARE(cell(w, 2, 2), QString("turned 180 deg about z"));
    QCOMPARE(cell(w, 2, 4),
             QString("magnetometer axes not the LSM303AGR's expected mapping: turned 180 deg "
                     "about z"));
    for (int r : {0, 1, 3, 4, 5}) QCOMPARE(cell(w, r, 1), QString("OK"));
    QVERIFY(w.findChild<QLabel*>("mountingResult")->text().startsWith("1 of 6 boards"));
  }
};

QTEST_MAIN(TestMountingWizard)
#include "TestMountingWizard.moc"
