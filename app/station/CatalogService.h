// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The station's catalog on its own thread (docs/station.md, Catalog view):
// a Qt SQL connection belongs to the thread that opened it, so one worker
// thread opens the catalog, runs every query, import and report, and hands
// each result back to the UI thread as a queued call. The UI thread never
// waits for the database.
#include <QObject>
#include <QString>
#include <QThread>
#include <atomic>
#include <functional>
#include <memory>
#include <utility>

#include "catalog/Catalog.h"
#include "common/Result.h"

namespace rimu::station {

class CatalogService final : public QObject {
  Q_OBJECT
 public:
  explicit CatalogService(QObject* parent = nullptr);
  ~CatalogService() override;

  // Runs job(catalog) on the worker, then done(result) on `context`'s thread.
  // Jobs run one at a time, in order. Without an open catalog the job is not
  // run and done gets an Error. `context` must outlive this service (the
  // view owns it and calls shutdown() first).
  template <class T>
  void run(std::function<Result<T>(catalog::Catalog&)> job, QObject* context,
           std::function<void(Result<T>)> done) {
    post([this, job = std::move(job), context, done = std::move(done)]() mutable {
      Result<T> r = catalog_ ? job(*catalog_) : Result<T>(Error{"no catalog is open"});
      QMetaObject::invokeMethod(
          context, [done = std::move(done), r = std::move(r)]() mutable { done(std::move(r)); },
          Qt::QueuedConnection);
    });
  }
  // The same for work that needs no catalog (reading files).
  template <class T>
  void runFree(std::function<Result<T>()> job, QObject* context,
               std::function<void(Result<T>)> done) {
    post([job = std::move(job), context, done = std::move(done)]() mutable {
      Result<T> r = job();
      QMetaObject::invokeMethod(
          context, [done = std::move(done), r = std::move(r)]() mutable { done(std::move(r)); },
          Qt::QueuedConnection);
    });
  }
  // Closes the open catalog (if any) and opens `location`; done gets the
  // schema version or the catalog's one-line error (the old one stays closed).
  void open(const QString& location, QObject* context, std::function<void(Result<int>)> done);

  // Set to ask a running or queued report to stop; whoever starts one resets it.
  std::atomic<bool>& cancel() { return cancel_; }
  // Stops the thread after the running job (asking it to cancel) and closes
  // the catalog on it. Idempotent; the destructor calls it.
  void shutdown();

 private:
  void post(std::function<void()> f);
  QThread thread_;
  QObject* worker_ = nullptr;                   // lives on thread_
  std::unique_ptr<catalog::Catalog> catalog_;  // touched on thread_ only
  std::atomic<bool> cancel_{false}, closing_{false};
  bool stopped_ = false;
};

}  // namespace rimu::station
