// SPDX-License-Identifier: GPL-3.0-or-later
#include "station/CatalogService.h"

namespace rimu::station {

CatalogService::CatalogService(QObject* parent) : QObject(parent) {
  thread_.setObjectName(QStringLiteral("catalog"));
  worker_ = new QObject;
  worker_->moveToThread(&thread_);
  thread_.start();
}

CatalogService::~CatalogService() { shutdown(); }

void CatalogService::post(std::function<void()> f) {
  if (stopped_) return;
  QMetaObject::invokeMethod(
      worker_,
      [this, f = std::move(f)] {
        if (closing_) return;  // shutting down: queued jobs are dropped
        f();
      },
      Qt::QueuedConnection);
}

void CatalogService::open(const QString& location, QObject* context,
                          std::function<void(Result<int>)> done) {
  post([this, location, context, done = std::move(done)]() mutable {
    catalog_.reset();
    auto c = catalog::Catalog::open(location);
    Result<int> r = c ? Result<int>(c->schemaVersion()) : Result<int>(c.error());
    if (c) catalog_ = std::make_unique<catalog::Catalog>(std::move(*c));
    QMetaObject::invokeMethod(
        context, [done = std::move(done), r = std::move(r)]() mutable { done(std::move(r)); },
        Qt::QueuedConnection);
  });
}

void CatalogService::shutdown() {
  if (stopped_) return;
  closing_ = true;
  cancel_ = true;
  // The connection is closed on the thread that opened it.
  QMetaObject::invokeMethod(
      worker_, [this] { catalog_.reset(); }, Qt::BlockingQueuedConnection);
  stopped_ = true;
  thread_.quit();
  thread_.wait();
  delete worker_;
  worker_ = nullptr;
}

}  // namespace rimu::station
