// SPDX-License-Identifier: GPL-3.0-or-later
// rimu.read: a recording (a file, a session directory, a directory of one
// .rimu) through record::RecordingReader, the CLI's reader, into NumPy arrays
// in SI units: one time vector per stream, the decoder's counters, a
// session's link gaps and flight annotations. The errors are `rimu decode`'s.
#include <algorithm>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "Bindings.h"
#include "Collector.h"
#include "Convert.h"
#include "formats/CsvDecoder.h"
#include "formats/FormatDetect.h"
#include "record/RecordingReader.h"

namespace rimu::python {

namespace {

py::ssize_t ss(size_t n) { return static_cast<py::ssize_t>(n); }

py::dict boardsDict(Collector::Boards&& b) {
  const py::ssize_t n = ss(b.t_s.size()), w = ss(b.width);
  py::dict d;
  py::list ids;
  for (py::ssize_t k = 0; k < w; ++k) ids.append("b" + std::to_string(k + 1));
  d["ids"] = ids;
  d["t_s"] = toArray(std::move(b.t_s));
  d["t_us"] = toArray(std::move(b.t_us));
  d["seq"] = toArray(std::move(b.seq));
  d["gyr_radps"] = toArray(std::move(b.gyr), {n, w, 3});
  d["acc_mps2"] = toArray(std::move(b.acc), {n, w, 3});
  d["mag_uT"] = toArray(std::move(b.mag), {n, w, 3});
  d["temp_degC"] = toArray(std::move(b.temp), {n, w});
  d["status"] = toArray(std::move(b.status), {n, w});
  return d;
}

py::dict stimDict(Collector::Stim&& s) {
  const py::ssize_t n = ss(s.t_s.size());
  const bool gyrInc = !s.gyr_inc.empty() && s.gyr_inc.front(), accInc = !s.acc_inc.empty() && s.acc_inc.front();
  py::dict d;
  d["t_s"] = toArray(std::move(s.t_s));
  d["seq"] = toArray(std::move(s.seq));
  d["id"] = toArray(std::move(s.id));
  d["counter"] = toArray(std::move(s.counter));
  d["latency_s"] = toArray(std::move(s.latency_s));
  // Rate outputs in rad/s and m/s^2, incremental ones per sample in rad and m/s.
  d[gyrInc ? "dang_rad" : "gyr_radps"] = toArray(std::move(s.gyr), {n, 3});
  d[accInc ? "dvel_mps" : "acc_mps2"] = toArray(std::move(s.acc), {n, 3});
  d["incl_mps2"] = toArray(std::move(s.incl), {n, 3});
  d["temp_degC"] = toArray(std::move(s.temp), {n, 9});
  d["aux"] = toArray(std::move(s.aux));
  d["gyr_status"] = toArray(std::move(s.gyr_status));
  d["acc_status"] = toArray(std::move(s.acc_status));
  d["incl_status"] = toArray(std::move(s.incl_status));
  d["gyr_output"] = gyrInc ? "increment" : "rate";
  d["acc_output"] = accInc ? "increment" : "rate";
  return d;
}

py::dict ahrsDict(Collector::Ahrs&& a) {
  const py::ssize_t n = ss(a.t_s.size());
  py::dict d;
  d["t_s"] = toArray(std::move(a.t_s));
  d["seq"] = toArray(std::move(a.seq));
  d["heading_deg"] = toArray(std::move(a.heading));
  d["pitch_deg"] = toArray(std::move(a.pitch));
  d["roll_deg"] = toArray(std::move(a.roll));
  d["mag_uT"] = toArray(std::move(a.mag), {n, 3});
  d["status"] = toArray(std::move(a.status));
  return d;
}

py::dict imuDict(Collector::Imu&& s) {
  const py::ssize_t n = ss(s.t_s.size());
  py::dict d;
  d["t_s"] = toArray(std::move(s.t_s));
  d["index"] = toArray(std::move(s.index));
  d["gyr_radps"] = toArray(std::move(s.gyr), {n, 3});
  d["acc_mps2"] = toArray(std::move(s.acc), {n, 3});
  d["mag_uT"] = toArray(std::move(s.mag), {n, 3});
  d["temp_degC"] = toArray(std::move(s.temp));
  return d;
}

py::dict infoDict(const DeviceInfo& i) {
  py::dict d;
  d["rate_hz"] = i.rate_hz;
  d["ahrs_rate_hz"] = i.ahrs_rate_hz;
  d["firmware"] = std::to_string(i.fw_major) + "." + std::to_string(i.fw_minor) + "." +
                  std::to_string(i.fw_patch);
  d["firmware_build"] = i.fw_build;
  d["serial"] = i.device_serial;
  d["has_stim300"] = i.hasStim();
  d["has_ahrs"] = i.hasAhrs();
  d["stim300_acc_range_g"] = i.stim_acc_range_g;
  py::list boards;
  for (const BoardInfo& b : i.boards) {
    py::dict e;
    e["serial"] = b.serial;
    e["face"] = b.face;
    e["acc_fs_g"] = b.acc_fs_g;
    e["gyr_fs_dps"] = b.gyr_fs_dps;
    e["mag_fs_gauss"] = b.mag_fs_gauss;
    boards.append(e);
  }
  d["boards"] = boards;
  return d;
}

py::dict statsDict(const DecodeStats& s) {
  py::dict d;
  d["frames"] = s.frames;
  d["crc_errors"] = s.crc_errors;
  d["gaps"] = s.gaps;
  d["skipped_bytes"] = s.skipped_bytes;
  d["unknown_packets"] = s.unknown_packets;
  d["truncated"] = s.truncated;
  d["lost_packets"] = s.lost_packets;
  d["malformed"] = s.malformed;
  d["held_dropped"] = s.held_dropped;
  d["invalid_samples"] = s.invalid_samples;
  d["first_problem"] = s.first_problem;
  return d;
}

py::dict read(const py::object& pathLike, const std::string& format, double rate,
              const std::string& csv_columns, const std::string& csv_units,
              int stim300_acc_range_g, int threads) {
  const std::string path = fspath(pathLike);
  const auto fmt = inputOptions("decode", format, rate, csv_columns, csv_units, stim300_acc_range_g);
  if (threads < 0 || threads > 1024)
    raise("rimu.read: threads " + std::to_string(threads) +
          " is out of range (expected 0 = as many as help, or 1 to 1024)");
  const bool two = threads == 0 ? std::thread::hardware_concurrency() >= 2 : threads >= 2;
  auto holder = std::make_unique<Collector>();  // its columns stage 4 KiB each: not on the stack
  Collector& sink = *holder;
  std::optional<Error> error;
  std::optional<record::RecordingReader> reader;
  int decodeThreads = 1;
  {
    py::gil_scoped_release release;
    auto r = record::RecordingReader::open(path, fmt.first, fmt.second);
    if (!r) {
      error = Error{"rimu decode: " + r.error().message};
    } else {
      reader.emplace(std::move(*r));
      // A long RIMU recording in two halves on two threads (checked at the
      // seam, RecordingReader::decodeSplit), the second half's columns then
      // appended to the first's.
      if (!two) {
        if (auto st = reader->decodeInto(sink); !st) error = Error{"rimu decode: " + st.error().message};
      } else {
        auto later = std::make_unique<Collector>(Collector::kSlots);
        auto split = reader->decodeSplit(sink, *later);
        if (!split)
          error = Error{"rimu decode: " + split.error().message};
        else if (*split) {
          sink.absorb(*later);
          decodeThreads = 2;
        }
      }
    }
  }
  if (error) raise(error->message);
  const DecodeStats& st = reader->decoder().stats();
  const std::string fmtName = formats::formatName(reader->format());
  if (st.frames == 0)
    raise("rimu decode: " + reader->path() + ": no frames decoded (is it really " + fmtName +
          "? see the counters above)");

  py::dict out;
  out["path"] = reader->path();
  out["format"] = fmtName;
  out["stats"] = statsDict(st);
  out["decode_threads"] = decodeThreads;
  py::list ignored;  // a generic CSV's columns that were not used
  if (auto* csv = dynamic_cast<CsvDecoder*>(&reader->decoder()))
    for (const auto& c : csv->ignoredColumns()) ignored.append(c);
  out["ignored_columns"] = ignored;
  py::list gaps, notes, events;
  for (const auto& g : reader->gaps()) {
    py::dict e;
    e["start_s"] = g.start_s;
    e["end_s"] = g.end_s;
    e["reason"] = g.reason;
    e["stream_offset"] = g.stream_offset;
    gaps.append(e);
  }
  for (const auto& a : reader->annotations()) {
    py::dict e;
    e["t_s"] = a.t_s;
    e["device_t_s"] = a.device_t_s ? py::object(py::float_(*a.device_t_s)) : py::object(py::none());
    e["text"] = a.text;
    notes.append(e);
  }
  for (const auto& ev : sink.events) {
    py::dict e;
    e["t_s"] = ev.t_s;
    e["seq"] = ev.seq;
    e["severity"] = ev.severity;
    e["text"] = ev.text;
    events.append(e);
  }
  out["gaps"] = gaps;
  out["annotations"] = notes;
  out["events"] = events;
  out["device_info"] = sink.info ? py::object(infoDict(*sink.info)) : py::object(py::none());
  if (!sink.boards.t_s.empty()) out["boards"] = boardsDict(std::move(sink.boards));
  if (!sink.stim.t_s.empty()) out["stim300"] = stimDict(std::move(sink.stim));
  if (!sink.ahrs.t_s.empty()) out["ahrs"] = ahrsDict(std::move(sink.ahrs));
  if (!sink.imu.t_s.empty()) out["imu"] = imuDict(std::move(sink.imu));
  if (!sink.fused.t_s.empty()) out["fused"] = fusedDict(std::move(sink.fused));
  if (!sink.device_fused.seq.empty())
    out["device_fused"] = deviceFusedDict(std::move(sink.device_fused));
  if (!sink.link.t_s.empty()) out["link_stats"] = linkDict(std::move(sink.link));
  return out;
}

}  // namespace

std::pair<formats::Format, formats::DecoderOptions> inputOptions(const std::string& command,
                                                               const std::string& format,
                                                               double rate,
                                                               const std::string& csv_columns,
                                                               const std::string& csv_units,
                                                               int stim300_acc_range_g) {
  auto fmt = formats::parseFormat(format);
  if (!fmt) raise(notOneOf(command, "--format", format, formats::formatChoices()));
  formats::DecoderOptions opt;
  if (stim300_acc_range_g < 5 || stim300_acc_range_g > 80)
    raise(outOfRange(command, "--stim300-acc-range", stim300_acc_range_g, 5, 80));
  if (stim300_acc_range_g != 5 && stim300_acc_range_g != 10 && stim300_acc_range_g != 30 &&
      stim300_acc_range_g != 80)
    raise("rimu " + command + ": --stim300-acc-range must be 5, 10, 30 or 80 (g)");
  opt.stim300.acc_range_g = stim300_acc_range_g;
  if (!std::isfinite(rate) || rate < 0 || rate > 1e7)
    raise(outOfRange(command, "--rate", rate, 0, 1e7));
  opt.csv = take(CsvDecoder::makeOptions(csv_columns, csv_units, rate), "rimu " + command + ": ");

  return {*fmt, opt};
}

py::dict deviceFusedDict(Collector::DeviceFusedCols&& f) {
  py::dict d = fusedDict(std::move(f.fused));
  d["frame_seq"] = d["seq"];  // the sensor frame's seq; "seq" is the FUSED packet's own
  d["seq"] = toArray(std::move(f.seq));
  d["weights_crc"] = toArray(std::move(f.weights_crc));
  return d;
}

py::dict linkDict(Collector::Link&& l) {
  py::dict d;
  d["t_s"] = toArray(std::move(l.t_s));
  d["seq"] = toArray(std::move(l.seq));
  d["dropped_packets"] = toArray(std::move(l.dropped_packets));
  d["dropped_bytes"] = toArray(std::move(l.dropped_bytes));
  d["sent_packets"] = toArray(std::move(l.sent_packets));
  d["fifo_bytes"] = toArray(std::move(l.fifo_bytes));
  d["fifo_high_water"] = toArray(std::move(l.fifo_high_water));
  return d;
}

py::dict fusedDict(Collector::Fused&& f) {
  auto ss = [](size_t n) { return static_cast<py::ssize_t>(n); };
  const py::ssize_t n = ss(f.t_s.size());
  py::dict d;
  d["t_s"] = toArray(std::move(f.t_s));
  d["seq"] = toArray(std::move(f.seq));
  d["gyr_radps"] = toArray(std::move(f.gyr), {n, 3});
  d["acc_mps2"] = toArray(std::move(f.acc), {n, 3});
  d["mag_uT"] = toArray(std::move(f.mag), {n, 3});
  d["used"] = toArray(std::move(f.used), {n, 3, 3});
  return d;
}

void bindRead(py::module_& m) {
  m.def("read", &read, py::arg("path"), py::arg("format") = "auto", py::arg("rate") = 0.0,
        py::arg("csv_columns") = "", py::arg("csv_units") = "", py::arg("stim300_acc_range_g") = 10,
        py::arg("threads") = 0,
        R"doc(Every stream of a recording as NumPy arrays in SI units (rimu decode).

path     a file (RIMU .rimu, raw STIM300, ST DataLog CSV, generic or RIMU CSV), a session
         directory (its manifest names the stream) or a directory holding one .rimu
format   "auto" (detected from the first bytes; default), "rimu", "stim300", "st-datalog", "csv",
         "rimu-csv"
rate, csv_columns, csv_units, stim300_acc_range_g   the CLI's --rate, --csv-columns,
         --csv-units, --stim300-acc-range
threads  0 (default: two when the machine has two cores or more) or 1 to 1024: a RIMU
         recording of 8 MiB or more is decoded in two halves on two threads (more do not
         help), the second decoder checked to reach the seam in the first's state; the
         arrays are identical to threads=1's. Freed arrays' memory (up to 1 GiB) is kept for
         the next read (writing fresh memory costs more than decoding).

Returns a dict: path, format, decode_threads (2 when the two-thread decode was used), stats
(the decoder's counters: frames, crc_errors, gaps,
skipped_bytes, unknown_packets, truncated, lost_packets, malformed, held_dropped,
invalid_samples, first_problem), gaps (a session's link gaps: start_s, end_s, reason,
stream_offset), annotations, events, device_info (or None), and one dict per stream present:
  boards   t_s (N,), t_us, seq, ids ["b1", ...], gyr_radps (N, B, 3), acc_mps2 (N, B, 3),
           mag_uT (N, B, 3), temp_degC (N, B), status (N, B) - board axes
  stim300  t_s, seq, id, counter, latency_s, gyr_radps or dang_rad (N, 3), acc_mps2 or
           dvel_mps (N, 3), incl (N, 3), temp_degC (N, 9), aux, *_status, gyr_output, acc_output
  ahrs     t_s, seq, heading_deg, pitch_deg, roll_deg, mag_uT (N, 3), status
  imu      (generic CSV) t_s, index, gyr_radps, acc_mps2, mag_uT (N, 3), temp_degC
  fused    t_s, seq, gyr_radps, acc_mps2, mag_uT (N, 3), used (N, 3, 3) board bit masks
  device_fused  the device's own fused IMU (FUSED packets of firmware/, body frame, float32 on
           the wire): t_s, seq, frame_seq (the SENSOR_FRAME it fused), weights_crc (CRC-32 of
           the table used, 0: equal weights), gyr_radps, acc_mps2, mag_uT (N, 3), used
           (N, 3, 3) board bit masks
  link_stats  the device's output FIFO counters (LINK_STATS, once a second): t_s, seq,
           dropped_packets, dropped_bytes, sent_packets, fifo_bytes, fifo_high_water
Missing values are NaN. Decoding runs without the GIL. Raises rimu.Error with the message
`rimu decode` prints for the same input.)doc");
}

}  // namespace rimu::python
