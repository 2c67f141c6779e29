// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What the functions that read a recording share (rimu.read, rimu.fuse): the
// input options of every reading command, checked as the CLI checks them,
// and the FrameSink that keeps every frame as NumPy-ready columns.
#include <algorithm>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "Convert.h"
#include "formats/FormatDetect.h"
#include "protocol/Frames.h"

namespace rimu::python {

// --format, --rate, --csv-columns, --csv-units, --stim300-acc-range in the
// order and with the messages of `rimu COMMAND` (app/cli/InputFile.cpp).
std::pair<formats::Format, formats::DecoderOptions> inputOptions(const std::string& command,
                                                               const std::string& format,
                                                               double rate,
                                                               const std::string& csv_columns,
                                                               const std::string& csv_units,
                                                               int stim300_acc_range_g);

inline void put3(Column<double>& v, const Vec3& a) {
  double* p = v.claim(3);
  p[0] = a[0];
  p[1] = a[1];
  p[2] = a[2];
}

// Each stream's columns, listed once (`columns()`), for what treats them all
// alike: appending a split decode's second half.
template <class... C>
void appendColumns(const std::tuple<C&...>& to, const std::tuple<C&...>& from) {
  [&]<size_t... I>(std::index_sequence<I...>) {
    (std::get<I>(to).append(std::get<I>(from)), ...);
  }(std::index_sequence_for<C...>{});
}

// Every frame kept, column by column (frame-major rows, so each append is contiguous).
class Collector : public FrameSink {
  SlotScope slots_;  // first member: the columns below number from slotBase in member order

 public:
  // Slots of one Collector's columns; a second one alive at the same time (a
  // split decode's second half) starts at kSlots.
  static constexpr unsigned kSlots = 64;
  explicit Collector(unsigned slotBase = 0) : slots_(slotBase) {}
  struct Boards {
    size_t width = 0;  // boards per row: the most any frame had
    Column<double> t_s, gyr, acc, mag, temp;
    Column<uint64_t> t_us;
    Column<uint32_t> seq;
    Column<uint8_t> status;
    auto columns() { return std::tie(t_s, gyr, acc, mag, temp, t_us, seq, status); }
  } boards;
  struct Stim {
    Column<double> t_s, latency_s, gyr, acc, incl, temp, aux;
    Column<uint32_t> seq;
    Column<uint8_t> id, counter, gyr_status, acc_status, incl_status, gyr_inc, acc_inc;
    auto columns() {
      return std::tie(t_s, latency_s, gyr, acc, incl, temp, aux, seq, id, counter, gyr_status,
                      acc_status, incl_status, gyr_inc, acc_inc);
    }
  } stim;
  struct Ahrs {
    Column<double> t_s, heading, pitch, roll, mag;
    Column<uint32_t> seq;
    Column<uint8_t> status;
    auto columns() { return std::tie(t_s, heading, pitch, roll, mag, seq, status); }
  } ahrs;
  struct Imu {
    Column<double> t_s, gyr, acc, mag, temp;
    Column<uint64_t> index;
    auto columns() { return std::tie(t_s, gyr, acc, mag, temp, index); }
  } imu;
  struct Fused {
    Column<double> t_s, gyr, acc, mag;
    Column<uint32_t> seq, used;
    auto columns() { return std::tie(t_s, gyr, acc, mag, seq, used); }
  } fused;
  // The device's own fused IMU (FUSED packets, docs/protocol.md section 5a).
  struct DeviceFusedCols {
    Fused fused;  // its seq: the sensor frame's (FusedSample.seq = frame_seq)
    Column<uint32_t> seq, weights_crc;  // the FUSED packet's own seq, the table's CRC
    auto columns() { return std::tuple_cat(fused.columns(), std::tie(seq, weights_crc)); }
  } device_fused;
  // The device's output FIFO counters (LINK_STATS packets, section 5b).
  struct Link {
    Column<double> t_s;
    Column<uint32_t> seq, dropped_packets, dropped_bytes, sent_packets, fifo_bytes,
        fifo_high_water;
    auto columns() {
      return std::tie(t_s, seq, dropped_packets, dropped_bytes, sent_packets, fifo_bytes,
                      fifo_high_water);
    }
  } link;
  std::optional<DeviceInfo> info;
  std::vector<DeviceEvent> events;

  void onDeviceInfo(const DeviceInfo& i) override {
    if (!info) info = i;
  }
  void onSensorFrame(const SensorFrame& f) override {
    Boards& b = boards;
    if (static_cast<size_t>(f.n_boards) > b.width) widen(static_cast<size_t>(f.n_boards));
    b.t_s.push_back(f.t_s);
    b.t_us.push_back(f.t_us);
    b.seq.push_back(f.seq);
    for (size_t k = 0; k < b.width; ++k) {
      const BoardSample& s = f.boards[k];
      const bool there = k < static_cast<size_t>(f.n_boards);
      put3(b.gyr, there ? s.gyr_radps : kNaN3);
      put3(b.acc, there ? s.acc_mps2 : kNaN3);
      put3(b.mag, there ? s.mag_uT : kNaN3);
      b.temp.push_back(there ? s.temp_degC : kNaN);
      b.status.push_back(there ? s.status : 0);
    }
  }
  void onStimSample(const StimSample& s) override {
    Stim& d = stim;
    d.t_s.push_back(s.t_s);
    d.seq.push_back(s.seq);
    d.id.push_back(s.id);
    d.counter.push_back(s.counter);
    d.latency_s.push_back(s.latency_s);
    put3(d.gyr, s.gyr);
    put3(d.acc, s.acc);
    put3(d.incl, s.incl);
    std::copy(s.temp_degC.begin(), s.temp_degC.end(), d.temp.claim(s.temp_degC.size()));
    d.aux.push_back(s.aux);
    d.gyr_status.push_back(s.gyr_status);
    d.acc_status.push_back(s.acc_status);
    d.incl_status.push_back(s.incl_status);
    d.gyr_inc.push_back(s.gyr_output == StimOutput::Increment ? 1 : 0);
    d.acc_inc.push_back(s.acc_output == StimOutput::Increment ? 1 : 0);
  }
  void onAhrsSample(const AhrsSample& a) override {
    ahrs.t_s.push_back(a.t_s);
    ahrs.seq.push_back(a.seq);
    ahrs.heading.push_back(a.heading_deg);
    ahrs.pitch.push_back(a.pitch_deg);
    ahrs.roll.push_back(a.roll_deg);
    put3(ahrs.mag, a.mag_uT);
    ahrs.status.push_back(a.status);
  }
  void onImuSample(const ImuSample& s) override {
    imu.t_s.push_back(s.t_s);
    imu.index.push_back(s.index);
    put3(imu.gyr, s.gyr_radps);
    put3(imu.acc, s.acc_mps2);
    put3(imu.mag, s.mag_uT);
    imu.temp.push_back(s.temp_degC);
  }
  void onFusedSample(const FusedSample& s) override { append(fused, s); }
  void onDeviceFused(const DeviceFused& d) override {
    append(device_fused.fused, d.fused);
    device_fused.seq.push_back(d.seq);
    device_fused.weights_crc.push_back(d.weights_crc);
  }
  void onLinkStats(const LinkStats& l) override {
    link.t_s.push_back(l.t_s);
    link.seq.push_back(l.seq);
    link.dropped_packets.push_back(l.dropped_packets);
    link.dropped_bytes.push_back(l.dropped_bytes);
    link.sent_packets.push_back(l.sent_packets);
    link.fifo_bytes.push_back(l.fifo_bytes);
    link.fifo_high_water.push_back(l.fifo_high_water);
  }
  void onEvent(const DeviceEvent& e) override { events.push_back(e); }

  // What `later` collected, after this one's (the second half of a split
  // decode): every column appended, the rows re-laid first if the two
  // halves' widest frames differ, the first DEVICE_INFO kept.
  void absorb(Collector& later) {
    if (later.boards.width > boards.width) widen(later.boards.width);
    if (boards.width > later.boards.width && !later.boards.t_s.empty()) later.widen(boards.width);
    appendColumns(boards.columns(), later.boards.columns());
    appendColumns(stim.columns(), later.stim.columns());
    appendColumns(ahrs.columns(), later.ahrs.columns());
    appendColumns(imu.columns(), later.imu.columns());
    appendColumns(fused.columns(), later.fused.columns());
    appendColumns(device_fused.columns(), later.device_fused.columns());
    appendColumns(link.columns(), later.link.columns());
    if (!info) info = later.info;
    events.insert(events.end(), later.events.begin(), later.events.end());
  }

 private:
  static void append(Fused& c, const FusedSample& s) {
    c.t_s.push_back(s.t_s);
    c.seq.push_back(s.seq);
    put3(c.gyr, s.gyr_radps);
    put3(c.acc, s.acc_mps2);
    put3(c.mag, s.mag_uT);
    for (const auto& sensor : s.used) c.used.append(sensor.begin(), sensor.end());
  }
  // A frame with more boards than the rows so far: re-lay the rows at the new width.
  void widen(size_t w) {
    Boards& b = boards;
    const size_t rows = b.t_s.size(), old = b.width;
    auto relay = [&](auto& v, size_t per, auto fill) {
      v.resize(rows * w * per, fill);
      auto* p = v.data();
      for (size_t r = rows; r-- > 0;) {  // from the last row: nothing is overwritten unread
        std::copy_backward(p + r * old * per, p + (r + 1) * old * per, p + r * w * per + old * per);
        std::fill(p + r * w * per + old * per, p + (r + 1) * w * per, fill);
      }
    };
    relay(b.gyr, 3, kNaN);
    relay(b.acc, 3, kNaN);
    relay(b.mag, 3, kNaN);
    relay(b.temp, 1, kNaN);
    relay(b.status, 1, uint8_t{0});
    b.width = w;
  }
};

// Every column has a slot of its own (the block cache, Convert.h).
template <class S>
constexpr size_t columnCount() {
  return std::tuple_size_v<decltype(std::declval<S&>().columns())>;
}
static_assert(columnCount<Collector::Boards>() + columnCount<Collector::Stim>() +
                      columnCount<Collector::Ahrs>() + columnCount<Collector::Imu>() +
                      columnCount<Collector::Fused>() + columnCount<Collector::DeviceFusedCols>() +
                      columnCount<Collector::Link>() <=
                  Collector::kSlots,
              "more columns than a Collector's slots");

// The fused stream as a dict of arrays (t_s, seq, gyr_radps, acc_mps2, mag_uT, used).
py::dict fusedDict(Collector::Fused&& f);
py::dict deviceFusedDict(Collector::DeviceFusedCols&& f);
py::dict linkDict(Collector::Link&& l);

}  // namespace rimu::python
