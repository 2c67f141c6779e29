// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The built-in demo device: core's VirtualDevice (the virtual cube) in
// process, paced at real time x speed on the pipeline thread. Commands
// written to it are answered as the firmware would.
#include <QElapsedTimer>
#include <QTimer>
#include <memory>
#include <vector>

#include "link/Source.h"

namespace rimu::sim {
class VirtualDevice;
}

namespace rimu::link {

class DemoSource final : public Source {
  Q_OBJECT
 public:
  explicit DemoSource(const SourceSpec& spec, QObject* parent = nullptr);
  ~DemoSource() override;
  void open() override;
  void close() override;
  QString describe() const override;
  void write(const QByteArray& bytes) override;

 private:
  void tick();
  SourceSpec spec_;
  std::unique_ptr<sim::VirtualDevice> dev_;
  QTimer timer_;
  QElapsedTimer clock_;
  std::vector<uint8_t> buf_;
};

}  // namespace rimu::link
