// SPDX-License-Identifier: GPL-3.0-or-later
#include "station/MountingWizard.h"

#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

#include "session/Session.h"

namespace rimu::station {

class MountingWizard::Tap final : public FrameSink {
 public:
  void onDeviceInfo(const DeviceInfo& i) override {
    std::lock_guard lock(mu);
    check.onDeviceInfo(i);
  }
  void onSensorFrame(const SensorFrame& f) override {
    std::lock_guard lock(mu);
    check.onSensorFrame(f);
  }
  mutable std::mutex mu;
  calib::MountingCheck check;
};

class MountingWizard::StepPage final : public QWizardPage {
 public:
  explicit StepPage(int axis) : axis_(axis) {
    const QString name = QStringLiteral("+%1").arg(QChar('X' + axis));
    setTitle(MountingWizard::tr("Step %1 of 3: turn about %2").arg(axis + 1).arg(name));
    setSubTitle(MountingWizard::tr(
                    "Hold the cube still, then turn it about body %1 by about 90° (right hand: "
                    "thumb along %1, the fingers show the turn) and hold it still again.")
                    .arg(name));
    state_ = new QLabel;
    state_->setObjectName(QStringLiteral("stepState%1").arg(axis));
    QFont f = state_->font();
    f.setPointSizeF(f.pointSizeF() * 1.5);
    state_->setFont(f);
    message_ = new QLabel;
    message_->setObjectName(QStringLiteral("stepMessage%1").arg(axis));
    message_->setWordWrap(true);
    auto* l = new QVBoxLayout(this);
    l->addWidget(state_);
    l->addWidget(message_);
    l->addStretch(1);
  }
  bool isComplete() const override { return done_; }
  void display(const calib::MountingCheck& c) {
    using S = calib::MountingCheck::State;
    const bool done = c.have(axis_);
    QString s;
    if (done) {
      s = MountingWizard::tr("Done: %1° about +%2")
              .arg(c.stepAbout(axis_).angle_deg, 0, 'f', 0)
              .arg(QChar('X' + axis_));
    } else {
      switch (c.state()) {
        case S::NoData:
          s = MountingWizard::tr("Waiting for data from the device…");
          break;
        case S::Settling:
          s = MountingWizard::tr("Hold the cube still…");
          break;
        case S::Ready:
          s = MountingWizard::tr("Still. Turn about +%1 now.").arg(QChar('X' + axis_));
          break;
        case S::Turning: {
          const Eigen::Vector3d t = c.currentTurn_deg();
          s = MountingWizard::tr("Turning: %1° (x %2°, y %3°, z %4°)")
                  .arg(t.norm(), 0, 'f', 0)
                  .arg(t[0], 0, 'f', 0)
                  .arg(t[1], 0, 'f', 0)
                  .arg(t[2], 0, 'f', 0);
          break;
        }
        case S::Finished:
          break;
      }
    }
    state_->setText(s);
    message_->setText(QString::fromStdString(c.message()));
    if (done != done_) {
      done_ = done;
      emit completeChanged();
    }
  }
  QString text() const { return state_->text() + "\n" + message_->text(); }

 private:
  int axis_;
  QLabel* state_;
  QLabel* message_;
  bool done_ = false;
};

MountingWizard::MountingWizard(session::Session* session, QWidget* parent)
    : QWizard(parent), session_(session), tap_(std::make_unique<Tap>()) {
  setObjectName("mountingWizard");
  setWindowTitle(tr("Check mounting and axis signs"));
  setOption(QWizard::NoBackButtonOnLastPage);

  auto* intro = new QWizardPage;
  intro->setTitle(tr("Mounting and axis-sign check"));
  auto* il = new QVBoxLayout(intro);
  auto* text = new QLabel(
      tr("This check turns the cube about body +X, +Y and +Z in turn (body frame: x forward, "
         "y right, z down) and compares every board's gyro, accelerometer and magnetometer "
         "with the mounting the device reports (its faces in DEVICE_INFO).\n\n"
         "Hold the cube still for a second before and after each turn. Turn by about 90° "
         "(at least 45°). The check watches the stream from the moment this window opens: "
         "every turn it finds counts, in any order, also while you read this page; turns "
         "about another axis are ignored and shown.\n\n"
         "On the demo device, start it with --profile turntable: it turns about x, y and z "
         "by itself."));
  text->setWordWrap(true);
  il->addWidget(text);
  setPage(Intro, intro);
  for (int k = 0; k < 3; ++k) {
    steps_[k] = new StepPage(k);
    setPage(StepX + k, steps_[k]);
  }
  auto* result = new QWizardPage;
  result->setTitle(tr("Result"));
  resultLabel_ = new QLabel;
  resultLabel_->setObjectName("mountingResult");
  resultLabel_->setWordWrap(true);
  table_ = new QTableWidget(0, 5);
  table_->setObjectName("mountingTable");
  table_->setHorizontalHeaderLabels(
      {tr("Board"), tr("Verdict"), tr("Gyro"), tr("Accelerometer"), tr("Magnetometer")});
  table_->verticalHeader()->hide();
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  auto* rl = new QVBoxLayout(result);
  rl->addWidget(resultLabel_);
  rl->addWidget(table_, 1);
  setPage(Result, result);
  resize(900, 560);

  // No restart on Next: the turns found since the window opened count (the
  // turntable of the demo turns before anyone presses Next).
  connect(this, &QWizard::currentIdChanged, this, [this](int id) {
    if (id == Result) showResult();
  });
  poll_.setInterval(100);
  connect(&poll_, &QTimer::timeout, this, &MountingWizard::poll);
  poll_.start();
  if (session_) session_->addTap(tap_.get());
}

MountingWizard::~MountingWizard() {
  if (session_) session_->removeTap(tap_.get());
}

FrameSink* MountingWizard::sink() { return tap_.get(); }

calib::MountingCheck MountingWizard::check() const {
  std::lock_guard lock(tap_->mu);
  return tap_->check;
}

QString MountingWizard::stepText(int step) const { return steps_[step]->text(); }

void MountingWizard::poll() {
  const calib::MountingCheck c = check();
  for (int id = currentId(); id >= StepX && id <= StepZ; id = currentId()) {
    StepPage* page = steps_[id - StepX];
    page->display(c);
    if (!page->isComplete()) break;
    next();
  }
}

namespace {
QString matrixText(const Eigen::Matrix3d& m) {
  QString s;
  for (int i = 0; i < 3; ++i)
    s += QStringLiteral("[%1 %2 %3]\n")
             .arg(m(i, 0), 6, 'f', 2)
             .arg(m(i, 1), 6, 'f', 2)
             .arg(m(i, 2), 6, 'f', 2);
  return s.trimmed();
}
}  // namespace

void MountingWizard::showResult() {
  const calib::MountingCheck c = check();
  const auto& v = c.verdicts();
  table_->setRowCount(int(v.size()));
  int bad = 0;
  for (int r = 0; r < int(v.size()); ++r) {
    const calib::BoardVerdict& b = v[size_t(r)];
    if (!b.ok()) ++bad;
    const calib::SensorVerdict* s[3] = {&b.gyr, &b.acc, &b.mag};
    auto* id = new QTableWidgetItem(QString::fromStdString(b.id));
    table_->setItem(r, 0, id);
    auto* verdict = new QTableWidgetItem(QString::fromStdString(b.summary()));
    verdict->setForeground(b.ok() ? QColor(0x10, 0x70, 0x10) : QColor(0xb0, 0, 0));
    table_->setItem(r, 1, verdict);
    for (int k = 0; k < 3; ++k) {
      auto* it = new QTableWidgetItem(QString::fromStdString(s[k]->text));
      it->setToolTip(tr("expected (sensor → body):\n%1\nmeasured:\n%2\nworst angle %3°")
                         .arg(matrixText(s[k]->expected), matrixText(s[k]->measured))
                         .arg(s[k]->residual_deg, 0, 'f', 1));
      it->setForeground(s[k]->ok ? QColor(0x10, 0x70, 0x10)
                                 : s[k]->checked ? QColor(0xb0, 0, 0) : QColor(0x80, 0x80, 0x80));
      table_->setItem(r, 2 + k, it);
    }
  }
  if (v.empty())
    resultLabel_->setText(tr("The check did not finish."));
  else if (bad == 0)
    resultLabel_->setText(tr("Every board matches its mounting (%1 boards). Hover a cell for "
                             "the expected and measured rotation matrices.")
                              .arg(v.size()));
  else
    resultLabel_->setText(tr("%1 of %2 boards do not match their mounting. Hover a cell for the "
                             "expected and measured rotation matrices.")
                              .arg(bad)
                              .arg(v.size()));
}

}  // namespace rimu::station
