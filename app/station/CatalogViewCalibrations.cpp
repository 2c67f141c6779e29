// SPDX-License-Identifier: GPL-3.0-or-later
// The Calibrations page: the calibration files kept in the catalog,
// exported byte-exact and imported as a cube's next version.
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLabel>
#include <QPushButton>
#include <QSaveFile>
#include <QSettings>
#include <QTableWidget>
#include <QVBoxLayout>

#include "station/CatalogView.h"
#include "station/CatalogViewParts.h"

namespace rimu::station {

using namespace rimu::catalog;
using namespace rimu::station::catalogui;

QWidget* CatalogView::makeCalibrationsPage() {
  auto* calPage = new QWidget;
  calibrations_ = makeTable("calibrationsTable");
  setHeaders(calibrations_, {tr("Id"), tr("Cube"), tr("Version"), tr("Calibrated (UTC)"),
                             tr("Session"), tr("Reference"), tr("Boards"), tr("Source"),
                             tr("File")});
  exportCalButton_ = new QPushButton(tr("&Export calibration…"));
  exportCalButton_->setObjectName("exportCalibration");
  exportCalButton_->setToolTip(tr("Write the selected calibration's file, byte for byte as imported"));
  importCalButton_ = new QPushButton(tr("&Import calibration…"));
  importCalButton_->setObjectName("importCalibration");
  importCalButton_->setToolTip(
      tr("Store a calibration file of rimu calibrate as the next version of a cube"));
  auto* calRow = new QHBoxLayout;
  calRow->addWidget(new QLabel(tr("Calibration files (rimu catalog import-calibration), "
                                  "versioned per cube.")),
                    1);
  calRow->addWidget(importCalButton_);
  calRow->addWidget(exportCalButton_);
  auto* call = new QVBoxLayout(calPage);
  call->addWidget(calibrations_, 1);
  call->addLayout(calRow);
  connect(exportCalButton_, &QPushButton::clicked, this, &CatalogView::chooseCalibrationExport);
  connect(importCalButton_, &QPushButton::clicked, this, &CatalogView::chooseCalibrationImport);
  return calPage;
}

void CatalogView::showCalibrations(const std::vector<CalibrationRow>& cals) {
  calRows_ = cals;
  calibrations_->setRowCount(int(cals.size()));
  for (int i = 0; i < int(cals.size()); ++i) {
    const CalibrationRow& c = cals[size_t(i)];
    QStringList boards;
    for (const auto& b : c.boards)
      boards << QStringLiteral("%1 (%2)").arg(q(b.board), q(b.kinds));
    calibrations_->setItem(i, 0, cell(QString::number(c.id), true));
    calibrations_->setItem(i, 1, cell(q(c.cube)));
    calibrations_->setItem(i, 2, cell(QString::number(c.version), true));
    calibrations_->setItem(i, 3, cell(q(c.calibrated_utc)));
    calibrations_->setItem(
        i, 4, cell(c.session_id ? QString::number(c.session_id) : QStringLiteral("–"), true));
    calibrations_->setItem(i, 5, cell(c.reference.empty() ? QStringLiteral("–") : q(c.reference)));
    calibrations_->setItem(i, 6, cell(boards.join(QStringLiteral(", "))));
    calibrations_->setItem(i, 7, cell(q(c.source)));
    calibrations_->setItem(i, 8, cell(q(c.file)));
  }
  calibrations_->resizeColumnsToContents();
}

void CatalogView::chooseCalibrationExport() {
  const int row = calibrations_->currentRow();
  if (row < 0 || row >= int(calRows_.size())) return fail(tr("Select a calibration to export."));
  const CalibrationRow& c = calRows_[size_t(row)];
  const QString path = QFileDialog::getSaveFileName(
      this, tr("Export calibration"),
      QStringLiteral("%1-v%2.json").arg(q(c.cube)).arg(c.version), tr("Calibration (*.json)"));
  if (!path.isEmpty()) exportCalibration(c.id, path);
}

void CatalogView::exportCalibration(qint64 id, const QString& path) {
  query<int64_t>(
      [id, path](Catalog& c) -> Result<int64_t> {
        auto bytes = c.calibrationBytes(id);
        if (!bytes) return bytes.error();
        QSaveFile f(path);
        if (!f.open(QIODevice::WriteOnly) ||
            f.write(bytes->data(), qint64(bytes->size())) != qint64(bytes->size()) || !f.commit())
          return Error{path.toStdString() + ": cannot write: " + f.errorString().toStdString()};
        return int64_t(bytes->size());
      },
      [this, id, path](const int64_t& n) {
        emit status(tr("Calibration %1 written to %2 (%3 bytes).").arg(id).arg(path).arg(n), false);
      });
}

void CatalogView::chooseCalibrationImport() {
  const QString start =
      settings_ ? settings_->value(QStringLiteral("catalog/calibrationFolder")).toString()
                : QString();
  const QString path = QFileDialog::getOpenFileName(this, tr("Import calibration"), start,
                                                    tr("Calibration (*.json);;All files (*)"));
  if (path.isEmpty()) return;
  if (settings_)
    settings_->setValue(QStringLiteral("catalog/calibrationFolder"),
                        QFileInfo(path).absolutePath());
  // The cube: one the catalog knows, the connected device's serial, or typed.
  QStringList cubes;
  for (const CalibrationRow& c : calRows_)
    if (!cubes.contains(q(c.cube))) cubes << q(c.cube);
  if (deviceInfo_)
    if (auto info = deviceInfo_();
        info && !info->device_serial.empty() && !cubes.contains(q(info->device_serial)))
      cubes.prepend(q(info->device_serial));
  bool ok = false;
  const QString cube =
      QInputDialog::getItem(this, tr("Import calibration"),
                            tr("Cube the calibration belongs to (a new id starts at version 1):"),
                            cubes, 0, true, &ok)
          .trimmed();
  if (!ok) return;
  if (cube.isEmpty()) return fail(tr("Import calibration: no cube id given; nothing imported."));
  importCalibrationFile(path, cube);
}

void CatalogView::importCalibrationFile(const QString& path, const QString& cube) {
  query<CalibrationRow>(
      [path, cube](Catalog& c) -> Result<CalibrationRow> {
        constexpr qint64 kMaxBytes = 64 << 20;  // far above any calibration of 16 boards
        QFile f(path);
        if (!f.open(QIODevice::ReadOnly))
          return Error{"catalog import-calibration: " + path.toStdString() +
                       ": cannot read: " + f.errorString().toStdString()};
        if (f.size() > kMaxBytes)
          return Error{"catalog import-calibration: " + path.toStdString() + ": " +
                       std::to_string(f.size()) + " bytes, expected a calibration JSON (< 64 MiB)"};
        const QByteArray bytes = f.readAll();
        CalibrationImport in;
        in.cube = cube.toStdString();
        in.file = path.toStdString();
        return c.importCalibration(bytes.toStdString(), in);
      },
      [this](const CalibrationRow& r) {
        error_->hide();
        emit status(tr("Calibration imported: cube %1, version %2, %3 boards.")
                        .arg(q(r.cube))
                        .arg(r.version)
                        .arg(r.boards.size()),
                    false);
        refresh();
      },
      [this](const Error& e) { showError(tr("Calibration not imported: %1").arg(q(e.message))); });
}

}  // namespace rimu::station
