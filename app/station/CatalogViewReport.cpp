// SPDX-License-Identifier: GPL-3.0-or-later
// The PDF report of the selected batch, with a progress dialog that can cancel.
#include <QDesktopServices>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QProgressDialog>
#include <QPushButton>
#include <QUrl>

#include "report/CatalogReport.h"
#include "station/CatalogService.h"
#include "station/CatalogView.h"
#include "station/CatalogViewParts.h"

namespace rimu::station {

using namespace rimu::catalog;
using namespace rimu::station::catalogui;

void CatalogView::chooseReport() {
  const QString batch = selectedBatch();
  if (batch.isEmpty()) return;
  const QString path = QFileDialog::getSaveFileName(
      this, tr("Report of batch %1").arg(batch), batch + QStringLiteral(".pdf"),
      tr("PDF (*.pdf)"));
  if (!path.isEmpty()) generateReport(path);
}

void CatalogView::generateReport(const QString& pdf_path) {
  const QString batch = selectedBatch();
  if (!open_ || batch.isEmpty()) return fail(tr("Choose a batch for the report."));
  delete progress_;
  progress_ = new QProgressDialog(tr("Writing the report of batch %1…").arg(batch), tr("Cancel"), 0,
                                  1, this);
  progress_->setObjectName("reportProgress");
  progress_->setWindowModality(Qt::WindowModal);
  progress_->setMinimumDuration(300);
  progress_->setAutoClose(false);
  progress_->setAutoReset(false);
  progress_->setValue(0);
  CatalogService* svc = service_.get();
  svc->cancel() = false;
  connect(progress_, &QProgressDialog::canceled, this, [svc] { svc->cancel() = true; });
  reportButton_->setEnabled(false);
  const std::string name = batch.toStdString();
  const double k = sigma_->value();
  query<int>(
      [this, svc, name, k, pdf_path](Catalog& c) -> Result<int> {
        auto in = report::batchReport(c, name, k);
        if (!in) return in.error();
        return report::writeReport(*in, pdf_path, [this, svc](int done, int total) {
          QMetaObject::invokeMethod(
              this,
              [this, done, total] {
                if (!progress_) return;
                progress_->setMaximum(total);
                progress_->setValue(done);
              },
              Qt::QueuedConnection);
          return !svc->cancel().load();
        });
      },
      [this, pdf_path](const int& pages) {
        if (progress_) progress_->hide();
        reportButton_->setEnabled(true);
        const QString msg = tr("Report written: %1 (%2 pages).").arg(pdf_path).arg(pages);
        emit status(msg, false);
        emit reportDone(true, msg);
        if (openFolder_)
          QDesktopServices::openUrl(QUrl::fromLocalFile(QFileInfo(pdf_path).absolutePath()));
      },
      [this](const Error& e) {
        if (progress_) progress_->hide();
        reportButton_->setEnabled(true);
        const std::string tail = ": cancelled";  // report::writeReport's word for a stop
        if (e.message.size() >= tail.size() &&
            e.message.compare(e.message.size() - tail.size(), tail.size(), tail) == 0) {
          // The user's choice, not an error; the partial file is gone.
          emit status(tr("Report cancelled."), false);
          emit reportDone(false, tr("Report cancelled."));
          return;
        }
        showError(q(e.message));
        emit reportDone(false, q(e.message));
      });
}

}  // namespace rimu::station
