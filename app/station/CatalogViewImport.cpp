// SPDX-License-Identifier: GPL-3.0-or-later
// Imports: an Allan JSON, a session directory or the station's
// characterization, with the dialog that asks for the batch and the serials.
#include <QDialog>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cstdlib>

#include "record/AllanJsonReader.h"
#include "model/Cube.h"
#include "station/CatalogService.h"
#include "station/CatalogView.h"
#include "station/CatalogViewParts.h"
#include "station/CharacterizationRunner.h"

namespace rimu::station {

using namespace rimu::catalog;
using namespace rimu::station::catalogui;

void CatalogView::chooseImportFile() {
  const QString path = QFileDialog::getOpenFileName(
      this, tr("Import an Allan JSON"), QString(), tr("Allan JSON (*.json);;All files (*)"));
  if (!path.isEmpty()) importAllanFile(path);
}

void CatalogView::importAllanFile(const QString& path) {
  if (!open_) return fail(tr("No catalog is open."));
  const std::string p = path.toStdString();
  ++pending_;
  const int gen = generation_;
  service_->runFree<std::shared_ptr<SessionFiles>>(
      [p]() -> Result<std::shared_ptr<SessionFiles>> {
        auto s = loadSession(p);
        if (!s) return Error{"catalog import: " + s.error().message};
        return std::make_shared<SessionFiles>(std::move(*s));
      },
      this, [this, gen](Result<std::shared_ptr<SessionFiles>> r) {
        --pending_;
        if (gen != generation_) return;
        if (!r) return showError(q(r.error().message));
        const QString kind = !(*r)->kind.empty() ? q((*r)->kind)
                             : (*r)->is_dir      ? QStringLiteral("characterization")
                                                 : QStringLiteral("allan");
        askAndImport(*r, kind);
      });
}

void CatalogView::importCharacterization() {
  if (!open_) return fail(tr("No catalog is open."));
  if (!runner_) return fail(tr("This station has no characterization session."));
  CharacterizationRunner* runner = runner_;
  emit status(tr("Computing the noise parameters of the characterization…"), false);
  ++pending_;
  const int gen = generation_;
  service_->runFree<std::shared_ptr<SessionFiles>>(
      [runner]() -> Result<std::shared_ptr<SessionFiles>> {
        auto json = runner->allanJson();  // the engine's full analysis: slow, off the UI thread
        if (!json) return Error{"cannot import the characterization: " + json.error().message};
        auto a = record::parseAllanResult(*json, "station characterization");
        if (!a) return a.error();
        auto s = std::make_shared<SessionFiles>();
        s->path = "station characterization";
        s->kind = "characterization";
        s->allan = std::move(*a);
        for (const auto& c : s->allan.channels)
          if (c.rate_hz > 0 && c.samples > 0)
            s->duration_s = std::max(s->duration_s, double(c.samples) / c.rate_hz);
        return s;
      },
      this, [this, gen](Result<std::shared_ptr<SessionFiles>> r) {
        --pending_;
        if (gen != generation_) return;
        if (!r) return showError(q(r.error().message));
        askAndImport(*r, QStringLiteral("characterization"));
      });
}

void CatalogView::askAndImport(std::shared_ptr<SessionFiles> files, const QString& kind) {
  std::vector<std::string> boardSlots;
  for (const record::ChannelResult& c : files->allan.channels)
    if (c.isBoard() && c.has_params &&
        std::find(boardSlots.begin(), boardSlots.end(), c.source) == boardSlots.end())
      boardSlots.push_back(c.source);
  std::sort(boardSlots.begin(), boardSlots.end(), [](const std::string& a, const std::string& b) {
    return a.size() != b.size() ? a.size() < b.size() : a < b;
  });
  if (boardSlots.empty())
    return fail(tr("%1: no board gyroscope or accelerometer channels (b<N>.gyr.*, b<N>.acc.*)")
                    .arg(q(files->path)));
  // Default serials and faces: the recording's DEVICE_INFO, else the device's.
  std::optional<DeviceInfo> info;
  if (files->scan && files->scan->have_info) info = files->scan->info;
  if (!info && deviceInfo_) info = deviceInfo_();

  auto* dlg = new QDialog(this);
  dlg->setObjectName("catalogImportDialog");
  dlg->setWindowTitle(tr("Import into the catalog"));
  dlg->setAttribute(Qt::WA_DeleteOnClose);
  auto* batch = new QLineEdit(selectedBatch());
  batch->setObjectName("batchEdit");
  batch->setPlaceholderText(tr("e.g. B2025-03"));
  auto* kindEdit = new QLineEdit(kind);
  kindEdit->setObjectName("kindEdit");
  auto* table = new QTableWidget(int(boardSlots.size()), 3);
  table->setObjectName("serialTable");
  table->setHorizontalHeaderLabels({tr("Slot"), tr("Serial"), tr("Face (+X … −Z)")});
  table->verticalHeader()->setVisible(false);
  table->horizontalHeader()->setStretchLastSection(true);
  for (int i = 0; i < int(boardSlots.size()); ++i) {
    table->setItem(i, 0, cell(q(boardSlots[size_t(i)])));
    const int idx = std::atoi(boardSlots[size_t(i)].c_str() + 1) - 1;
    QString serial, face;
    if (info && idx >= 0 && size_t(idx) < info->boards.size()) {
      serial = q(info->boards[size_t(idx)].serial);
      face = q(model::faceName(info->boards[size_t(idx)].face));
    }
    table->setItem(i, 1, new QTableWidgetItem(serial));
    table->setItem(i, 2, new QTableWidgetItem(face));
  }
  auto* note = new QLabel(tr("An empty serial becomes BATCH-bN. A board already in another batch "
                             "is refused; nothing is imported then."));
  note->setWordWrap(true);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  buttons->button(QDialogButtonBox::Ok)->setText(tr("&Import"));
  auto* problem = new QLabel;
  problem->setObjectName("importProblem");
  problem->setStyleSheet(QStringLiteral("color: #b00000"));
  auto* form = new QFormLayout;
  form->addRow(tr("&Batch"), batch);
  form->addRow(tr("Session &kind"), kindEdit);
  auto* lay = new QVBoxLayout(dlg);
  lay->addWidget(new QLabel(tr("%1 — boards: %2").arg(q(files->path)).arg(boardSlots.size())));
  lay->addLayout(form);
  lay->addWidget(table, 1);
  lay->addWidget(note);
  lay->addWidget(problem);
  lay->addWidget(buttons);
  auto validate = [batch, buttons] {
    buttons->button(QDialogButtonBox::Ok)->setEnabled(!batch->text().trimmed().isEmpty());
  };
  validate();
  connect(batch, &QLineEdit::textChanged, dlg, validate);
  connect(buttons, &QDialogButtonBox::rejected, dlg, &QDialog::reject);
  connect(buttons, &QDialogButtonBox::accepted, dlg,
          [this, dlg, batch, kindEdit, table, problem, files] {
            ImportOptions opt;
            opt.batch = batch->text().trimmed().toStdString();
            opt.kind = kindEdit->text().trimmed().isEmpty()
                           ? std::string("allan")
                           : kindEdit->text().trimmed().toStdString();
            static const QStringList faces{"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
            for (int i = 0; i < table->rowCount(); ++i) {
              const std::string slot = table->item(i, 0)->text().toStdString();
              const QString serial = table->item(i, 1) ? table->item(i, 1)->text().trimmed() : QString();
              QString face = table->item(i, 2) ? table->item(i, 2)->text().trimmed() : QString();
              face.replace(QChar(0x2212), QLatin1Char('-'));
              if (!serial.isEmpty()) opt.serial[slot] = serial.toStdString();
              if (!face.isEmpty()) {
                if (!faces.contains(face)) {
                  problem->setText(tr("%1: face '%2': expected one of +X -X +Y -Y +Z -Z")
                                       .arg(q(slot), face));
                  return;
                }
                opt.face[slot] = face.toStdString();
              }
            }
            dlg->accept();
            doImport(files, std::move(opt));
          });
  dlg->open();
}

void CatalogView::doImport(std::shared_ptr<SessionFiles> files, ImportOptions opt) {
  opt.file = files->path;
  const QString batch = q(opt.batch);
  query<std::string>(
      [files, opt](Catalog& c) -> Result<std::string> {
        auto r = importSession(c, *files, opt);
        if (!r) return r.error();
        const ImportSummary& sum = r->session;
        if (sum.already)
          return "already imported as session " + std::to_string(sum.session_id) +
                 " (same source): nothing written";
        std::string text = "imported session " + std::to_string(sum.session_id) + ": " +
                           std::to_string(sum.boards) + " boards, " +
                           std::to_string(sum.params) + " parameters";
        for (const auto& [f, v] : r->weights) text += "; weight table version " + std::to_string(v);
        return text;
      },
      [this, batch](const std::string& text) {
        error_->hide();
        emit status(tr("Catalog: %1 into batch %2.").arg(q(text), batch), false);
        refresh();
        // Show the batch that was imported into once the list is back.
        QMetaObject::invokeMethod(this, [this, batch] { selectBatch(batch); }, Qt::QueuedConnection);
      });
}

}  // namespace rimu::station
