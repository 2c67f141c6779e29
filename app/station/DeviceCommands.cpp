// SPDX-License-Identifier: GPL-3.0-or-later
#include "station/DeviceCommands.h"

#include <QPointer>

#include "session/Session.h"
#include "station/Log.h"

namespace rimu::station {

// Pipeline thread: ACKs are copied to the UI thread.
class DeviceCommands::Tap final : public FrameSink {
 public:
  explicit Tap(DeviceCommands* owner) : owner_(owner) {}
  void onAck(const Ack& a) override {
    QMetaObject::invokeMethod(
        owner_, [o = owner_, a] { o->commander_.onAck(a); }, Qt::QueuedConnection);
  }

 private:
  DeviceCommands* owner_;
};

DeviceCommands::DeviceCommands(session::Session& session, QObject* parent)
    : QObject(parent),
      session_(session),
      commander_([&session](const std::vector<uint8_t>& bytes) {
        session.write(
            QByteArray(reinterpret_cast<const char*>(bytes.data()), qsizetype(bytes.size())));
      }),
      tap_(std::make_unique<Tap>(this)) {
  clock_.start();
  session_.addTap(tap_.get());
  poll_.setInterval(100);
  connect(&poll_, &QTimer::timeout, this, [this] { commander_.poll(now_s()); });
  poll_.start();
}

DeviceCommands::~DeviceCommands() {
  session_.removeTap(tap_.get());
  commander_.cancelAll("the station is closing");
}

void DeviceCommands::uploadWeights(const QByteArray& blob) {
  const std::vector<uint8_t> bytes(blob.begin(), blob.end());
  QPointer<DeviceCommands> self(this);
  qCInfo(lcCommands, "uploading %d bytes of weights", int(bytes.size()));
  commander_.uploadWeights(bytes, now_s(), [self](const link::CommandResult& r) {
    if (r.ok)
      qCInfo(lcCommands, "weights uploaded: %s", r.message.c_str());
    else
      qCWarning(lcCommands, "weight upload failed: %s", r.message.c_str());
    if (self) emit self->uploadDone(r.ok, QString::fromStdString(r.message));
  });
}

void DeviceCommands::readWeights() {
  QPointer<DeviceCommands> self(this);
  qCInfo(lcCommands, "reading the device's weights");
  commander_.send(RIMU_CMD_READ_WEIGHTS, {}, now_s(), [self](const link::CommandResult& r) {
    if (!r.ok) qCWarning(lcCommands, "reading the weights failed: %s", r.message.c_str());
    const QByteArray blob(reinterpret_cast<const char*>(r.data.data()), qsizetype(r.data.size()));
    if (self) emit self->weightsRead(r.ok, blob, QString::fromStdString(r.message));
  });
}

}  // namespace rimu::station
