// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A session: the pipeline on its own worker thread, and the live buffers.
// The UI calls connectTo()/disconnect() (queued to the worker) and pulls
// health() and the store on its own tick.
#include <QObject>
#include <QThread>

#include "link/Source.h"
#include "session/Health.h"
#include "session/LiveStore.h"

namespace rimu::session {

class Pipeline;

class Session final : public QObject {
  Q_OBJECT
 public:
  explicit Session(LiveStore::Options opt = {}, QObject* parent = nullptr);
  ~Session() override;  // stops the source and the thread

  void connectTo(const link::SourceSpec& spec);
  void disconnect();
  void write(const QByteArray& bytes);
  // A consumer of the decoded frames on the pipeline thread (Pipeline::addTap);
  // removeTap() returns once the pipeline no longer calls it.
  void addTap(FrameSink* tap);
  void removeTap(FrameSink* tap);
  HealthSnapshot health() const;
  LiveStore& store() { return store_; }
  const LiveStore& store() const { return store_; }

 signals:
  void stateChanged(int state, const QString& message);  // HealthSnapshot::State

 private:
  LiveStore store_;
  QThread thread_;
  Pipeline* pipeline_;  // lives on thread_
};

}  // namespace rimu::session
