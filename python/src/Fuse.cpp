// SPDX-License-Identifier: GPL-3.0-or-later
// rimu.fuse: a cube recording through the redundant-IMU fusion with fault
// detection and isolation (core/fusion/Fuser.h), as `rimu fuse` runs it: the
// fused samples as NumPy arrays and the isolation / restoration events.
#include <memory>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "Bindings.h"
#include "Collector.h"
#include "Convert.h"
#include "common/Files.h"
#include "fusion/Fuser.h"
#include "fusion/WeightFiles.h"
#include "record/RecordingReader.h"

namespace rimu::python {

namespace {

// Decoder output -> fusion (the CLI's InSink without the comparison).
struct InSink : FrameSink {
  fusion::Fuser* fuser = nullptr;
  uint64_t frames = 0;
  void onDeviceInfo(const DeviceInfo& i) override { fuser->onDeviceInfo(i); }
  void onSensorFrame(const SensorFrame& f) override {
    ++frames;
    fuser->onSensorFrame(f);
  }
};

py::dict fuse(const py::object& inputPath, const py::object& weightsPath,
              const py::object& mountingPath, bool lever_arm, bool fdi, double false_alarm,
              double restore, const std::string& format, double rate,
              const std::string& csv_columns, const std::string& csv_units,
              int stim300_acc_range_g) {
  // `rimu fuse`'s checks, in its order, with its messages.
  if (!(false_alarm >= 1e-300 && false_alarm <= 0.5))
    raise(outOfRange("fuse", "--false-alarm", false_alarm, 1e-300, 0.5));
  if (!(restore >= 0 && restore <= 1e6)) raise(outOfRange("fuse", "--restore", restore, 0, 1e6));
  const auto [fmt, decoderOptions] =
      inputOptions("fuse", format, rate, csv_columns, csv_units, stim300_acc_range_g);
  const std::string wPath = fspath(weightsPath);
  const std::string wText = take(readWholeFile(wPath), "rimu fuse: ");
  const fusion::WeightTable table =
      take(fusion::readWeightTable(wText), "rimu fuse: " + wPath + ": ");
  fusion::Mounting mounting = fusion::Mounting::defaultCube(int(table.boards()));
  if (!mountingPath.is_none()) {
    const std::string mp = fspath(mountingPath);
    const std::string mt = take(readWholeFile(mp), "rimu fuse: ");
    mounting = take(fusion::Mounting::parse(mt), "rimu fuse: " + mp + ": ");
  }
  const std::string path = fspath(inputPath);
  auto holder = std::make_unique<Collector>();  // the fused samples (columns stage 4 KiB each)
  Collector& out = *holder;
  fusion::FuserOptions fo;
  fo.lever_arm = lever_arm;
  fo.fdi.enabled = fdi;
  fo.fdi.false_alarm = false_alarm;
  fo.fdi.restore_s = restore;

  std::string error;
  std::unique_ptr<fusion::Fuser> fuser;
  std::optional<record::RecordingReader> reader;
  InSink in;
  {
    py::gil_scoped_release release;
    if (auto r = record::RecordingReader::open(path, fmt, decoderOptions); !r) {
      error = "rimu fuse: " + r.error().message;
    } else if (auto f = fusion::Fuser::create(mounting, table, fo, &out); !f) {
      error = "rimu fuse: " + f.error().message;
    } else {
      reader.emplace(std::move(*r));
      fuser = std::move(*f);
      in.fuser = fuser.get();
      if (auto st = reader->decodeInto(in); !st) error = "rimu fuse: " + st.error().message;
      fuser->finish();
    }
  }
  if (!error.empty()) raise(error);
  if (in.frames == 0)
    raise("rimu fuse: " + reader->path() + ": no sensor frames (is it a cube recording? format " +
          formats::formatName(reader->format()) + ")");

  static const char* const kSensorNames[3] = {"gyr", "acc", "mag"};
  std::vector<double> t;
  std::vector<int64_t> axis;
  py::list board, sensor, event, reason;
  for (const auto& e : fuser->events()) {
    t.push_back(e.t_s);
    board.append(size_t(e.board) < mounting.boards.size() ? mounting.boards[size_t(e.board)].id
                                                          : "b" + std::to_string(e.board + 1));
    sensor.append(kSensorNames[int(e.sensor)]);
    axis.push_back(e.axis);
    event.append(e.isolated ? "isolated" : "restored");
    reason.append(fusion::faultReasonName(e.reason));
  }
  py::dict events;
  events["t_s"] = toArray(std::move(t));
  events["board"] = board;
  events["sensor"] = sensor;
  events["axis"] = toArray(std::move(axis));
  events["event"] = event;
  events["reason"] = reason;

  py::dict result;
  result["path"] = reader->path();
  result["format"] = formats::formatName(reader->format());
  result["samples"] = fuser->samples();
  result["fused"] = fusedDict(std::move(out.fused));
  result["events"] = events;
  const DecodeStats& st = reader->decoder().stats();
  py::dict stats;
  stats["frames"] = st.frames;
  stats["crc_errors"] = st.crc_errors;
  stats["gaps"] = st.gaps;
  stats["first_problem"] = st.first_problem;
  result["stats"] = stats;
  return result;
}

}  // namespace

void bindFuse(py::module_& m) {
  m.def("fuse", &fuse, py::arg("path"), py::arg("weights"), py::arg("mounting") = py::none(),
        py::arg("lever_arm") = true, py::arg("fdi") = true, py::arg("false_alarm") = 1e-9,
        py::arg("restore") = 5.0, py::arg("format") = "auto", py::arg("rate") = 0.0,
        py::arg("csv_columns") = "", py::arg("csv_units") = "",
        py::arg("stim300_acc_range_g") = 10,
        R"doc(Fuse a cube recording's boards into one body-frame IMU with fault detection (rimu fuse).

path         the recording (as rimu.read)
weights      weight table: JSON, C header or blob (rimu.weights' table written out, rimu export)
mounting     mounting file (docs/fusion.md); None: the reference cube
lever_arm    compensate the accelerometers' lever arm (default True; the CLI's --no-lever-arm)
fdi          the chi-squared consistency test (default True; --no-fdi: dropout, clipping and
             stuck values are still excluded)
false_alarm  false-alarm probability of one window test (default 1e-9)
restore      seconds an isolated board axis must behave before it returns (default 5)
format, rate, csv_columns, csv_units, stim300_acc_range_g   as rimu.read

Returns a dict: fused (t_s, seq, gyr_radps, acc_mps2, mag_uT (N, 3), used (N, 3, 3) bit masks of
the boards that took part), events (t_s, board, sensor, axis, event "isolated"/"restored",
reason), samples, path, format, stats. Runs without the GIL. Raises rimu.Error with the
message `rimu fuse` prints for the same input.)doc");
}

}  // namespace rimu::python
