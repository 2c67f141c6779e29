// SPDX-License-Identifier: GPL-3.0-or-later
// CsvDecoder: generic single-IMU CSV files, their options and CLI helpers.
#include <QTest>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "formats/CsvDecoder.h"

using namespace rimu;

namespace {

constexpr double kDegToRad = std::numbers::pi / 180;

struct Sink : FrameSink {
  std::vector<ImuSample> samples;
  void onImuSample(const ImuSample& s) override { samples.push_back(s); }
};

struct Run {
  Sink sink;
  DecodeStats stats;
  std::string error;
  std::vector<std::string> ignored;
  char delimiter = 0;
};

Run decode(const std::string& text, const CsvOptions& opt = {}, size_t chunk = 0) {
  Run r;
  CsvDecoder d(opt);
  const auto* p = reinterpret_cast<const uint8_t*>(text.data());
  if (chunk == 0) {
    d.feed(p, text.size(), r.sink);
  } else {
    for (size_t i = 0; i < text.size(); i += chunk) {
      d.feed(p + i, std::min(chunk, text.size() - i), r.sink);
    }
  }
  d.finish(r.sink);
  r.stats = d.stats();
  r.error = d.error();
  r.ignored = d.ignoredColumns();
  r.delimiter = d.delimiter();
  return r;
}

CsvOptions rate(double hz) {
  CsvOptions o;
  o.rate_hz = hz;
  return o;
}

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

bool sameSamples(const std::vector<ImuSample>& a, const std::vector<ImuSample>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    const auto &x = a[i], &y = b[i];
    if (x.t_s != y.t_s || x.index != y.index || !same(x.temp_degC, y.temp_degC)) return false;
    for (size_t k = 0; k < 3; ++k) {
      if (!same(x.gyr_radps[k], y.gyr_radps[k]) || !same(x.acc_mps2[k], y.acc_mps2[k]) ||
          !same(x.mag_uT[k], y.mag_uT[k]))
        return false;
    }
  }
  return true;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

const std::string kCanonical = "t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z,temp\n";

}  // namespace

class TestCsvDecoder : public QObject {
  Q_OBJECT

 private slots:
  void canonicalLayout() {
    const Run r = decode(kCanonical + "0.01,0.1,-0.2,0.3,0.5,-0.25,9.81,21.5,-3.25,40,24.5\n" +
                         "0.02,1e-3,0,-0,1,2,3,4,5,6,25\n");
    QCOMPARE(r.error, std::string());
    QCOMPARE(r.stats.frames, uint64_t(2));
    QCOMPARE(r.sink.samples.size(), size_t(2));
    QVERIFY(r.ignored.empty());
    QCOMPARE(r.delimiter, ',');
    const ImuSample& s = r.sink.samples[0];
    QCOMPARE(s.index, uint64_t(0));
    QCOMPARE(s.t_s, 0.01);
    QCOMPARE(s.gyr_radps[0], 0.1);
    QCOMPARE(s.gyr_radps[1], -0.2);
    QCOMPARE(s.gyr_radps[2], 0.3);
    QCOMPARE(s.acc_mps2[0], 0.5);
    QCOMPARE(s.acc_mps2[1], -0.25);
    QCOMPARE(s.acc_mps2[2], 9.81);
    QCOMPARE(s.mag_uT[0], 21.5);
    QCOMPARE(s.mag_uT[1], -3.25);
    QCOMPARE(s.mag_uT[2], 40.0);
    QCOMPARE(s.temp_degC, 24.5);
    QCOMPARE(r.sink.samples[1].index, uint64_t(1));
    QCOMPARE(r.sink.samples[1].gyr_radps[0], 0.001);
  }

  void missingChannelsAndEmptyFields() {
    // No mag, no temp; an empty field and a "nan" are NaN, not errors.
    const Run r = decode("t_s,acc_x,acc_y,acc_z,gyr_z\n0,1,2,3,4\n0.1,,2,NaN,4\n");
    QCOMPARE(r.error, std::string());
    QCOMPARE(r.stats.frames, uint64_t(2));
    QCOMPARE(r.stats.malformed, uint64_t(0));
    const ImuSample& a = r.sink.samples[0];
    QVERIFY(std::isnan(a.gyr_radps[0]) && std::isnan(a.gyr_radps[1]));
    QCOMPARE(a.gyr_radps[2], 4.0);
    QVERIFY(std::isnan(a.mag_uT[0]) && std::isnan(a.mag_uT[2]));
    QVERIFY(std::isnan(a.temp_degC));
    const ImuSample& b = r.sink.samples[1];
    QVERIFY(std::isnan(b.acc_mps2[0]));
    QCOMPARE(b.acc_mps2[1], 2.0);
    QVERIFY(std::isnan(b.acc_mps2[2]));
  }

  void bracketUnits() {
    const Run r = decode(
        "t [ms],gyr_x [deg/s],gyr_y [mdps],gyr_z [rad/s],acc_x [g],acc_y [mg],acc_z [m/s^2],"
        "mag_x [gauss],mag_y [mgauss],mag_z [nT],temp [degC]\n"
        "1500,1,1000,0.5,1,1000,9.5,1,1000,50000,21\n");
    QCOMPARE(r.error, std::string());
    QCOMPARE(r.sink.samples.size(), size_t(1));
    const ImuSample& s = r.sink.samples[0];
    QCOMPARE(s.t_s, 1.5);
    QVERIFY(std::abs(s.gyr_radps[0] - 0.017453292519943295) < 1e-15);
    QVERIFY(std::abs(s.gyr_radps[1] - 0.017453292519943295) < 1e-15);
    QCOMPARE(s.gyr_radps[2], 0.5);
    QCOMPARE(s.acc_mps2[0], 9.80665);
    QCOMPARE(s.acc_mps2[1], 9.80665);
    QCOMPARE(s.acc_mps2[2], 9.5);
    QCOMPARE(s.mag_uT[0], 100.0);
    QCOMPARE(s.mag_uT[1], 100.0);
    QCOMPARE(s.mag_uT[2], 50.0);
    QCOMPARE(s.temp_degC, 21.0);

    // An option overrides the bracket.
    CsvOptions o;
    o.units.gyr = "rad/s";
    const Run ov = decode("t_s,gyr_x [deg/s]\n0,2\n", o);
    QCOMPARE(ov.sink.samples[0].gyr_radps[0], 2.0);
  }

  void unitOptions() {
    auto u = CsvDecoder::parseUnits("gyr=deg/s, acc=g,time=ms,mag=mgauss,temp=degC");
    QVERIFY(u.ok());
    QCOMPARE(u->gyr, std::string("deg/s"));
    QCOMPARE(u->time, std::string("ms"));
    CsvOptions o;
    o.units = u.value();
    const Run r = decode(kCanonical + "250,1000,90,-45,1,0.5,-2,1000,10,0,30\n", o);
    QCOMPARE(r.error, std::string());
    const ImuSample& s = r.sink.samples[0];
    QCOMPARE(s.t_s, 0.25);
    QVERIFY(std::abs(s.gyr_radps[0] - 1000 * kDegToRad) < 1e-12);
    QVERIFY(std::abs(s.gyr_radps[1] - std::numbers::pi / 2) < 1e-15);
    QCOMPARE(s.acc_mps2[1], 4.903325);
    QCOMPARE(s.acc_mps2[2], -19.6133);
    QCOMPARE(s.mag_uT[0], 100.0);
    QCOMPARE(s.mag_uT[1], 1.0);
    // us and ns time.
    o = {};
    o.units.time = "us";
    QCOMPARE(decode("t_s,gyr_x\n2500000,0\n", o).sink.samples[0].t_s, 2.5);
    o.units.time = "NS";  // names are case-insensitive
    QCOMPARE(decode("t_s,gyr_x\n1500000000,0\n", o).sink.samples[0].t_s, 1.5);
  }

  void columnMapAndIgnoredColumns() {
    auto m = CsvDecoder::parseColumnMap("t_s=time, gyr_x=wx,acc_z=Az");
    QVERIFY(m.ok());
    QCOMPARE(m->size(), size_t(3));
    QCOMPARE(m->at("gyr_x"), std::string("wx"));
    CsvOptions o;
    o.columns = m.value();
    const Run r = decode("time,wx,note,Az [g],gyr_y,extra\n0.5,0.25,hello,1,0.75,x\n", o);
    QCOMPARE(r.error, std::string());
    QCOMPARE(r.sink.samples.size(), size_t(1));
    const ImuSample& s = r.sink.samples[0];
    QCOMPARE(s.t_s, 0.5);
    QCOMPARE(s.gyr_radps[0], 0.25);
    QCOMPARE(s.gyr_radps[1], 0.75);    // still found by its canonical name
    QCOMPARE(s.acc_mps2[2], 9.80665);  // mapped by the bare name, unit from the bracket
    QCOMPARE(r.ignored, (std::vector<std::string>{"note", "extra"}));  // text columns unparsed

    // A mapped column the header lacks: name it and list the header.
    o.columns = {{"gyr_x", "omega_x"}};
    const Run e = decode("t_s,wx,wy\n0,1,2\n", o);
    QCOMPARE(e.error,
             std::string("CSV line 1: column map gyr_x=omega_x: no column \"omega_x\" in the "
                         "header (columns: t_s, wx, wy)"));
    QVERIFY(e.sink.samples.empty());
  }

  void cliHelpersErrors() {
    auto m = CsvDecoder::parseColumnMap("gyro_x=wx");
    QVERIFY(!m.ok());
    QVERIFY(contains(m.error().message, "unknown field \"gyro_x\""));
    QVERIFY(contains(m.error().message, "t_s, gyr_x, gyr_y"));
    m = CsvDecoder::parseColumnMap("gyr_x");
    QVERIFY(!m.ok());
    QVERIFY(contains(m.error().message, "\"gyr_x\" is not key=value"));
    m = CsvDecoder::parseColumnMap("gyr_x=a,gyr_x=b");
    QVERIFY(contains(m.error().message, "given twice"));
    m = CsvDecoder::parseColumnMap("");
    QVERIFY(m.ok() && m->empty());

    auto u = CsvDecoder::parseUnits("gyr=rpm");
    QVERIFY(!u.ok());
    QCOMPARE(u.error().message,
             std::string("units: unknown gyr unit \"rpm\" (accepted: rad/s, deg/s, dps, mdps)"));
    u = CsvDecoder::parseUnits("speed=m/s");
    QVERIFY(
        contains(u.error().message, "unknown group \"speed\" (groups: time, gyr, acc, mag, temp)"));
    u = CsvDecoder::parseUnits("acc=");
    QVERIFY(contains(u.error().message, "needs a name on both sides"));

    auto o = CsvDecoder::makeOptions("gyr_x=wx", "time=ms", 100);
    QVERIFY(o.ok());
    QCOMPARE(o->rate_hz, 100.0);
    QCOMPARE(o->units.time, std::string("ms"));
    QCOMPARE(o->columns.at("gyr_x"), std::string("wx"));
    o = CsvDecoder::makeOptions("", "", -5);
    QVERIFY(!o.ok());
    QVERIFY(contains(o.error().message, "not a sample rate"));
  }

  void unitErrors() {
    CsvOptions o;
    o.units.acc = "furlongs";
    const Run r = decode(kCanonical, o);
    QCOMPARE(r.error, std::string("CSV options: unknown acc unit \"furlongs\" (accepted: m/s2, "
                                  "m/s^2, g, mg)"));
    const Run b = decode("t_s,mag_x [Oe]\n0,1\n");
    QCOMPARE(b.error, std::string("CSV line 1: column \"mag_x [Oe]\": unknown mag unit \"Oe\" "
                                  "(accepted: uT, nT, gauss, mgauss)"));
    QVERIFY(b.sink.samples.empty());
  }

  void structuralErrors() {
    // No header, no rate.
    Run r = decode("0.1,0.2,0.3\n0.4,0.5,0.6\n");
    QVERIFY(
        contains(r.error, "CSV line 1: no header row (the first line is data) and no sample rate"));
    QVERIFY(r.sink.samples.empty());
    r = decode("0.1\n0.2\n");
    QVERIFY(contains(r.error, "no header row"));
    // No time column, no rate: the header is listed.
    r = decode("gyr_x,gyr_y,gyr_z\n1,2,3\n");
    QCOMPARE(r.error,
             std::string("CSV line 1: no time column (t_s, t, time or timestamp, or a column "
                         "map entry t_s=...) and no sample rate (rate_hz, --rate); "
                         "columns: gyr_x, gyr_y, gyr_z"));
    QVERIFY(r.sink.samples.empty());
    // Nothing known.
    r = decode("t,a,b\n0,1,2\n");
    QVERIFY(contains(r.error, "no known column in the header (columns: t, a, b)"));
    // Headerless, several columns, a rate but no map.
    r = decode("1,2,3\n", rate(10));
    QVERIFY(contains(r.error, "without header and with 3 columns needs a column map by position"));
    // Empty input.
    r = decode("\n\n");
    QVERIFY(contains(r.error, "empty input"));
    // Options checked up front.
    CsvOptions o;
    o.single_column_field = "t_s";
    QVERIFY(contains(decode("1\n", o).error, "single-column field \"t_s\" is not a data field"));
    o = {};
    o.columns = {{"speed", "v"}};
    QVERIFY(contains(decode("t_s,v\n", o).error, "unknown field \"speed\""));
  }

  void singleColumnWithRate() {
    // Headerless: the column goes to gyr_x by default, t = index / rate.
    Run r = decode("0.5\n-0.25\n\n1e-2\n", rate(100));
    QCOMPARE(r.error, std::string());
    QCOMPARE(r.sink.samples.size(), size_t(3));
    QCOMPARE(r.sink.samples[0].t_s, 0.0);
    QCOMPARE(r.sink.samples[1].t_s, 0.01);
    QCOMPARE(r.sink.samples[2].t_s, 0.02);  // the blank line is no sample
    QCOMPARE(r.sink.samples[2].index, uint64_t(2));
    QCOMPARE(r.sink.samples[1].gyr_radps[0], -0.25);
    QVERIFY(std::isnan(r.sink.samples[1].gyr_radps[1]));
    QCOMPARE(r.stats.gaps, uint64_t(0));
    // With a header carrying a unit, routed to another field.
    CsvOptions o = rate(50);
    o.single_column_field = "acc_z";
    r = decode("az [mg]\n1000\n500\n", o);
    QCOMPARE(r.error, std::string());
    QCOMPARE(r.sink.samples.size(), size_t(2));
    QCOMPARE(r.sink.samples[0].acc_mps2[2], 9.80665);
    QCOMPARE(r.sink.samples[1].acc_mps2[2], 4.903325);
    QCOMPARE(r.sink.samples[1].t_s, 0.02);
    QVERIFY(std::isnan(r.sink.samples[1].gyr_radps[0]));
    QVERIFY(r.ignored.empty());
  }

  void noTimeColumnWithRate() {
    const Run r = decode("gyr_x,gyr_y,gyr_z\n1,2,3\n4,5,6\n7,8,9\n", rate(200));
    QCOMPARE(r.error, std::string());
    QCOMPARE(r.sink.samples.size(), size_t(3));
    QCOMPARE(r.sink.samples[2].t_s, 0.01);
    QCOMPARE(r.sink.samples[2].gyr_radps[2], 9.0);
    // A time column wins over the rate.
    const Run t = decode("t_s,gyr_x\n5,1\n6,2\n", rate(200));
    QCOMPARE(t.sink.samples[1].t_s, 6.0);
  }

  void headerlessPositionalMap() {
    CsvOptions o;
    o.columns = {{"t_s", "1"}, {"gyr_z", "3"}};
    const Run r = decode("0.5,9,0.125\n0.75,9,0.25\n", o);
    QCOMPARE(r.error, std::string());
    QCOMPARE(r.sink.samples.size(), size_t(2));
    QCOMPARE(r.sink.samples[1].t_s, 0.75);
    QCOMPARE(r.sink.samples[1].gyr_radps[2], 0.25);
    QCOMPARE(r.ignored, std::vector<std::string>{"2"});
    o.columns = {{"t_s", "1"}, {"gyr_z", "4"}};
    QVERIFY(contains(decode("0.5,9,0.125\n", o).error,
                     "no column \"4\" in a file without header and with 3 columns"));
  }

  void delimiters() {
    const std::string expectText = "t_s;gyr_x;acc_x\n0,5;1,25;-2\n1;2;3\n";
    Run r = decode(expectText);
    QCOMPARE(r.error, std::string());
    QCOMPARE(r.delimiter, ';');
    QCOMPARE(r.sink.samples[0].t_s, 0.5);  // decimal comma
    QCOMPARE(r.sink.samples[0].gyr_radps[0], 1.25);
    QCOMPARE(r.sink.samples[0].acc_mps2[0], -2.0);
    r = decode("t_s\tgyr_x\tacc_x\n0.5\t1.25\t-2\n");
    QCOMPARE(r.delimiter, '\t');
    QCOMPARE(r.sink.samples[0].gyr_radps[0], 1.25);
    r = decode("t_s, gyr_x, acc_x\n0.5, 1.25, -2\n");
    QCOMPARE(r.delimiter, ',');
    QCOMPARE(r.sink.samples[0].acc_mps2[0], -2.0);
    r = decode("\"t_s\",\"gyr_x\"\n\"0.5\",+1.25\n");
    QCOMPARE(r.error, std::string());
    QCOMPARE(r.sink.samples[0].gyr_radps[0], 1.25);
    // Blank and delimiter-only lines before the header are skipped.
    r = decode("\n,,,\n  \nt_s,gyr_x\n0.5,1\n");
    QCOMPARE(r.error, std::string());
    QCOMPARE(r.sink.samples.size(), size_t(1));
    // Decimal comma is not taken with ',' as delimiter.
    r = decode("t_s;gyr_x\n0;1,2,3\n");
    QCOMPARE(r.stats.malformed, uint64_t(1));
  }

  void malformedRows() {
    const std::string text = kCanonical + "0.00,1,1,1,1,1,1,1,1,1,20\n" +  // line 2
                             "0.01,1,1,1,1,1,1,1,1,20\n" +                 // 3: 10 fields
                             "0.02,1,1,1,1,1,1,1,1,1,20\n" +               // 4
                             "0.03,1,1,1,1,oops,1,1,1,1,20\n" +            // 5
                             ",1,1,1,1,1,1,1,1,1,20\n" +                   // 6: empty time
                             ",,,,,,,,,,\n" +                              // 7: spreadsheet filler
                             "0.06,1,1,1,1,1,1,1,1,1,20\n";                // 8
    const Run r = decode(text);
    // 3 bad rows of 6: refused (more than 1 %), after the good rows went out.
    QCOMPARE(r.error, std::string("CSV: 3 of 6 data rows are malformed (more than 1 % are "
                                  "refused); first: line 3: 10 fields, expected 11"));
    QCOMPARE(r.stats.frames, uint64_t(3));
    QCOMPARE(r.stats.malformed, uint64_t(3));
    QCOMPARE(r.stats.first_problem, std::string("line 3: 10 fields, expected 11"));
    QCOMPARE(r.sink.samples.size(), size_t(3));
    QCOMPARE(r.sink.samples[0].t_s, 0.0);
    QCOMPARE(r.sink.samples[1].t_s, 0.02);
    QCOMPARE(r.sink.samples[2].t_s, 0.06);
    QCOMPARE(r.sink.samples[2].temp_degC, 20.0);
    QCOMPARE(r.sink.samples[1].index, uint64_t(2));
    QCOMPARE(r.sink.samples[2].index, uint64_t(5));  // the filler line is no row
    const Run n = decode(kCanonical + "0.03,1,1,1,1,oops,1,1,1,1,20\n");
    QCOMPARE(n.stats.first_problem,
             std::string("line 2: column \"acc_y\": \"oops\" is not a number"));
    const Run t = decode(kCanonical + ",1,1,1,1,1,1,1,1,1,20\n");
    QCOMPARE(t.stats.first_problem, std::string("line 2: column \"t_s\": empty time"));
    const Run inf = decode("t_s,gyr_x\n0,inf\n");
    QCOMPARE(inf.stats.malformed, uint64_t(1));
    // A bad unterminated last line is truncated, not malformed.
    const Run u = decode("t_s,gyr_x\n0,1\n1,");
    QCOMPARE(u.stats.frames, uint64_t(2));  // "1," is a row with an empty gyr_x
    const Run u2 = decode("t_s,gyr_x\n0,1\n1");
    QCOMPARE(u2.stats.truncated, uint64_t(1));
    QCOMPARE(u2.error, std::string());  // an interrupted last write is not a bad row
    QCOMPARE(u2.stats.first_problem,
             std::string("line 3: 1 fields, expected 2 (last line, no line end)"));
  }

  void gaps() {
    std::string text = "t_s,gyr_x\n";
    double t = 0;
    for (int i = 0; i < 40; ++i) {
      text += std::to_string(t) + ",0\n";
      t += 0.01;
      if (i == 2) t += 0.01;    // step 0.02 in the warm-up window
      if (i == 30) t += 0.1;    // a jump
      if (i == 35) t += 0.004;  // 0.014 < 1.5 * 0.01: no gap
    }
    const Run r = decode(text);
    QCOMPARE(r.error, std::string());
    QCOMPARE(r.stats.frames, uint64_t(40));
    QCOMPARE(r.stats.gaps, uint64_t(2));
    // No gaps from a rate.
    QCOMPARE(decode("gyr_x\n1\n2\n3\n", rate(10)).stats.gaps, uint64_t(0));
  }

  // Issue #17 item 7: time going backwards was a mere gap; now an error with its line.
  void timeBackwardsIsAnError() {
    std::string text = "t_s,gyr_x\n";
    for (int i = 0; i < 40; ++i) text += std::to_string(0.01 * (i == 30 ? 20 : i)) + ",0\n";
    const Run r = decode(text);
    QCOMPARE(r.error, std::string("CSV line 32: time 0.2 s is before the previous row's 0.29 s "
                                  "(line 31); time stamps must not go backwards"));
    QCOMPARE(r.stats.frames, uint64_t(30));  // the rows before it, none after
    // Equal time stamps are fine.
    QCOMPARE(decode("t_s,gyr_x\n0,1\n0,2\n1,3\n").error, std::string());
  }

  // Issue #17 item 7: 3 of 4 rows malformed decoded 1 frame and passed.
  void mostlyBadRowsAreRefused() {
    const Run r = decode("t_s,gyr_x\n0,1\n0.01,x\n0.02,y\n0.03\n");
    QCOMPARE(r.error, std::string("CSV: 3 of 4 data rows are malformed (more than 1 % are "
                                  "refused); first: line 3: column \"gyr_x\": \"x\" is not a "
                                  "number"));
    // 1 bad row in 100 is skipped and counted; 2 in 100 are refused.
    std::string ok = "t_s,gyr_x\n";
    for (int i = 0; i < 99; ++i) ok += std::to_string(i) + ",1\n";
    const Run one = decode(ok + "bad,1\n");
    QCOMPARE(one.error, std::string());
    QCOMPARE(one.stats.malformed, uint64_t(1));
    QVERIFY(!decode(ok + "bad,1\nbad,2\n").error.empty());
  }

  void overlongLine() {
    const std::string text = kCanonical + "0,1,1,1,1,1,1,1,1,1,20\n" + std::string(100000, '1') +
                             "\n" + "0.01,1,1,1,1,1,1,1,1,1,20\n";
    for (size_t chunk : {0, 4096}) {
      const Run r = decode(text, {}, chunk);
      QCOMPARE(r.stats.frames, uint64_t(2));
      QCOMPARE(r.stats.malformed, uint64_t(1));
      QCOMPARE(r.stats.first_problem, std::string("line 3: longer than 65536 bytes"));
      QCOMPARE(r.sink.samples[1].index, uint64_t(2));
    }
  }

  void chunkingInvarianceCrlfBom() {
    std::string text =
        "\xEF\xBB\xBF"
        "t_s;gyr_x [deg/s];acc_z [g];note\r\n";
    for (int i = 0; i < 250; ++i) {  // 2 bad rows stay under the 1 % rule
      text += std::to_string(i * 0.004) + ";" + std::to_string(i % 7) + ",5;" +
              (i % 9 == 0 ? "" : "1") + ";x\r\n";
      if (i == 20) text += "bad;row\r\n";
      if (i == 30) text += "0.3;1;1;1;1\r\n";
    }
    text += "1.5;1;1;x";  // unterminated
    const Run whole = decode(text);
    QCOMPARE(whole.error, std::string());
    QCOMPARE(whole.stats.frames, uint64_t(251));
    QCOMPARE(whole.stats.malformed, uint64_t(2));
    QCOMPARE(whole.ignored, std::vector<std::string>{"note"});
    QVERIFY(std::abs(whole.sink.samples[0].gyr_radps[0] - 0.5 * kDegToRad) < 1e-15);  // "0,5"
    QVERIFY(std::abs(whole.sink.samples[1].gyr_radps[0] - 1.5 * kDegToRad) < 1e-15);
    QVERIFY(std::isnan(whole.sink.samples[0].acc_mps2[2]));
    QCOMPARE(whole.sink.samples[1].acc_mps2[2], 9.80665);
    for (size_t chunk : {1, 2, 3, 5, 17, 256}) {
      const Run c = decode(text, {}, chunk);
      QVERIFY2(sameSamples(whole.sink.samples, c.sink.samples), std::to_string(chunk).c_str());
      QCOMPARE(c.stats.frames, whole.stats.frames);
      QCOMPARE(c.stats.malformed, whole.stats.malformed);
      QCOMPARE(c.stats.gaps, whole.stats.gaps);
      QCOMPARE(c.stats.first_problem, whole.stats.first_problem);
    }
    // LF-only gives the same samples.
    std::string lf;
    for (char ch : text) {
      if (ch != '\r') lf += ch;
    }
    QVERIFY(sameSamples(whole.sink.samples, decode(lf).sink.samples));
  }
};

QTEST_APPLESS_MAIN(TestCsvDecoder)
#include "TestCsvDecoder.moc"
