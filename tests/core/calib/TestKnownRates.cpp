// SPDX-License-Identifier: GPL-3.0-or-later
// The known-rates file of `rimu calibrate gyro --rates` (core/calib/KnownRates.h):
// what it accepts (comments, CRLF, spaces, a BOM, the optional duration
// column), the exact round trip through formatKnownRates, and one clear
// line with line, column, what was found and what was expected for every
// malformed file.
#include <QtTest>
#include <cmath>

#include "calib/Fits.h"
#include "calib/KnownRates.h"

using namespace rimu;

class TestKnownRates : public QObject {
  Q_OBJECT

 private slots:
  void readsRatesWithCommentsAndDurations() {
    const std::string text =
        "\xEF\xBB\xBF# bench turntable, 2026-12-15\r\n"
        "\r\n"
        "  wx_dps , wy_dps,wz_dps,duration_s   # header\r\n"
        "10,0,0,10\r\n"
        "# a comment between rows\n"
        " -10 , 0 , 0 , 10\n"
        "0,+50.5,0,12.5  # trailing comment\n"
        "1e1,-2.5E1,3,0.5\n"
        "0,0,-150,10";  // no final newline
    auto r = calib::parseKnownRates(text);
    QVERIFY2(r.ok(), r.ok() ? "" : r.error().message.c_str());
    QCOMPARE(r->size(), size_t(5));
    QCOMPARE((*r)[0].w_dps, (Vec3{10, 0, 0}));
    QCOMPARE((*r)[1].w_dps, (Vec3{-10, 0, 0}));
    QCOMPARE((*r)[2].w_dps, (Vec3{0, 50.5, 0}));
    QCOMPARE((*r)[2].duration_s, 12.5);
    QCOMPARE((*r)[3].w_dps, (Vec3{10, -25, 3}));
    QCOMPARE((*r)[4].w_dps, (Vec3{0, 0, -150}));
    // Without the duration column the durations are unknown.
    auto n = calib::parseKnownRates("wx_dps,wy_dps,wz_dps\n0,0,5\n");
    QVERIFY(n.ok());
    QVERIFY(std::isnan((*n)[0].duration_s));
  }

  void roundTripsExactly() {
    std::vector<calib::KnownRate> v = calib::turntableRates();
    QCOMPARE(v.size(), size_t(18));
    v[0].w_dps = {0.1, 1.0 / 3, -2e-7};  // not representable in few digits
    auto back = calib::parseKnownRates(calib::formatKnownRates(v));
    QVERIFY(back.ok());
    QVERIFY(*back == v);
    // Without durations: the three-column header.
    for (auto& k : v) k.duration_s = kNaN;
    const std::string t = calib::formatKnownRates(v);
    QVERIFY(t.rfind("wx_dps,wy_dps,wz_dps\n", 0) == 0);
    auto back2 = calib::parseKnownRates(t);
    QVERIFY(back2.ok());
    QVERIFY(*back2 == v);
  }

  void malformedFilesSayWhereAndWhat_data() {
    QTest::addColumn<QString>("text");
    QTest::addColumn<QString>("error");
    QTest::newRow("empty") << "" << "line 1: no header, expected the line wx_dps,wy_dps,wz_dps[,duration_s]";
    QTest::newRow("comments only") << "# nothing\n\n# here\n"
                                   << "line 3: no header, expected the line";
    QTest::newRow("header only") << "wx_dps,wy_dps,wz_dps\n# none\n"
                                 << "line 2: no rates after the header, expected one row per plateau";
    QTest::newRow("no header") << "10,0,0\n"
                               << "line 1, column 1: header field \"10\", expected \"wx_dps\"";
    QTest::newRow("header name") << "wx_dps,wy,wz_dps\n"
                                 << "line 1, column 8: header field \"wy\", expected \"wy_dps\"";
    QTest::newRow("header short") << "wx_dps,wy_dps\n"
                                  << "line 1, column 14: the header has 2 fields, expected "
                                     "wx_dps,wy_dps,wz_dps[,duration_s] (3 or 4)";
    QTest::newRow("header long") << "wx_dps,wy_dps,wz_dps,duration_s,temp\n"
                                 << "line 1, column 33: the header has 5 fields";
    QTest::newRow("few fields") << "wx_dps,wy_dps,wz_dps\n10,0\n"
                                << "line 2, column 5: 2 fields, the header has 3 (wx_dps,wy_dps,wz_dps)";
    QTest::newRow("many fields") << "wx_dps,wy_dps,wz_dps\n10,0,0,10\n"
                                 << "line 2, column 8: 4 fields, the header has 3";
    QTest::newRow("missing duration") << "wx_dps,wy_dps,wz_dps,duration_s\n10,0,0,10\n0,10,0\n"
                                      << "line 3, column 7: 3 fields, the header has 4";
    QTest::newRow("word") << "wx_dps,wy_dps,wz_dps\n10, abc ,0\n"
                          << "line 2, column 5 (wy_dps): expected a rate in deg/s, a number in "
                             "[-2000, 2000], got \"abc\"";
    QTest::newRow("empty field") << "wx_dps,wy_dps,wz_dps\n10,,0\n"
                                 << "line 2, column 4 (wy_dps): expected a rate in deg/s, a number "
                                    "in [-2000, 2000], got \"\"";
    QTest::newRow("decimal comma") << "wx_dps,wy_dps,wz_dps\n10;5,0,0\n"
                                   << "line 2, column 1 (wx_dps): expected a rate in deg/s";
    QTest::newRow("inf") << "wx_dps,wy_dps,wz_dps\n0,0,inf\n"
                         << "line 2, column 5 (wz_dps): expected a rate";
    QTest::newRow("hex") << "wx_dps,wy_dps,wz_dps\n0x10,0,0\n"
                         << "line 2, column 1 (wx_dps): expected a rate";
    QTest::newRow("double sign") << "wx_dps,wy_dps,wz_dps\n+-5,0,0\n"
                                 << "line 2, column 1 (wx_dps): expected a rate";
    QTest::newRow("overflow") << "wx_dps,wy_dps,wz_dps\n1e999,0,0\n"
                              << "line 2, column 1 (wx_dps): expected a rate";
    QTest::newRow("too fast") << "wx_dps,wy_dps,wz_dps\n2000.5,0,0\n"
                              << "line 2, column 1 (wx_dps): expected a rate in deg/s, a number in "
                                 "[-2000, 2000], got \"2000.5\"";
    QTest::newRow("zero") << "wx_dps,wy_dps,wz_dps\n10,0,0\n0,-0,0.0\n"
                          << "line 3, column 1: the rate is zero about every axis";
    QTest::newRow("duration zero") << "wx_dps,wy_dps,wz_dps,duration_s\n10,0,0,0\n"
                                   << "line 2, column 8 (duration_s): expected a plateau length in "
                                      "seconds, a number in (0, 86400], got \"0\"";
    QTest::newRow("duration negative") << "wx_dps,wy_dps,wz_dps,duration_s\n10,0,0,-3\n"
                                       << "line 2, column 8 (duration_s): expected a plateau length";
    QTest::newRow("control character")
        << QString::fromLatin1("wx_dps,wy_dps,wz_dps\n1\x01" "0,0,0\n")
        << "line 2, column 1 (wx_dps): expected a rate in deg/s, a number in [-2000, 2000], got "
           "\"1\\x010\"";
    QTest::newRow("long field")
        << "wx_dps,wy_dps,wz_dps\n" + QString(100, QLatin1Char('x')) + ",0,0\n"
        << "line 2, column 1 (wx_dps): expected a rate in deg/s, a number in [-2000, 2000], got \"" +
               QString(40, QLatin1Char('x')) + "...\"";
  }
  void malformedFilesSayWhereAndWhat() {
    QFETCH(QString, text);
    QFETCH(QString, error);
    auto r = calib::parseKnownRates(text.toStdString());
    QVERIFY(!r.ok());
    const QString m = QString::fromStdString(r.error().message);
    QVERIFY2(m.startsWith(error), qPrintable(m));
    QVERIFY(!m.contains(QLatin1Char('\n')));
  }

  void boundsTheNumberOfRows() {
    std::string t = "wx_dps,wy_dps,wz_dps\n";
    for (size_t i = 0; i <= calib::kMaxKnownRates; ++i) t += "1,0,0\n";
    auto r = calib::parseKnownRates(t);
    QVERIFY(!r.ok());
    QVERIFY2(r.error().message == "line 10002: more than 10000 rates", r.error().message.c_str());
  }
};

QTEST_GUILESS_MAIN(TestKnownRates)
#include "TestKnownRates.moc"
