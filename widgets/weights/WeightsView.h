// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The weights view: the weight table per board x sensor x body axis
// (core/fusion/WeightTable.h); a method selector (paper, inverse-variance,
// equal) with the predicted fused noise of each method and of the edited
// table; editing with undo/redo (QUndoStack) and an undoable "normalise";
// excluding a bad board (undoable: weight 0, the others renormalised);
// the difference against another table read from a file (json, C header or
// blob); save / export in every format of core/fusion/WeightFiles; "upload
// to device", which the owner carries out (blob through the source, read
// back and compared) and reports with showUploadResult().
#include <QWidget>
#include <array>
#include <optional>

#include "fusion/Mounting.h"
#include "fusion/WeightFiles.h"
#include "fusion/WeightTable.h"

class QComboBox;
class QLabel;
class QPushButton;
class QTableWidget;
class QUndoStack;

namespace rimu::widgets {

class WeightsView : public QWidget {
  Q_OBJECT
 public:
  explicit WeightsView(QWidget* parent = nullptr);

  // Noise parameters (from a characterization) and the mounting: every
  // method is computed, the selected one shown. Errors of a method are shown
  // next to it, not raised.
  void setNoise(const fusion::NoiseSet& noise, const fusion::Mounting& mounting);
  // A table from elsewhere (a file): shown as is, undo history cleared.
  void setTable(const fusion::WeightTable& t);
  // "Open…": a weight file (json, C header or blob, by its content) becomes
  // the table; false with the reason (file and what is wrong), table kept.
  bool openTable(const QString& path, QString* error = nullptr);
  bool hasTable() const { return table_.has_value(); }
  const fusion::WeightTable& table() const { return *table_; }

  void setMethod(fusion::Method m);
  fusion::Method method() const;
  // "0.137 deg/sqrt(h) ..." or the reason the method is refused.
  QString predictionText(fusion::Method m) const;

  // A user's edit of one cell (undoable); false if out of range.
  bool editWeight(fusion::Sensor s, int board, int axis, double w);
  // Scales every axis to sum 1 (undoable).
  void normalize();
  // Leaves a bad board out (undoable): weight 0 for every sensor and axis,
  // the others renormalised (fusion::excludeBoards). The "Exclude board"
  // button does it for the board of the selected row. False with the reason
  // (no table, the last board left, ...).
  bool excludeBoard(int board, QString* error = nullptr);
  QUndoStack* undoStack() const { return undo_; }
  // Every axis sums to 1 and every weight is positive (validate()).
  bool valid(QString* why = nullptr) const;

  // The table to compare with; its difference is shown per cell.
  bool loadReference(const QString& path, QString* error = nullptr);
  // `name` says what it is in the difference's caption ("the device's table").
  void setReference(const fusion::WeightTable& t, const QString& name = {});
  // Why a comparison could not be made (the device did not answer, ...):
  // shown in red where the difference's caption goes; the last table kept.
  void showCompareError(const QString& message);
  QString compareText() const;
  // Largest |this - reference| over all cells (NaN without a reference or
  // when the board counts differ).
  double maxDifference() const;

  bool saveTo(const QString& path, fusion::WeightFormat f, QString* error = nullptr) const;
  // The blob the upload sends.
  Result<std::vector<uint8_t>> blob() const;
  void showUploadResult(bool ok, const QString& message);
  QString uploadText() const;

  // A line above the table (e.g. "Computing weights was cancelled …"); empty
  // hides it. A new table (setNoise, setTable) clears it.
  void showNote(const QString& text);
  QString noteText() const;

  QTableWidget* weightTable() const { return grid_; }
  QTableWidget* methodTable() const { return methods_; }
  QTableWidget* differenceTable() const { return diff_; }

 signals:
  void uploadRequested(const QByteArray& blob);
  // "Compare with device" (the owner reads the device's table: READ_WEIGHTS)
  // and "Compare with catalog…" (the owner offers the catalog's tables);
  // both answer with setReference() or showCompareError().
  void compareDeviceRequested();
  void compareCatalogRequested();

 private:
  friend class SetWeightsCommand;
  friend class SetTableCommand;
  void applyTable(const fusion::WeightTable& t);
  void excludeSelected();
  void applyWeights(const std::array<std::vector<std::array<double, 3>>, fusion::kSensors>& w);
  void showMethod();
  void refreshGrid();
  void refreshMethods();
  void refreshDiff();
  void onCellChanged(int row, int col);
  void saveInteractively();
  void loadReferenceInteractively();
  void openInteractively();
  // A weight file's table, or nullopt with the message (file and reason).
  std::optional<fusion::WeightTable> readTableFile(const QString& path, QString* error) const;
  void requestUpload();

  std::array<std::optional<fusion::WeightTable>, 3> computed_;  // per Method
  std::array<QString, 3> refused_;
  std::optional<fusion::WeightTable> table_;
  std::optional<fusion::WeightTable> reference_;
  QString referenceName_;
  QComboBox* method_;
  QComboBox* format_;
  QTableWidget* grid_;
  QTableWidget* methods_;
  QTableWidget* diff_;
  QLabel* status_;
  QLabel* note_;
  QLabel* upload_;
  QLabel* diffLabel_;
  QPushButton* uploadBtn_;
  QPushButton* excludeBtn_;
  QUndoStack* undo_;
  bool updating_ = false;
};

}  // namespace rimu::widgets
