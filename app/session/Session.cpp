// SPDX-License-Identifier: GPL-3.0-or-later
#include "session/Session.h"

#include "session/Pipeline.h"

namespace rimu::session {

Session::Session(LiveStore::Options opt, QObject* parent)
    : QObject(parent), store_(opt), pipeline_(new Pipeline(store_)) {
  thread_.setObjectName(QStringLiteral("rimu.pipeline"));
  pipeline_->moveToThread(&thread_);
  connect(pipeline_, &Pipeline::stateChanged, this, &Session::stateChanged, Qt::QueuedConnection);
  thread_.start();
}

Session::~Session() {
  // The source's timers and port belong to the worker: end them there.
  QMetaObject::invokeMethod(
      pipeline_,
      [p = pipeline_] {
        p->stop();
        delete p;
      },
      Qt::BlockingQueuedConnection);
  thread_.quit();
  thread_.wait();
}

void Session::connectTo(const link::SourceSpec& spec) {
  QMetaObject::invokeMethod(
      pipeline_, [p = pipeline_, spec] { p->start(spec); }, Qt::QueuedConnection);
}

void Session::disconnect() {
  QMetaObject::invokeMethod(
      pipeline_, [p = pipeline_] { p->stop(); }, Qt::QueuedConnection);
}

void Session::write(const QByteArray& bytes) {
  QMetaObject::invokeMethod(
      pipeline_, [p = pipeline_, bytes] { p->write(bytes); }, Qt::QueuedConnection);
}

void Session::addTap(FrameSink* tap) {
  QMetaObject::invokeMethod(
      pipeline_, [p = pipeline_, tap] { p->addTap(tap); }, Qt::QueuedConnection);
}

void Session::removeTap(FrameSink* tap) {
  QMetaObject::invokeMethod(
      pipeline_, [p = pipeline_, tap] { p->removeTap(tap); }, Qt::BlockingQueuedConnection);
}

HealthSnapshot Session::health() const { return pipeline_->health(); }

}  // namespace rimu::session
