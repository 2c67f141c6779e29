// SPDX-License-Identifier: GPL-3.0-or-later
#include "weights/WeightsView.h"

#include <QAction>
#include <QComboBox>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QTableWidget>
#include <QUndoCommand>
#include <QUndoStack>
#include <QVBoxLayout>
#include <cmath>
#include <fstream>

#include "allan/NoiseParams.h"
#include "plot/Colors.h"

namespace rimu::widgets {

using fusion::Method;
using fusion::Sensor;
using Weights = std::array<std::vector<std::array<double, 3>>, fusion::kSensors>;

namespace {
constexpr Method kMethods[] = {Method::Paper, Method::InverseVariance, Method::Equal};
const char* const kAxes[] = {"x", "y", "z"};
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// N of the fused gyro in deg/sqrt(h), of the accelerometer in m/s/sqrt(h)
// (core/allan/NoiseParams.h units table).
double displayN(Sensor s, double si) {
  return allan::toDisplay(s == Sensor::Acc ? allan::SensorKind::Accel : allan::SensorKind::Gyro,
                          allan::Term::N, si);
}
const char* unitN(Sensor s) {
  return allan::termUnit(s == Sensor::Acc ? allan::SensorKind::Accel : allan::SensorKind::Gyro,
                         allan::Term::N)
      .display;
}

QString methodLabel(Method m) {
  switch (m) {
    case Method::Paper:
      return QObject::tr("Paper (1 / (B·N))");
    case Method::InverseVariance:
      return QObject::tr("Inverse variance (1 / N²)");
    case Method::Equal:
      return QObject::tr("Equal");
  }
  return {};
}
}  // namespace

// One undoable change of the weights (an edit or a normalisation).
class SetWeightsCommand : public QUndoCommand {
 public:
  SetWeightsCommand(WeightsView* v, Weights before, Weights after, const QString& text)
      : QUndoCommand(text), v_(v), before_(std::move(before)), after_(std::move(after)) {}
  void undo() override { v_->applyWeights(before_); }
  void redo() override { v_->applyWeights(after_); }

 private:
  WeightsView* v_;
  Weights before_, after_;
};

// One undoable change of the whole table (excluding a board).
class SetTableCommand : public QUndoCommand {
 public:
  SetTableCommand(WeightsView* v, fusion::WeightTable before, fusion::WeightTable after,
                  const QString& text)
      : QUndoCommand(text), v_(v), before_(std::move(before)), after_(std::move(after)) {}
  void undo() override { v_->applyTable(before_); }
  void redo() override { v_->applyTable(after_); }

 private:
  WeightsView* v_;
  fusion::WeightTable before_, after_;
};

WeightsView::WeightsView(QWidget* parent) : QWidget(parent), undo_(new QUndoStack(this)) {
  auto* top = new QVBoxLayout(this);
  top->setContentsMargins(4, 4, 4, 4);

  auto* bar = new QHBoxLayout;
  bar->addWidget(new QLabel(tr("Method")));
  method_ = new QComboBox;
  method_->setObjectName("method");
  for (Method m : kMethods) method_->addItem(methodLabel(m), int(m));
  method_->setCurrentIndex(1);
  bar->addWidget(method_);
  auto* undoBtn = new QPushButton(tr("Undo"));
  undoBtn->setObjectName("undo");
  auto* redoBtn = new QPushButton(tr("Redo"));
  redoBtn->setObjectName("redo");
  auto* norm = new QPushButton(tr("Normalise"));
  norm->setObjectName("normalize");
  norm->setToolTip(tr("Scale every axis so that its weights sum to 1"));
  connect(undoBtn, &QPushButton::clicked, undo_, &QUndoStack::undo);
  connect(redoBtn, &QPushButton::clicked, undo_, &QUndoStack::redo);
  connect(undo_, &QUndoStack::canUndoChanged, undoBtn, &QPushButton::setEnabled);
  connect(undo_, &QUndoStack::canRedoChanged, redoBtn, &QPushButton::setEnabled);
  undoBtn->setEnabled(false);
  redoBtn->setEnabled(false);
  // Ctrl+Z / Ctrl+Shift+Z while the view (or a cell of it) has the focus; a
  // cell being edited keeps them for its own text.
  QAction* undoAct = undo_->createUndoAction(this);
  undoAct->setObjectName("actionUndo");
  undoAct->setShortcut(QKeySequence::Undo);
  QAction* redoAct = undo_->createRedoAction(this);
  redoAct->setObjectName("actionRedo");
  // Both desktops' redo keys, whatever the platform theme's keyboard scheme.
  redoAct->setShortcuts({QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z),
                         QKeySequence(Qt::CTRL | Qt::Key_Y)});
  for (QAction* a : {undoAct, redoAct}) {
    a->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    addAction(a);
  }
  connect(norm, &QPushButton::clicked, this, &WeightsView::normalize);
  excludeBtn_ = new QPushButton(tr("Exclude board"));
  excludeBtn_->setObjectName("exclude");
  excludeBtn_->setToolTip(
      tr("Leave the board of the selected row out of the fusion: weight 0 for every sensor "
         "and axis, the other boards renormalised"));
  connect(excludeBtn_, &QPushButton::clicked, this, &WeightsView::excludeSelected);
  bar->addWidget(undoBtn);
  bar->addWidget(redoBtn);
  bar->addWidget(norm);
  bar->addWidget(excludeBtn_);
  bar->addStretch(1);
  format_ = new QComboBox;
  format_->setObjectName("format");
  for (const fusion::WeightCodec& c : fusion::weightCodecs())
    format_->addItem(QString::fromLatin1(c.name), int(c.format));
  auto* open = new QPushButton(tr("Open…"));
  open->setObjectName("open");
  open->setToolTip(tr("Open a weight file (json, C header or blob) as the table, to inspect, "
                      "edit, export or upload it"));
  connect(open, &QPushButton::clicked, this, &WeightsView::openInteractively);
  bar->addWidget(open);
  bar->addWidget(format_);
  auto* save = new QPushButton(tr("Save / export…"));
  save->setObjectName("save");
  connect(save, &QPushButton::clicked, this, &WeightsView::saveInteractively);
  save->setShortcut(QKeySequence::Save);  // Ctrl+S while the view is shown
  save->setToolTip(tr("Write the table in the chosen format (Ctrl+S)"));
  bar->addWidget(save);
  uploadBtn_ = new QPushButton(tr("Upload to device"));
  uploadBtn_->setObjectName("upload");
  uploadBtn_->setToolTip(tr("Send the weights as a blob, read them back and compare"));
  connect(uploadBtn_, &QPushButton::clicked, this, &WeightsView::requestUpload);
  bar->addWidget(uploadBtn_);
  top->addLayout(bar);
  note_ = new QLabel;
  note_->setObjectName("note");
  note_->setWordWrap(true);
  note_->setVisible(false);
  top->addWidget(note_);

  grid_ = new QTableWidget(0, 9);
  grid_->setObjectName("weightTable");
  QStringList head;
  for (int s = 0; s < fusion::kSensors; ++s)
    for (const char* a : kAxes)
      head << QStringLiteral("%1 %2").arg(fusion::sensorName(Sensor(s)), a);
  grid_->setHorizontalHeaderLabels(head);
  grid_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  connect(grid_, &QTableWidget::cellChanged, this, &WeightsView::onCellChanged);
  top->addWidget(
      new QLabel(tr("Weights per board and body axis (edit a cell; each axis must sum "
                    "to 1)")));
  top->addWidget(grid_, 3);
  status_ = new QLabel;
  status_->setObjectName("status");
  top->addWidget(status_);

  top->addWidget(new QLabel(tr("Predicted noise of the fused IMU (white noise N per body axis)")));
  methods_ = new QTableWidget(4, 7);
  methods_->setObjectName("methodTable");
  methods_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  methods_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  methods_->horizontalHeader()->setStretchLastSection(true);
  QStringList mh;
  for (Sensor s : {Sensor::Gyr, Sensor::Acc})
    for (const char* a : kAxes)
      mh << QStringLiteral("%1 %2 [%3]").arg(fusion::sensorName(s), a, unitN(s));
  mh << tr("Note");
  methods_->setHorizontalHeaderLabels(mh);
  QStringList mv;
  for (Method m : kMethods) mv << methodLabel(m);
  mv << tr("Edited table");
  methods_->setVerticalHeaderLabels(mv);
  top->addWidget(methods_, 2);

  diffLabel_ = new QLabel(tr("No table to compare with"));
  diffLabel_->setObjectName("diffLabel");
  diffLabel_->setWordWrap(true);
  // What the difference is against, and where to take it from.
  auto* cmpBar = new QHBoxLayout;
  cmpBar->addWidget(diffLabel_, 1);
  auto* ref = new QPushButton(tr("Compare with file…"));
  ref->setObjectName("compare");
  connect(ref, &QPushButton::clicked, this, &WeightsView::loadReferenceInteractively);
  cmpBar->addWidget(ref);
  auto* refDevice = new QPushButton(tr("Compare with device"));
  refDevice->setObjectName("compareDevice");
  refDevice->setToolTip(tr("Read the table the connected device holds (READ_WEIGHTS) and show "
                           "the difference per cell"));
  connect(refDevice, &QPushButton::clicked, this, [this] {
    diffLabel_->setText(tr("Reading the device's weights…"));
    diffLabel_->setStyleSheet(QString());
    emit compareDeviceRequested();
  });
  cmpBar->addWidget(refDevice);
  auto* refCatalog = new QPushButton(tr("Compare with catalog…"));
  refCatalog->setObjectName("compareCatalog");
  refCatalog->setToolTip(tr("Choose a batch's newest weight table in the catalog and show the "
                            "difference per cell"));
  connect(refCatalog, &QPushButton::clicked, this, &WeightsView::compareCatalogRequested);
  cmpBar->addWidget(refCatalog);
  top->addLayout(cmpBar);
  diff_ = new QTableWidget(0, 9);
  diff_->setObjectName("differenceTable");
  diff_->setHorizontalHeaderLabels(head);
  diff_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  diff_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  top->addWidget(diff_, 2);
  upload_ = new QLabel;
  upload_->setObjectName("uploadResult");
  top->addWidget(upload_);

  connect(method_, &QComboBox::currentIndexChanged, this, [this] { showMethod(); });
  refreshGrid();
  refreshMethods();
}

void WeightsView::showNote(const QString& text) {
  note_->setText(text);
  note_->setVisible(!text.isEmpty());
}

QString WeightsView::noteText() const { return note_->text(); }

void WeightsView::setNoise(const fusion::NoiseSet& noise, const fusion::Mounting& mounting) {
  showNote({});
  for (size_t i = 0; i < std::size(kMethods); ++i) {
    auto t = fusion::computeWeights(noise, mounting, kMethods[i]);
    computed_[i].reset();
    refused_[i].clear();
    if (t)
      computed_[i] = std::move(*t);
    else
      refused_[i] = QString::fromStdString(t.error().message);
  }
  // Start from the chosen method, or the first one that works.
  int pick = method_->currentIndex();
  if (!computed_[size_t(pick)])
    for (int i = 0; i < 3; ++i)
      if (computed_[size_t(i)]) pick = i;
  method_->setCurrentIndex(pick);
  showMethod();
}

void WeightsView::setTable(const fusion::WeightTable& t) {
  showNote({});
  table_ = t;
  undo_->clear();
  refreshGrid();
  refreshMethods();
  refreshDiff();
}

std::optional<fusion::WeightTable> WeightsView::readTableFile(const QString& path,
                                                               QString* error) const {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) {
    if (error) *error = tr("Cannot read %1: %2").arg(path, f.errorString());
    return std::nullopt;
  }
  const QByteArray bytes = f.readAll();
  auto t = fusion::readWeightTable(std::string(bytes.constData(), size_t(bytes.size())));
  if (!t) {
    if (error) *error = tr("%1: %2").arg(path, QString::fromStdString(t.error().message));
    return std::nullopt;
  }
  return *t;
}

bool WeightsView::openTable(const QString& path, QString* error) {
  const auto t = readTableFile(path, error);
  if (!t) return false;
  setTable(*t);
  showNote(tr("Opened %1: %2 boards.").arg(QFileInfo(path).fileName()).arg(t->boards()));
  return true;
}

void WeightsView::openInteractively() {
  const QString path =
      QFileDialog::getOpenFileName(this, tr("Open weight file"), QString(),
                                   tr("Weight files (*.json *.h *.bin);;All files (*)"));
  if (path.isEmpty()) return;
  QString error;
  if (!openTable(path, &error)) QMessageBox::warning(this, tr("Open weights"), error);
}

void WeightsView::setMethod(Method m) { method_->setCurrentIndex(method_->findData(int(m))); }

Method WeightsView::method() const { return Method(method_->currentData().toInt()); }

void WeightsView::showMethod() {
  const size_t i = size_t(method_->currentIndex());
  if (computed_[i]) {
    table_ = computed_[i];
    undo_->clear();
  }
  refreshGrid();
  refreshMethods();
  refreshDiff();
  if (!computed_[i] && !refused_[i].isEmpty())
    status_->setText(tr("%1 refused: %2").arg(methodLabel(kMethods[i]), refused_[i]));
}

QString WeightsView::predictionText(Method m) const {
  for (size_t i = 0; i < 3; ++i)
    if (kMethods[i] == m) {
      if (!computed_[i]) return refused_[i];
      QStringList parts;
      for (int c = 0; c < 6; ++c) parts << methods_->item(int(i), c)->text();
      return parts.join(' ');
    }
  return {};
}

void WeightsView::applyWeights(const Weights& w) {
  if (!table_) return;
  table_->weights = w;
  refreshGrid();
  refreshMethods();
  refreshDiff();
}

bool WeightsView::editWeight(Sensor s, int board, int axis, double w) {
  if (!table_ || board < 0 || board >= int(table_->boards()) || axis < 0 || axis > 2 ||
      !std::isfinite(w))
    return false;
  Weights after = table_->weights;
  after[size_t(s)][size_t(board)][size_t(axis)] = w;
  undo_->push(new SetWeightsCommand(
      this, table_->weights, after,
      tr("Set b%1 %2 %3 to %4").arg(board + 1).arg(fusion::sensorName(s), kAxes[axis]).arg(w)));
  return true;
}

void WeightsView::normalize() {
  if (!table_) return;
  Weights after = table_->weights;
  for (auto& sensor : after)
    for (int a = 0; a < 3; ++a) {
      double sum = 0;
      for (auto& b : sensor) sum += b[size_t(a)];
      if (sum > 0)
        for (auto& b : sensor) b[size_t(a)] /= sum;
    }
  undo_->push(new SetWeightsCommand(this, table_->weights, after, tr("Normalise")));
}

void WeightsView::applyTable(const fusion::WeightTable& t) {
  table_ = t;
  refreshGrid();
  refreshMethods();
  refreshDiff();
}

bool WeightsView::excludeBoard(int board, QString* error) {
  auto refuse = [&](const QString& why) {
    if (error) *error = why;
    status_->setText(tr("Cannot exclude: %1").arg(why));
    status_->setStyleSheet(QStringLiteral("color: #b00000"));
    return false;
  };
  if (!table_) return refuse(tr("no weight table yet"));
  if (board < 0 || board >= int(table_->boards())) return refuse(tr("select a board's row first"));
  const std::string id = table_->board_ids[size_t(board)];
  if (table_->isExcluded(size_t(board)))
    return refuse(tr("%1 is excluded already").arg(QString::fromStdString(id)));
  auto t = fusion::excludeBoards(*table_, {id});
  if (!t) return refuse(QString::fromStdString(t.error().message));
  undo_->push(new SetTableCommand(this, *table_, *t,
                                  tr("Exclude %1").arg(QString::fromStdString(id))));
  return true;
}

void WeightsView::excludeSelected() {
  const int row = grid_->currentRow();
  excludeBoard(table_ && row >= 0 && row < int(table_->boards()) ? row : -1);
}

bool WeightsView::valid(QString* why) const {
  if (!table_) {
    if (why) *why = tr("no weight table yet");
    return false;
  }
  const Status st = fusion::validate(*table_);
  if (!st && why) *why = QString::fromStdString(st.error().message);
  return bool(st);
}

void WeightsView::refreshGrid() {
  updating_ = true;
  const int boards = table_ ? int(table_->boards()) : 0;
  grid_->setRowCount(boards + (boards ? 1 : 0));
  QStringList rows;
  for (int b = 0; b < boards; ++b)
    rows << (table_->isExcluded(size_t(b))
                 ? tr("%1 (excluded)").arg(QString::fromStdString(table_->board_ids[size_t(b)]))
                 : QString::fromStdString(table_->board_ids[size_t(b)]));
  if (boards) rows << tr("sum");
  grid_->setVerticalHeaderLabels(rows);
  for (int s = 0; s < fusion::kSensors && boards; ++s)
    for (int a = 0; a < 3; ++a) {
      double sum = 0;
      for (int b = 0; b < boards; ++b) {
        const double w = table_->weights[size_t(s)][size_t(b)][size_t(a)];
        sum += w;
        auto* item = grid_->item(b, s * 3 + a);
        if (!item) grid_->setItem(b, s * 3 + a, item = new QTableWidgetItem);
        item->setData(Qt::EditRole, w);
        item->setForeground(table_->isExcluded(size_t(b))
                                ? QColor(Qt::gray)
                                : sourceColor(table_->board_ids[size_t(b)]).darker(130));
      }
      auto* item = grid_->item(boards, s * 3 + a);
      if (!item) grid_->setItem(boards, s * 3 + a, item = new QTableWidgetItem);
      item->setFlags(Qt::ItemIsEnabled);
      item->setData(Qt::DisplayRole, QString::number(sum, 'f', 6));
      const bool ok = std::abs(sum - 1) <= fusion::kWeightSumTolerance;
      item->setBackground(ok ? QBrush() : QBrush(QColor(255, 200, 200)));
    }
  QString why;
  if (!table_)
    status_->setText(
        tr("No weights yet: run a characterization and press \"Compute weights\", "
           "or compare with a file."));
  else if (valid(&why))
    status_->setText(tr("Valid: %1 boards, method %2%3%4")
                         .arg(boards)
                         .arg(QString::fromLatin1(fusion::methodName(table_->method)))
                         .arg(table_->excluded.empty()
                                  ? QString()
                                  : tr(", excluded: %1")
                                        .arg(QString::fromStdString([this] {
                                          std::string s;
                                          for (const auto& id : table_->excluded)
                                            s += (s.empty() ? "" : " ") + id;
                                          return s;
                                        }())))
                         .arg(undo_->count() ? tr(", edited") : QString()));
  else
    status_->setText(tr("Not valid: %1").arg(why));
  status_->setStyleSheet(table_ && why.isEmpty() ? QString() : QStringLiteral("color: #b00000"));
  uploadBtn_->setEnabled(table_ && why.isEmpty());
  excludeBtn_->setEnabled(table_.has_value());
  updating_ = false;
}

void WeightsView::refreshMethods() {
  auto fill = [this](int row, const std::optional<fusion::WeightTable>& t, const QString& note) {
    using Fused = decltype(fusion::predictFused(std::declval<const fusion::WeightTable&>()));
    std::optional<Fused> fused;  // (clang 14 crashes on a value-initialised nested std::array)
    const bool have = t && !t->noise[0].empty();
    if (have) fused = fusion::predictFused(*t);
    int c = 0;
    for (Sensor s : {Sensor::Gyr, Sensor::Acc})
      for (int a = 0; a < 3; ++a, ++c) {
        auto* item = methods_->item(row, c);
        if (!item) methods_->setItem(row, c, item = new QTableWidgetItem);
        const std::optional<double> n =
            have ? (*fused)[size_t(s)][size_t(a)].N : std::optional<double>();
        item->setText(have && n ? QString::number(displayN(s, *n), 'g', 4) : QStringLiteral("–"));
      }
    auto* item = methods_->item(row, 6);
    if (!item) methods_->setItem(row, 6, item = new QTableWidgetItem);
    item->setText(note);
  };
  for (size_t i = 0; i < 3; ++i) {
    QString note = refused_[i];
    if (computed_[i])
      for (int s = 0; s < fusion::kSensors; ++s)
        if (!computed_[i]->note[size_t(s)].empty())
          note = QString::fromStdString(computed_[i]->note[size_t(s)]);
    fill(int(i), computed_[i],
         computed_[i] || !refused_[i].isEmpty() ? note : tr("no noise parameters"));
  }
  fill(3, table_, table_ && undo_->count() ? tr("with your edits") : QString());
}

void WeightsView::onCellChanged(int row, int col) {
  if (updating_ || !table_ || row >= int(table_->boards())) return;
  bool ok = false;
  const double w = grid_->item(row, col)->data(Qt::EditRole).toDouble(&ok);
  const double old = table_->weights[size_t(col / 3)][size_t(row)][size_t(col % 3)];
  if (!ok || w == old) {
    refreshGrid();
    return;
  }
  editWeight(Sensor(col / 3), row, col % 3, w);
}

void WeightsView::setReference(const fusion::WeightTable& t, const QString& name) {
  reference_ = t;
  if (!name.isEmpty()) referenceName_ = name;
  diffLabel_->setStyleSheet(QString());
  refreshDiff();
}

void WeightsView::showCompareError(const QString& message) {
  diffLabel_->setText(message);
  diffLabel_->setStyleSheet(QStringLiteral("color: #b00000"));
}

QString WeightsView::compareText() const { return diffLabel_->text(); }

bool WeightsView::loadReference(const QString& path, QString* error) {
  const auto t = readTableFile(path, error);
  if (!t) return false;
  setReference(*t, QFileInfo(path).fileName());
  return true;
}

double WeightsView::maxDifference() const {
  if (!table_ || !reference_ || reference_->boards() != table_->boards()) return kNaN;
  double m = 0;
  for (int s = 0; s < fusion::kSensors; ++s)
    for (size_t b = 0; b < table_->boards(); ++b)
      for (size_t a = 0; a < 3; ++a)
        m = std::max(
            m, std::abs(table_->weights[size_t(s)][b][a] - reference_->weights[size_t(s)][b][a]));
  return m;
}

void WeightsView::refreshDiff() {
  if (!reference_) {
    diff_->setRowCount(0);
    return;
  }
  if (!table_ || reference_->boards() != table_->boards()) {
    diff_->setRowCount(0);
    diffLabel_->setText(tr("%1 has %2 boards, this table %3: no cell-by-cell difference")
                            .arg(referenceName_)
                            .arg(reference_->boards())
                            .arg(table_ ? table_->boards() : 0));
    return;
  }
  const int boards = int(table_->boards());
  diff_->setRowCount(boards);
  QStringList rows;
  for (int b = 0; b < boards; ++b) rows << QString::fromStdString(table_->board_ids[size_t(b)]);
  diff_->setVerticalHeaderLabels(rows);
  const double m = maxDifference();
  for (int s = 0; s < fusion::kSensors; ++s)
    for (int b = 0; b < boards; ++b)
      for (int a = 0; a < 3; ++a) {
        const double d = table_->weights[size_t(s)][size_t(b)][size_t(a)] -
                         reference_->weights[size_t(s)][size_t(b)][size_t(a)];
        auto* item = diff_->item(b, s * 3 + a);
        if (!item) diff_->setItem(b, s * 3 + a, item = new QTableWidgetItem);
        item->setText(QString::asprintf("%+.6f", d));
        const int shade = m > 0 ? int(std::lround(120 * std::abs(d) / m)) : 0;
        item->setBackground(QColor(255, 255 - shade, 255 - shade));
      }
  diffLabel_->setText(tr("Difference against %1 (this − that): largest %2")
                          .arg(referenceName_.isEmpty() ? tr("the reference") : referenceName_)
                          .arg(m, 0, 'g', 4));
}

Result<std::vector<uint8_t>> WeightsView::blob() const {
  if (!table_) return Error{"no weight table"};
  return fusion::toBlob(*table_);
}

bool WeightsView::saveTo(const QString& path, fusion::WeightFormat f, QString* error) const {
  auto fail = [&](const std::string& why) {
    if (error) *error = tr("Cannot save %1: %2").arg(path, QString::fromStdString(why));
    return false;
  };
  if (!table_) return fail("no weight table");
  fusion::WeightEncodeOptions opt;
  opt.comment = "RIMU Station, fused IMU";
  auto encoded = fusion::encodeWeights(*table_, f, opt);
  if (!encoded) return fail(encoded.error().message);
  const std::string& bytes = *encoded;
  QFile out(path);
  if (!out.open(QIODevice::WriteOnly | QIODevice::Truncate))
    return fail(out.errorString().toStdString());
  if (out.write(bytes.data(), qint64(bytes.size())) != qint64(bytes.size()))
    return fail(out.errorString().toStdString());
  return true;
}

void WeightsView::saveInteractively() {
  const auto f = fusion::WeightFormat(format_->currentData().toInt());
  const QString path = QFileDialog::getSaveFileName(
      this, tr("Save weights"),
      QStringLiteral("weights") + QString::fromLatin1(fusion::weightCodec(f).suffix));
  if (path.isEmpty()) return;
  QString error;
  if (!saveTo(path, f, &error)) QMessageBox::warning(this, tr("Save weights"), error);
}

void WeightsView::loadReferenceInteractively() {
  const QString path =
      QFileDialog::getOpenFileName(this, tr("Compare with weight file"), QString(),
                                   tr("Weight files (*.json *.h *.bin);;All files (*)"));
  if (path.isEmpty()) return;
  QString error;
  if (!loadReference(path, &error)) QMessageBox::warning(this, tr("Compare"), error);
}

void WeightsView::requestUpload() {
  auto b = blob();
  if (!b) {
    showUploadResult(false, QString::fromStdString(b.error().message));
    return;
  }
  upload_->setText(tr("Uploading %1 bytes…").arg(b->size()));
  emit uploadRequested(QByteArray(reinterpret_cast<const char*>(b->data()), qsizetype(b->size())));
}

void WeightsView::showUploadResult(bool ok, const QString& message) {
  upload_->setText(ok ? tr("Uploaded and verified: %1").arg(message)
                      : tr("Upload failed: %1").arg(message));
  upload_->setStyleSheet(ok ? QStringLiteral("color: #006000") : QStringLiteral("color: #b00000"));
}

QString WeightsView::uploadText() const { return upload_->text(); }

}  // namespace rimu::widgets
