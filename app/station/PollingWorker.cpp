// SPDX-License-Identifier: GPL-3.0-or-later
#include "station/PollingWorker.h"

#include <QTimer>

namespace rimu::station {

PollingWorker::PollingWorker(const QString& name, int interval_ms, std::function<void()> tick,
                             std::function<void()> first) {
  thread_.setObjectName(name);
  object_ = new QObject;
  object_->moveToThread(&thread_);
  thread_.start();
  QMetaObject::invokeMethod(object_, [o = object_, interval_ms, tick = std::move(tick),
                                      first = std::move(first)] {
    auto* timer = new QTimer(o);
    timer->setInterval(interval_ms);
    QObject::connect(timer, &QTimer::timeout, o, tick);
    timer->start();
    if (first) first();
  });
}

void PollingWorker::stop() {
  if (!object_) return;
  QMetaObject::invokeMethod(
      object_, [o = object_] { delete o; }, Qt::BlockingQueuedConnection);
  object_ = nullptr;
  thread_.quit();
  thread_.wait();
}

}  // namespace rimu::station
