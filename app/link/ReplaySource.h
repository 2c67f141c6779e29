// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A RIMU recording (rimu simulate --out, the recorder, the microSD log)
// played back at x speed on its own device time: bytes are read ahead only
// while the decoded time is behind first_time + elapsed * speed.
#include <QElapsedTimer>
#include <QFile>
#include <QTimer>
#include <cmath>
#include <limits>

#include "link/Source.h"

namespace rimu::link {

class ReplaySource final : public Source {
  Q_OBJECT
 public:
  explicit ReplaySource(const SourceSpec& spec, QObject* parent = nullptr);
  void open() override;
  void close() override;
  QString describe() const override;

 private:
  void tick();
  SourceSpec spec_;
  QFile file_;
  QTimer timer_;
  QElapsedTimer clock_;
  double t0_s_ = std::numeric_limits<double>::quiet_NaN();  // device time of the first frame
};

}  // namespace rimu::link
