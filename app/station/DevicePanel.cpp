// SPDX-License-Identifier: GPL-3.0-or-later
#include "station/DevicePanel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSettings>
#include <QSlider>
#include <QAbstractItemView>
#include <QStackedWidget>
#include <QVBoxLayout>
#include <cmath>

#include "link/SerialSource.h"
#include "model/Cube.h"

namespace rimu::station {

DevicePanel::DevicePanel(QWidget* parent) : QWidget(parent) {
  auto* v = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  form_ = form;
  kind_ = new QComboBox;
  kind_->setObjectName("sourceKind");
  kind_->addItems({tr("Demo device"), tr("Serial port"), tr("Replay file")});
  form->addRow(tr("Source"), kind_);

  pages_ = new QStackedWidget;
  auto* demoPage = new QWidget;
  auto* dv = new QHBoxLayout(demoPage);
  dv->setContentsMargins(0, 0, 0, 0);
  dv->addWidget(new QLabel(tr("The virtual cube, in process; motion:")));
  profile_ = new QComboBox;
  profile_->setObjectName("demoProfile");
  // Characterize on "static": an Allan deviation of a moving cube measures
  // the motion, not the sensors.
  for (const char* p :
       {QT_TR_NOOP("static"), QT_TR_NOOP("turntable"), QT_TR_NOOP("tumble"), QT_TR_NOOP("flight")})
    profile_->addItem(tr(p), QString::fromLatin1(p));
  profile_->setCurrentIndex(3);
  profile_->setToolTip(
      tr("Motion of the demo cube: static for characterization, flight to watch it move"));
  dv->addWidget(profile_, 1);
  pages_->addWidget(demoPage);
  auto* serialPage = new QWidget;
  auto* sv = new QVBoxLayout(serialPage);
  sv->setContentsMargins(0, 0, 0, 0);
  auto* sh = new QHBoxLayout;
  sv->addLayout(sh);
  port_ = new QComboBox;
  port_->setObjectName("port");
  port_->setEditable(true);  // pseudo-terminals are not listed: type the path
  port_->setInsertPolicy(QComboBox::NoInsert);
  port_->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
  port_->setToolTip(tr("Pick a port or type a path (e.g. a pty link from rimu simulate --pty)"));
  auto* refresh = new QPushButton(tr("Refresh"));
  connect(refresh, &QPushButton::clicked, this, &DevicePanel::refreshPorts);
  sh->addWidget(port_);
  sh->addWidget(refresh);
  reconnect_ = new QCheckBox(tr("Reconnect when the device comes back"));
  reconnect_->setObjectName("reconnect");
  reconnect_->setChecked(true);
  sv->addWidget(reconnect_);
  pages_->addWidget(serialPage);
  auto* replayPage = new QWidget;
  auto* rh = new QHBoxLayout(replayPage);
  rh->setContentsMargins(0, 0, 0, 0);
  replay_ = new QLineEdit;
  replay_->setObjectName("replayPath");
  replay_->setPlaceholderText(tr("RIMU recording (.bin)"));
  auto* browse = new QPushButton(tr("Browse..."));
  connect(browse, &QPushButton::clicked, this, [this] {
    const QString f =
        QFileDialog::getOpenFileName(this, tr("Replay a recording"), replay_->text(),
                                     tr("RIMU recordings (*.bin *.rimu);;All files (*)"));
    if (!f.isEmpty()) replay_->setText(f);
  });
  rh->addWidget(replay_);
  rh->addWidget(browse);
  pages_->addWidget(replayPage);
  form->addRow(QString(), pages_);
  connect(kind_, &QComboBox::currentIndexChanged, pages_, &QStackedWidget::setCurrentIndex);

  speed_ = new QDoubleSpinBox;
  speed_->setObjectName("speed");
  speed_->setRange(0.1, 1000);
  speed_->setDecimals(1);
  speed_->setValue(1);
  speed_->setSuffix(QStringLiteral(" x"));
  form->addRow(tr("Speed"), speed_);
  v->addLayout(form);

  connect_ = new QPushButton(tr("Connect"));
  connect_->setObjectName("connect");
  connect(connect_, &QPushButton::clicked, this, [this] {
    if (connected_)
      emit disconnectRequested();
    else
      emit connectRequested(spec());
  });
  v->addWidget(connect_);

  // Replay controls: shown while a recording plays.
  replayBox_ = new QWidget;
  replayBox_->setObjectName("replayControls");
  auto* rv = new QVBoxLayout(replayBox_);
  rv->setContentsMargins(0, 0, 0, 0);
  auto* rrow = new QHBoxLayout;
  playPause_ = new QPushButton(tr("Pause"));
  playPause_->setObjectName("replayPlayPause");
  connect(playPause_, &QPushButton::clicked, this, [this] {
    if (replayPaused_)
      emit replayPlayRequested();
    else
      emit replayPauseRequested();
  });
  replaySpeed_ = new QComboBox;
  replaySpeed_->setObjectName("replaySpeed");
  for (double x : replaySpeeds())
    replaySpeed_->addItem(x > 0 ? QStringLiteral("%1 x").arg(x) : tr("as fast as possible"), x);
  replaySpeed_->setCurrentIndex(2);  // 1 x
  connect(replaySpeed_, &QComboBox::activated, this, [this](int i) {
    const double x = replaySpeed_->itemData(i).toDouble();
    // One speed: the spin box (hidden while the replay controls show) keeps
    // the choice for the next connect.
    if (x > 0) speed_->setValue(x);
    emit replaySpeedRequested(x);
  });
  rrow->addWidget(playPause_);
  rrow->addWidget(new QLabel(tr("Speed")));
  rrow->addWidget(replaySpeed_, 1);
  rv->addLayout(rrow);
  seek_ = new QSlider(Qt::Horizontal);
  seek_->setObjectName("replaySeek");
  seek_->setRange(0, 1000);
  seek_->setToolTip(tr("Drag to seek (device time)"));
  connect(seek_, &QSlider::sliderReleased, this, [this] {
    if (replayEnd_s_ > replayStart_s_)
      emit replaySeekRequested(replayStart_s_ +
                               (replayEnd_s_ - replayStart_s_) * seek_->value() / 1000.0);
  });
  rv->addWidget(seek_);
  position_ = new QLabel(QStringLiteral("-"));
  position_->setObjectName("replayPosition");
  rv->addWidget(position_);
  replayBox_->setVisible(false);
  v->addWidget(replayBox_);

  auto* info = new QFormLayout;
  auto label = [&](const char* name) {
    auto* l = new QLabel(QStringLiteral("-"));
    l->setObjectName(name);
    l->setTextInteractionFlags(Qt::TextSelectableByMouse);
    l->setWordWrap(true);
    return l;
  };
  info->addRow(tr("State"), state_ = label("state"));
  info->addRow(tr("Firmware"), firmware_ = label("firmware"));
  info->addRow(tr("Device"), serial_ = label("deviceSerial"));
  info->addRow(tr("Boards"), boards_ = label("boards"));
  info->addRow(tr("Rate"), rate_ = label("rate"));
  info->addRow(tr("References"), refs_ = label("references"));
  info->addRow(tr("Fusion"), fusion_ = label("fusion"));
  info->addRow(tr("Calibration"), calibration_ = label("calibration"));
  v->addLayout(info);
  v->addStretch(1);
  refreshPorts();
}

QString DevicePanel::stateText(int state) {
  switch (state) {
    case session::HealthSnapshot::Idle:
      return tr("idle");
    case session::HealthSnapshot::Connecting:
      return tr("connecting");
    case session::HealthSnapshot::Streaming:
      return tr("streaming");
    case session::HealthSnapshot::Finished:
      return tr("finished");
    case session::HealthSnapshot::Failed:
      return tr("failed");
  }
  return QStringLiteral("?");
}

void DevicePanel::refreshPorts() {
  const QString typed = port_->currentText();
  port_->clear();
  for (const link::PortEntry& p : link::listPorts()) port_->addItem(p.label, p.path);
  port_->setEditText(typed);
}

link::SourceSpec DevicePanel::spec() const {
  link::SourceSpec s;
  s.kind = link::SourceSpec::Kind(kind_->currentIndex());
  if (s.kind == link::SourceSpec::Serial) {
    // A listed port carries its path as data; a typed text is the path.
    const int i = port_->findText(port_->currentText());
    s.path = i >= 0 ? port_->itemData(i).toString() : port_->currentText().trimmed();
  } else if (s.kind == link::SourceSpec::Replay) {
    s.path = replay_->text().trimmed();
  }
  s.speed = speed_->value();
  s.reconnect = reconnect_->isChecked();
  s.profile = profile_->currentData().toString();
  return s;
}

void DevicePanel::setSpec(const link::SourceSpec& s) {
  kind_->setCurrentIndex(int(s.kind));
  if (s.kind == link::SourceSpec::Serial) {
    port_->setEditText(s.path);
    reconnect_->setChecked(s.reconnect);
  }
  if (s.kind == link::SourceSpec::Replay) replay_->setText(s.path);
  speed_->setValue(s.speed);
  if (const int i = profile_->findData(s.profile); i >= 0) profile_->setCurrentIndex(i);
}

void DevicePanel::showHealth(const session::HealthSnapshot& h) {
  const bool active = h.state == session::HealthSnapshot::Connecting ||
                      h.state == session::HealthSnapshot::Streaming;
  if (active != connected_) {
    connected_ = active;
    connect_->setText(active ? tr("Disconnect") : tr("Connect"));
    kind_->setEnabled(!active);
    pages_->setEnabled(!active);
  }
  state_->setText(stateText(h.state) +
                  (h.source.isEmpty() ? QString() : QStringLiteral(": ") + h.source));
  const QString weights = h.weights.isEmpty() ? tr("equal weights (no table yet)") : h.weights;
  fusion_->setText(h.fusion_error.isEmpty() ? weights
                                            : weights + QStringLiteral(" — ") + h.fusion_error);
  if (h.calibration.isEmpty()) {
    calibration_->setText(tr("none"));
    calibration_->setToolTip({});
  } else if (h.calibration_delay_s > 0) {
    // The latency shift holds the stream by the largest board latency.
    const double ms = h.calibration_delay_s * 1e3;
    calibration_->setText(tr("%1, %2 boards, latencies applied: live data %3 ms behind")
                              .arg(h.calibration)
                              .arg(h.calibrated_boards)
                              .arg(ms, 0, 'f', 1));
    calibration_->setToolTip(
        tr("Each board is shifted by its calibrated latency; the live view, the fused channels "
           "and every view lag the device by the largest latency, %1 ms.")
            .arg(ms, 0, 'f', 1));
  } else {
    calibration_->setText(tr("%1, %2 boards").arg(h.calibration).arg(h.calibrated_boards));
    calibration_->setToolTip({});
  }
  showReplay(h);
  if (!h.have_info) {
    if (infoSeq_ != ~0u) {
      for (QLabel* l : {firmware_, serial_, boards_, rate_, refs_}) l->setText(QStringLiteral("-"));
      infoSeq_ = ~0u;
    }
    return;
  }
  if (h.info.seq == infoSeq_) return;
  infoSeq_ = h.info.seq;
  const DeviceInfo& i = h.info;
  firmware_->setText(QStringLiteral("%1.%2.%3 (%4)")
                         .arg(i.fw_major)
                         .arg(i.fw_minor)
                         .arg(i.fw_patch)
                         .arg(QString::fromStdString(i.fw_build)));
  serial_->setText(QString::fromStdString(i.device_serial));
  QStringList b;
  for (size_t k = 0; k < i.boards.size(); ++k) {
    const std::string face = model::faceName(i.boards[k].face);
    b << QStringLiteral("b%1 %2 %3")
             .arg(k + 1)
             .arg(face.empty() ? QStringLiteral("?") : QString::fromStdString(face))
             .arg(QString::fromStdString(i.boards[k].serial));
  }
  boards_->setText(QStringLiteral("%1: ").arg(i.boards.size()) + b.join(QStringLiteral(", ")));
  rate_->setText(tr("%1 Hz%2").arg(i.rate_hz).arg(
      (i.flags & RIMU_INFO_STREAMING) ? QString() : tr(", stopped")));
  QStringList refs;
  if (i.hasStim()) refs << tr("STIM300 (acc %1 g)").arg(i.stim_acc_range_g);
  if (i.hasAhrs()) refs << tr("AHRS %1 Hz").arg(i.ahrs_rate_hz);
  refs_->setText(refs.isEmpty() ? tr("none") : refs.join(QStringLiteral(", ")));
}

const std::vector<double>& DevicePanel::replaySpeeds() {
  static const std::vector<double> x{0.25, 0.5, 1, 2, 5, 10, 25, 50, 100, 0};
  return x;
}

void DevicePanel::showReplay(const session::HealthSnapshot& h) {
  // Finished: the end of the file, still seekable; Play starts it again.
  const bool atEnd = h.state == session::HealthSnapshot::Finished;
  const bool on = h.replay && (h.state == session::HealthSnapshot::Streaming ||
                               h.state == session::HealthSnapshot::Connecting || atEnd);
  replayBox_->setVisible(on);
  // While a replay plays its own speed box rules; the form's Speed row would
  // say something else.
  form_->setRowVisible(speed_, !on);
  if (!on) return;
  replayPaused_ = h.replay_paused || atEnd;
  playPause_->setText(atEnd ? tr("Play again") : h.replay_paused ? tr("Play") : tr("Pause"));
  playPause_->setToolTip(atEnd ? tr("The end of the file: play it again from the beginning, or "
                                    "drag the slider to seek")
                               : QString());
  replayStart_s_ = std::isfinite(h.replay_start_s) ? h.replay_start_s : 0;
  replayEnd_s_ = std::isfinite(h.replay_end_s) ? h.replay_end_s : replayStart_s_;
  const double span = replayEnd_s_ - replayStart_s_;
  if (!seek_->isSliderDown() && span > 0 && std::isfinite(h.device_t_s))
    seek_->setValue(int(std::lround(1000.0 * (h.device_t_s - replayStart_s_) / span)));
  position_->setText(
      (atEnd ? tr("%1 s of %2 s (device time), end of file") : tr("%1 s of %2 s (device time)"))
          .arg(std::isfinite(h.device_t_s) ? h.device_t_s : replayStart_s_, 0, 'f', 1)
          .arg(replayEnd_s_, 0, 'f', 1));
  const double x = h.replay_speed > 0 && std::isfinite(h.replay_speed) ? h.replay_speed : 0;
  if (!replaySpeed_->view()->isVisible())
    if (const int i = replaySpeed_->findData(x); i >= 0) replaySpeed_->setCurrentIndex(i);
}

void DevicePanel::save(QSettings& s) const {
  s.setValue("device/kind", kind_->currentIndex());
  s.setValue("device/port", port_->currentText());
  s.setValue("device/replay", replay_->text());
  s.setValue("device/speed", speed_->value());
  s.setValue("device/reconnect", reconnect_->isChecked());
  s.setValue("device/profile", profile_->currentData().toString());
}

void DevicePanel::restore(QSettings& s) {
  kind_->setCurrentIndex(std::clamp(s.value("device/kind", 0).toInt(), 0, 2));
  port_->setEditText(s.value("device/port").toString());
  replay_->setText(s.value("device/replay").toString());
  speed_->setValue(s.value("device/speed", 1.0).toDouble());
  reconnect_->setChecked(s.value("device/reconnect", true).toBool());
  if (const int i = profile_->findData(s.value("device/profile", "flight").toString()); i >= 0)
    profile_->setCurrentIndex(i);
}

}  // namespace rimu::station
