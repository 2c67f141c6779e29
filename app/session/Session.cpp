// SPDX-License-Identifier: GPL-3.0-or-later
#include "session/Session.h"

#include <QDateTime>

#include "session/Pipeline.h"

namespace rimu::session {

Session::Session(LiveStore::Options opt, QObject* parent)
    : QObject(parent), store_(opt), pipeline_(new Pipeline(store_)) {
  thread_.setObjectName(QStringLiteral("rimu.pipeline"));
  pipeline_->moveToThread(&thread_);
  connect(pipeline_, &Pipeline::stateChanged, this, &Session::stateChanged, Qt::QueuedConnection);
  connect(pipeline_, &Pipeline::recordingChanged, this, &Session::recordingChanged,
          Qt::QueuedConnection);
  thread_.start();
}

Session::~Session() {
  // The source's timers and port belong to the worker: end them there.
  QMetaObject::invokeMethod(
      pipeline_,
      [p = pipeline_] {
        p->stopRecording(QStringLiteral("station closed"));  // a clean manifest first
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

void Session::setWeightTable(const std::optional<fusion::WeightTable>& table,
                             const QString& name) {
  QMetaObject::invokeMethod(
      pipeline_, [p = pipeline_, table, name] { p->setWeightTable(table, name); },
      Qt::QueuedConnection);
}

void Session::setCalibration(const std::optional<calib::Calibration>& cal, const QString& name,
                             bool apply_latency) {
  QMetaObject::invokeMethod(
      pipeline_,
      [p = pipeline_, cal, name, apply_latency] { p->setCalibration(cal, name, apply_latency); },
      Qt::QueuedConnection);
}

void Session::startRecording(const QString& dir) {
  QMetaObject::invokeMethod(
      pipeline_, [p = pipeline_, dir] { p->startRecording(dir); }, Qt::QueuedConnection);
}

void Session::stopRecording() {
  QMetaObject::invokeMethod(
      pipeline_, [p = pipeline_] { p->stopRecording({}); }, Qt::QueuedConnection);
}

void Session::annotate(const QString& text) {
  const double now_s = double(QDateTime::currentMSecsSinceEpoch()) * 1e-3;
  QMetaObject::invokeMethod(
      pipeline_, [p = pipeline_, text, now_s] { p->annotate(text, now_s); },
      Qt::QueuedConnection);
}

void Session::editAnnotation(uint64_t id, const QString& text) {
  const double now_s = double(QDateTime::currentMSecsSinceEpoch()) * 1e-3;
  QMetaObject::invokeMethod(
      pipeline_, [p = pipeline_, id, text, now_s] { p->editAnnotation(id, text, now_s); },
      Qt::QueuedConnection);
}

void Session::deleteAnnotation(uint64_t id) {
  const double now_s = double(QDateTime::currentMSecsSinceEpoch()) * 1e-3;
  QMetaObject::invokeMethod(
      pipeline_, [p = pipeline_, id, now_s] { p->deleteAnnotation(id, now_s); },
      Qt::QueuedConnection);
}

std::vector<Annotation> Session::annotations() const { return pipeline_->annotations(); }
uint64_t Session::annotationGeneration() const { return pipeline_->annotationGeneration(); }

void Session::replayPlay() {
  QMetaObject::invokeMethod(
      pipeline_, [p = pipeline_] { p->replayPlay(); }, Qt::QueuedConnection);
}

void Session::replayPause() {
  QMetaObject::invokeMethod(
      pipeline_, [p = pipeline_] { p->replayPause(); }, Qt::QueuedConnection);
}

void Session::replaySetSpeed(double x) {
  QMetaObject::invokeMethod(
      pipeline_, [p = pipeline_, x] { p->replaySetSpeed(x); }, Qt::QueuedConnection);
}

void Session::replaySeek(double t_s) {
  QMetaObject::invokeMethod(
      pipeline_, [p = pipeline_, t_s] { p->replaySeek(t_s); }, Qt::QueuedConnection);
}

}  // namespace rimu::session
