// SPDX-License-Identifier: GPL-3.0-or-later
// RIMU's own CSV table read back: every value of a decoded stream survives
// the round trip; references are emitted once per new sample; errors name
// the line and column.
#include <QTest>
#include <cstdio>

#include "CollectingSink.h"
#include "formats/FormatDetect.h"
#include "formats/FrameTable.h"
#include "formats/TableDecoder.h"
#include "protocol/RimuDecoder.h"
#include "sim/Simulator.h"

using namespace rimu;

namespace {
std::string tableOf(const std::vector<uint8_t>& stream) {
  std::FILE* f = std::tmpfile();
  formats::CsvFrameWriter w(f);
  RimuDecoder d;
  d.feed(stream.data(), stream.size(), w);
  d.finish(w);
  (void)w.flush("table");
  std::rewind(f);
  std::string s;
  char buf[65536];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  std::fclose(f);
  return s;
}
DecodeStats readTable(const std::string& text, test::CollectingSink& sink,
                      std::string* err = nullptr, size_t chunk = 0) {
  formats::TableDecoder d;
  const auto* p = reinterpret_cast<const uint8_t*>(text.data());
  if (chunk == 0) chunk = text.size();
  for (size_t i = 0; i < text.size(); i += chunk)
    d.feed(p + i, std::min(chunk, text.size() - i), sink);
  d.finish(sink);
  if (err) *err = d.error();
  return d.stats();
}
}  // namespace

class TestTableDecoder : public QObject {
  Q_OBJECT
 private slots:
  void roundTripOfASimulatedStream() {
    sim::SimOptions opt;
    opt.duration_s = 4;
    auto s = sim::Simulator::create(sim::defaultConfig(), opt);
    QVERIFY(s.ok());
    std::vector<uint8_t> bytes;
    while ((*s)->run((*s)->time_s() + 1, bytes)) {
    }
    test::CollectingSink ref;
    RimuDecoder d;
    d.feed(bytes.data(), bytes.size(), ref);
    d.finish(ref);
    const std::string table = tableOf(bytes);
    QCOMPARE(formats::detectFormat(reinterpret_cast<const uint8_t*>(table.data()), table.size()),
             formats::Format::Table);

    for (size_t chunk : {size_t(0), size_t(7)}) {
      test::CollectingSink back;
      std::string err;
      const DecodeStats st = readTable(table, back, &err, chunk);
      QVERIFY2(err.empty(), err.c_str());
      QCOMPARE(st.frames, uint64_t(500));
      QCOMPARE(st.malformed, uint64_t(0));
      QCOMPARE(back.frames.size(), ref.frames.size());
      for (size_t i = 0; i < ref.frames.size(); ++i) {
        const SensorFrame &a = ref.frames[i], &b = back.frames[i];
        QCOMPARE(b.seq, a.seq);
        QCOMPARE(b.t_s, a.t_s);
        QCOMPARE(b.n_boards, 6);
        for (int k = 0; k < 6; ++k)
          for (int j = 0; j < 3; ++j) {
            QCOMPARE(b.boards[k].gyr_radps[j],
                     a.boards[k].gyr_radps[j]);  // exact: shortest round trip
            QCOMPARE(b.boards[k].acc_mps2[j], a.boards[k].acc_mps2[j]);
          }
      }
      // The table repeats the latest STIM300 sample on every row; read back,
      // each new sample appears once (the last one is never written: it
      // arrives after the last frame).
      QCOMPARE(back.stims.size(), ref.stims.size() - 1);
      QCOMPARE(back.stims[10].gyr, ref.stims[10].gyr);
      QVERIFY(back.ahrs.size() >= ref.ahrs.size() - 1 && back.ahrs.size() <= ref.ahrs.size());
    }
  }

  void fusedAndImuColumns() {
    const std::string t =
        "t_s,seq,fused.gyr.x,fused.gyr.y,fused.gyr.z,fused.acc.x,fused.acc.y,fused.acc.z,"
        "fused.mag.x,fused.mag.y,fused.mag.z\n0,1,0.1,0.2,0.3,0,0,-9.8,,,\n0.008,2,1,2,3,4,5,6,7,8,"
        "9\n";
    struct Fused : test::CollectingSink {
      std::vector<FusedSample> fused;
      void onFusedSample(const FusedSample& s) override { fused.push_back(s); }
    } sink;
    std::string err;
    readTable(t, sink, &err);
    QVERIFY(err.empty());
    QCOMPARE(sink.fused.size(), size_t(2));
    QCOMPARE(sink.fused[0].acc_mps2[2], -9.8);
    QVERIFY(std::isnan(sink.fused[0].mag_uT[0]));
    QCOMPARE(sink.fused[1].seq, 2u);
    QCOMPARE(sink.fused[1].mag_uT[2], 9.0);
  }

  void badInputIsNamed() {
    test::CollectingSink sink;
    std::string err;
    readTable("t_s,seq,b1.gyr.w\n0,0,1\n", sink, &err);
    QVERIFY2(err.find("line 1, column 3: unknown channel 'b1.gyr.w'") == 0, err.c_str());
    QCOMPARE(sink.frames.size(), size_t(0));

    const DecodeStats st =
        readTable("t_s,seq,b1.gyr.x\n0,0,1\n0.008,1,abc\n0.016,2\n0.024,3,4\n0.032,4,", sink, &err);
    // 2 bad rows of 5: refused by the 1 % rule (issue #17 item 7).
    QVERIFY2(err.find("2 of 5 data rows are malformed (more than 1 % are refused); first: line 3") ==
                 0,
             err.c_str());
    QCOMPARE(st.frames, uint64_t(3));  // rows 0, 3 and the last (empty value = NaN)
    QCOMPARE(st.malformed, uint64_t(2));
    QVERIFY2(st.first_problem.find("line 3: column 3: 'abc' is not a number") == 0,
             st.first_problem.c_str());
    const DecodeStats big =
        readTable("t_s,seq,b1.gyr.x\n0,4.4e117,1\n0,1.5,1\n1e300,2,1\n", sink, &err);
    QCOMPARE(big.malformed, uint64_t(2));  // seq beyond 32 bits, seq not whole
    QCOMPARE(big.frames, uint64_t(1));
    readTable("", sink, &err);
    QVERIFY(err.find("empty file") == 0);
    // t_s going back is an error naming the line, unless seq restarts too (a device restart).
    readTable("t_s,seq,b1.gyr.x\n0,0,1\n0.008,1,1\n0.004,2,1\n", sink, &err);
    QCOMPARE(err, std::string("line 4: time 0.004 s is before the previous row's 0.008 s (line 3); "
                              "time stamps must not go backwards"));
    readTable("t_s,seq,b1.gyr.x\n5,900,1\n5.008,901,1\n0,0,1\n0.008,1,1\n", sink, &err);
    QCOMPARE(err, std::string());
  }
};

QTEST_APPLESS_MAIN(TestTableDecoder)
#include "TestTableDecoder.moc"
