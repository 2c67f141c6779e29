// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What the functions that read a recording share (rimu.read, rimu.fuse): the
// input options of every reading command, checked as the CLI checks them,
// and the FrameSink that keeps every frame as NumPy-ready columns.
#include <algorithm>
#include <optional>
#include <string>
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

// Every frame kept, column by column (frame-major rows, so each append is contiguous).
class Collector : public FrameSink {
  SlotScope slots_;  // first member: the columns below number from slotBase in member order

 public:
  // Two Collectors alive at once (a split decode) take different slot bases.
  explicit Collector(unsigned slotBase = 0) : slots_(slotBase) {}
  struct Boards {
    size_t width = 0;  // boards per row: the most any frame had
    Column<double> t_s, gyr, acc, mag, temp;
    Column<uint64_t> t_us;
    Column<uint32_t> seq;
    Column<uint8_t> status;
  } boards;
  struct Stim {
    Column<double> t_s, latency_s, gyr, acc, incl, temp, aux;
    Column<uint32_t> seq;
    Column<uint8_t> id, counter, gyr_status, acc_status, incl_status, gyr_inc, acc_inc;
  } stim;
  struct Ahrs {
    Column<double> t_s, heading, pitch, roll, mag;
    Column<uint32_t> seq;
    Column<uint8_t> status;
  } ahrs;
  struct Imu {
    Column<double> t_s, gyr, acc, mag, temp;
    Column<uint64_t> index;
  } imu;
  struct Fused {
    Column<double> t_s, gyr, acc, mag;
    Column<uint32_t> seq, used;
  } fused;
  // The device's own fused IMU (FUSED packets, docs/protocol.md section 5a).
  struct DeviceFusedCols {
    Fused fused;  // its seq: the sensor frame's (FusedSample.seq = frame_seq)
    Column<uint32_t> seq, weights_crc;  // the FUSED packet's own seq, the table's CRC
  } device_fused;
  // The device's output FIFO counters (LINK_STATS packets, section 5b).
  struct Link {
    Column<double> t_s;
    Column<uint32_t> seq, dropped_packets, dropped_bytes, sent_packets, fifo_bytes,
        fifo_high_water;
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
    Boards& b = boards;
    Boards& bo = later.boards;
    b.t_s.append(bo.t_s);
    b.gyr.append(bo.gyr);
    b.acc.append(bo.acc);
    b.mag.append(bo.mag);
    b.temp.append(bo.temp);
    b.t_us.append(bo.t_us);
    b.seq.append(bo.seq);
    b.status.append(bo.status);
    Stim& s = stim;
    Stim& so = later.stim;
    s.t_s.append(so.t_s);
    s.latency_s.append(so.latency_s);
    s.gyr.append(so.gyr);
    s.acc.append(so.acc);
    s.incl.append(so.incl);
    s.temp.append(so.temp);
    s.aux.append(so.aux);
    s.seq.append(so.seq);
    s.id.append(so.id);
    s.counter.append(so.counter);
    s.gyr_status.append(so.gyr_status);
    s.acc_status.append(so.acc_status);
    s.incl_status.append(so.incl_status);
    s.gyr_inc.append(so.gyr_inc);
    s.acc_inc.append(so.acc_inc);
    Ahrs& a = ahrs;
    Ahrs& ao = later.ahrs;
    a.t_s.append(ao.t_s);
    a.heading.append(ao.heading);
    a.pitch.append(ao.pitch);
    a.roll.append(ao.roll);
    a.mag.append(ao.mag);
    a.seq.append(ao.seq);
    a.status.append(ao.status);
    Imu& m = imu;
    Imu& mo = later.imu;
    m.t_s.append(mo.t_s);
    m.gyr.append(mo.gyr);
    m.acc.append(mo.acc);
    m.mag.append(mo.mag);
    m.temp.append(mo.temp);
    m.index.append(mo.index);
    appendFused(fused, later.fused);
    appendFused(device_fused.fused, later.device_fused.fused);
    device_fused.seq.append(later.device_fused.seq);
    device_fused.weights_crc.append(later.device_fused.weights_crc);
    Link& l = link;
    Link& lo = later.link;
    l.t_s.append(lo.t_s);
    l.seq.append(lo.seq);
    l.dropped_packets.append(lo.dropped_packets);
    l.dropped_bytes.append(lo.dropped_bytes);
    l.sent_packets.append(lo.sent_packets);
    l.fifo_bytes.append(lo.fifo_bytes);
    l.fifo_high_water.append(lo.fifo_high_water);
    if (!info) info = later.info;
    events.insert(events.end(), later.events.begin(), later.events.end());
  }

 private:
  static void appendFused(Fused& c, Fused& o) {
    c.t_s.append(o.t_s);
    c.gyr.append(o.gyr);
    c.acc.append(o.acc);
    c.mag.append(o.mag);
    c.seq.append(o.seq);
    c.used.append(o.used);
  }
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

// The fused stream as a dict of arrays (t_s, seq, gyr_radps, acc_mps2, mag_uT, used).
py::dict fusedDict(Collector::Fused&& f);
py::dict deviceFusedDict(Collector::DeviceFusedCols&& f);
py::dict linkDict(Collector::Link&& l);

}  // namespace rimu::python
