// SPDX-License-Identifier: GPL-3.0-or-later
// `rimu report` end to end: a simulated session directory (recording,
// manifest, Allan JSON, weight table) becomes a PDF that pdfinfo opens with
// the right number of pages, and pdftoppm renders a board page whose plot
// area holds the coloured curves; the batch report from the catalog too.
// Bad thresholds and a missing session are one clear line.
#include <QDir>
#include <QFile>
#include <QImage>
#include <QProcess>
#include <QRegularExpression>
#include <QSet>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>

#include <nlohmann/json.hpp>

#include "CliRunner.h"

using rimu::test::runCli;

namespace {
QString run(const QString& program, const QStringList& args, int* code) {
  QProcess p;
  p.start(program, args);
  p.waitForFinished(60000);
  *code = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
  return QString::fromUtf8(p.readAllStandardOutput());
}
int pdfPages(const QString& pdf) {
  int code = 0;
  const QString info = run("pdfinfo", {pdf}, &code);
  if (code != 0) return -1;
  for (const QString& line : info.split('\n'))
    if (line.startsWith("Pages:")) return line.mid(6).trimmed().toInt();
  return -1;
}
// Strongly coloured pixels (curves, bands, markers) in a region given as
// fractions of the page.
int colouredPixels(const QImage& img, double x0, double y0, double x1, double y1) {
  int n = 0;
  for (int y = int(y0 * img.height()); y < int(y1 * img.height()); ++y)
    for (int x = int(x0 * img.width()); x < int(x1 * img.width()); ++x) {
      const QColor c = img.pixelColor(x, y);
      const int mx = std::max({c.red(), c.green(), c.blue()});
      const int mn = std::min({c.red(), c.green(), c.blue()});
      if (mx - mn > 60) ++n;
    }
  return n;
}
}  // namespace

class TestReport : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  QString session_;

 private slots:
  void initTestCase() {
    if (QStandardPaths::findExecutable("pdfinfo").isEmpty() ||
        QStandardPaths::findExecutable("pdftoppm").isEmpty())
      QFAIL("pdfinfo/pdftoppm missing: install poppler-utils (packaging/install-deps.sh)");
    session_ = tmp_.filePath("sess");
    QVERIFY(QDir().mkpath(session_));
    auto s =
        runCli({"simulate", "--duration", "60", "--seed", "5", "--out", session_ + "/stream.rimu"});
    QVERIFY2(s.exitCode == 0, qPrintable(s.err));
    auto a = runCli({"allan", session_ + "/stream.rimu", "--channels", "b*.gyr.*,b*.acc.*",
                     "--json", session_ + "/allan.json"});
    QVERIFY2(a.exitCode == 0, qPrintable(a.err));
    auto w = runCli({"weights", session_ + "/allan.json", "--method", "equal", "--batch", "R1",
                     "--out", session_ + "/weights.json"});
    QVERIFY2(w.exitCode == 0, qPrintable(w.err));
    QFile m(session_ + "/manifest.json");
    QVERIFY(m.open(QIODevice::WriteOnly));
    m.write(R"json({"start_utc": "2026-12-14T10:00:00Z", "kind": "characterization"})json");
  }

  void sessionReportHasItsPagesAndPlots() {
    const QString pdf = tmp_.filePath("session.pdf");
    auto r = runCli({"report", session_, "--pdf", pdf});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    // summary + 6 boards + weights + temperature history
    QCOMPARE(pdfPages(pdf), 9);
    QVERIFY(r.out.contains("9 pages, 6 boards"));
    int code = 0;
    const QString png = tmp_.filePath("page2");
    run("pdftoppm", {"-f", "2", "-l", "2", "-r", "50", "-png", "-singlefile", pdf, png}, &code);
    QCOMPARE(code, 0);
    QImage img(png + ".png");
    QVERIFY(!img.isNull());
    QVERIFY(img.width() > 300 && img.height() > 400);
    // The gyroscope plot (left) and the accelerometer plot (right) are drawn.
    const int left = colouredPixels(img, 0.08, 0.12, 0.48, 0.38);
    const int right = colouredPixels(img, 0.55, 0.12, 0.95, 0.38);
    QVERIFY2(left > 300, qPrintable(QString::number(left)));
    QVERIFY2(right > 300, qPrintable(QString::number(right)));
    // The lower half of the page (the table) has text but no plot colours
    // beyond the PASS/FAIL words: a blank plot would not pass the test above.
    // The temperature page (last) shows its curves.
    const QString png9 = tmp_.filePath("page9");
    run("pdftoppm", {"-f", "9", "-l", "9", "-r", "50", "-png", "-singlefile", pdf, png9}, &code);
    QImage t(png9 + ".png");
    QVERIFY(!t.isNull());
    QVERIFY(colouredPixels(t, 0.08, 0.1, 0.95, 0.4) > 300);
  }

  void characterizeInputDirectoryHasFacesAndTemperatures() {
    // Issue 16 item 5: `rimu characterize --input FILE` writes its results
    // into a directory without the recording; the board pages showed
    // "face - . temperature -". The report now reads the recording named by
    // the Allan JSON's "input".
    const QString dir = tmp_.filePath("char");
    auto c = runCli({"characterize", "--input", session_ + "/stream.rimu", "--duration", "30",
                     "--no-warmup", "--quiet", "--out", dir});
    QVERIFY2(c.exitCode == 0, qPrintable(c.err));
    QVERIFY(!QFile::exists(dir + "/stream.rimu"));
    const QString pdf = tmp_.filePath("char.pdf");
    auto r = runCli({"report", dir, "--pdf", pdf});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    int code = 0;
    const QString text = run("pdftotext", {"-f", "2", "-l", "2", pdf, "-"}, &code);
    QCOMPARE(code, 0);
    QVERIFY2(text.contains("face +X"), qPrintable(text.left(400)));
    QVERIFY2(QRegularExpression("temperature [0-9]").match(text).hasMatch(),
             qPrintable(text.left(400)));
  }

  void characterizeReadsAnSiCsvWithoutTemperatures() {
    // Issue 18 item 4: a recording converted by `rimu decode --csv`, its
    // temperature columns dropped (a foreign IMU has none), is characterized;
    // warm-up detection says it could not run and why.
    auto d = runCli({"decode", session_ + "/stream.rimu", "--csv", tmp_.filePath("s.csv")});
    QVERIFY2(d.exitCode == 0, qPrintable(d.err));
    QFile in(tmp_.filePath("s.csv")), out(tmp_.filePath("nt.csv"));
    QVERIFY(in.open(QIODevice::ReadOnly) && out.open(QIODevice::WriteOnly));
    QList<int> keep;
    bool header = true;
    while (!in.atEnd()) {
      const QList<QByteArray> f = in.readLine().trimmed().split(',');
      if (header)
        for (int i = 0; i < f.size(); ++i)
          if (!f[i].endsWith(".temp")) keep.push_back(i);
      header = false;
      QByteArrayList row;
      for (int i : keep) row.push_back(i < f.size() ? f[i] : QByteArray());
      out.write(row.join(',') + '\n');
    }
    out.close();
    const QString dir = tmp_.filePath("charcsv");
    auto c = runCli({"characterize", "--input", tmp_.filePath("nt.csv"), "--duration", "30",
                     "--quiet", "--out", dir});
    QVERIFY2(c.exitCode == 0, qPrintable(c.err));
    QVERIFY2(c.err.contains("warm-up: warm-up detection could not run: the recording has no board "
                            "temperatures and no DEVICE_INFO"),
             qPrintable(c.err));
    QFile a(dir + "/allan.json");
    QVERIFY(a.open(QIODevice::ReadOnly));
    const nlohmann::json j = nlohmann::json::parse(a.readAll().toStdString());
    QCOMPARE(j["channels"].size(), size_t{36});
    QVERIFY(!j["channels"][0]["points"].empty());
  }

  void misfitIsTheVerdictsFirstWord() {
    // Issue 18: a judged term taken from the read-out because the fit does
    // not hold is "CHECK", not PASS/FAIL, and the board page says why first.
    QFile f(session_ + "/allan.json");
    QVERIFY(f.open(QIODevice::ReadOnly));
    nlohmann::json j = nlohmann::json::parse(f.readAll().toStdString());
    for (auto& c : j["channels"])
      if (c["name"] == "b1.gyr.x" && c["params"]["N"].is_object()) {
        c["params"]["N"]["source"] = "readout";
        c["params"]["N"]["inconsistent"] = true;
        c["fit"]["warning"] = "model does not fit: it leaves the data's 68.3 % band";
      }
    const QString dir = tmp_.filePath("misfit");
    QVERIFY(QDir().mkpath(dir));
    QFile o(dir + "/allan.json");
    QVERIFY(o.open(QIODevice::WriteOnly));
    o.write(QByteArray::fromStdString(j.dump()));
    o.close();
    const QString pdf = tmp_.filePath("misfit.pdf");
    auto r = runCli({"report", dir, "--pdf", pdf});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    int code = 0;
    const QString p1 = run("pdftotext", {"-f", "1", "-l", "1", "-layout", pdf, "-"}, &code);
    QVERIFY2(QRegularExpression("\\bb1\\b.*CHECK").match(p1).hasMatch(), qPrintable(p1));
    const QString p2 = run("pdftotext", {"-f", "2", "-l", "2", pdf, "-"}, &code);
    QVERIFY2(p2.contains("b1.gyr.x: model does not "), qPrintable(p2.left(600)));  // pdftotext writes the "fi" ligature
    QVERIFY(p2.contains("(read-out)"));
  }

  // Issue 16: what the report says, read back with pdftotext: every board's
  // serial, face and temperature range, each parameter's value as the Allan
  // JSON has it with its verdict against the limit on the same line, and the
  // weight table. (The pixel checks above only prove something is drawn.)
  void reportTextSaysWhatTheSessionHolds() {
    if (QStandardPaths::findExecutable("pdftotext").isEmpty())
      QFAIL("pdftotext missing: install poppler-utils (packaging/install-deps.sh)");
    const QString pdf = tmp_.filePath("text.pdf");
    auto r = runCli({"report", session_, "--pdf", pdf});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    int code = 0;
    const QString text = run("pdftotext", {"-layout", pdf, "-"}, &code);
    QCOMPARE(code, 0);
    QSet<QString> faces;
    for (int b = 1; b <= 6; ++b) {
      const QString serial = QStringLiteral("SIM-B%1").arg(b);
      QVERIFY2(text.contains(QStringLiteral("Board b%1 \u2014 %2").arg(b).arg(serial)),
               qPrintable(serial));
      // The board page's second line: face and temperature range, both known.
      const QRegularExpression line(QStringLiteral(
          "Board b%1 \u2014 \\S+\\s*\\n\\s*.*\u00b7 +face ([+-][XYZ]) +\u00b7 +temperature +"
          "([0-9.]+) +\u2026 +([0-9.]+) +\u00b0C").arg(b));
      const QRegularExpressionMatch m = line.match(text);
      QVERIFY2(m.hasMatch(), qPrintable(QStringLiteral("b%1: no face/temperature line").arg(b)));
      faces.insert(m.captured(1));
      const double lo = m.captured(2).toDouble(), hi = m.captured(3).toDouble();
      QVERIFY2(lo > 15 && lo <= hi && hi < 60, qPrintable(m.captured(0)));
    }
    QCOMPARE(faces.size(), 6);  // the six faces of the cube, once each
    // No cell is cut: an elided text ends in "…" right after a character (a
    // range "30.96 … 32.49" has spaces round it). Issue 17: the summary's
    // "acc N [m/s/√…" header.
    const QRegularExpressionMatch cut = QRegularExpression("\\S\u2026").match(text);
    QVERIFY2(!cut.hasMatch(), qPrintable(text.mid(std::max(0, int(cut.capturedStart()) - 60), 80)));
    // Every determined N: the JSON's value (4 significant digits, display
    // units), and PASS exactly when it is within the limit printed beside it.
    QFile jf(session_ + "/allan.json");
    QVERIFY(jf.open(QIODevice::ReadOnly));
    const auto j = nlohmann::json::parse(jf.readAll().toStdString());
    int checked = 0;
    for (const auto& c : j["channels"]) {
      const auto& n = c["params"]["N"];
      if (n.is_null()) continue;
      const QString name = QString::fromStdString(c["name"].get<std::string>());
      const QRegularExpression row(
          QStringLiteral("\\n%1\\s+N \\(\u2212\u00bd\\)\\s+(\\S+).*\\s(\\S+)\\s+(PASS|FAIL|CHECK)\\s*\\n")
              .arg(QRegularExpression::escape(name)));
      const QRegularExpressionMatch m = row.match(text);
      QVERIFY2(m.hasMatch(), qPrintable(name));
      QCOMPARE(m.captured(1), QString::number(n["value"].get<double>(), 'g', 4));
      const double limit = m.captured(2).toDouble();
      QVERIFY(limit > 0);
      if (m.captured(3) != "CHECK")
        QCOMPARE(m.captured(3),
                 QString(n["value"].get<double>() <= limit ? "PASS" : "FAIL"));
      ++checked;
    }
    QCOMPARE(checked, 36);  // 6 boards x (3 gyro + 3 accelerometer axes)
    // The weight table of the session's equal weights: six rows of nine 1/6.
    const QRegularExpression weights(
        QStringLiteral("^b[1-6] +(?:\\S+ +)?((?:0\\.1667 +){8}0\\.1667) *$"),
        QRegularExpression::MultilineOption);
    int rows = 0;
    for (auto it = weights.globalMatch(text); it.hasNext(); it.next()) ++rows;
    QCOMPARE(rows, 6);
    QVERIFY(text.contains(QRegularExpression("\\nmethod\\s+equal\\s*\\n")));
    QVERIFY(text.contains(QRegularExpression("\\nbatch\\s+R1\\s*\\n")));
  }

  void batchReportFromTheCatalog() {
    const QString db = tmp_.filePath("cat.sqlite");
    auto imp = runCli({"catalog", "import", session_, "--batch", "R1", "--db", db});
    QVERIFY2(imp.exitCode == 0, qPrintable(imp.err));
    QVERIFY(imp.out.contains("weight table version 1"));
    const QString pdf = tmp_.filePath("batch.pdf");
    auto r = runCli({"report", "--batch", "R1", "--db", db, "--pdf", pdf});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QCOMPARE(pdfPages(pdf), 9);
  }

  void thresholdsDecidePassAndFail() {
    const QString strict = tmp_.filePath("strict.json");
    QFile f(strict);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(R"json({"gyr": {"N": 0.001}})json");
    f.close();
    auto r =
        runCli({"report", session_, "--pdf", tmp_.filePath("strict.pdf"), "--thresholds", strict});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QVERIFY2(r.out.contains("0 of 6 judged boards pass"), qPrintable(r.out));
    const QString lax = tmp_.filePath("lax.json");
    QFile g(lax);
    QVERIFY(g.open(QIODevice::WriteOnly));
    g.write(R"json({"gyr": {"N": 100}, "acc": {"N": 100}})json");
    g.close();
    r = runCli({"report", session_, "--pdf", tmp_.filePath("lax.pdf"), "--thresholds", lax});
    QVERIFY(r.out.contains("6 of 6 judged boards pass"));
  }

  void badInputIsOneClearLine() {
    const QString bad = tmp_.filePath("bad.json");
    QFile f(bad);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(R"json({"gyr": {"W": 1}})json");
    f.close();
    auto r = runCli({"report", session_, "--pdf", tmp_.filePath("x.pdf"), "--thresholds", bad});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.err.contains("gyr.W: expected Q, N, B, K or R"));
    r = runCli({"report", tmp_.filePath("nowhere"), "--pdf", tmp_.filePath("x.pdf")});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.err.contains("no such file or directory"));
    r = runCli({"report", session_});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.err.contains("--pdf OUT is required"));
    r = runCli({"report", "--batch", "NOPE", "--db", tmp_.filePath("empty.sqlite"), "--pdf",
                tmp_.filePath("x.pdf")});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.err.contains("no batch named 'NOPE'"));
    QCOMPARE(r.err.count('\n'), 1);
  }
};

QTEST_GUILESS_MAIN(TestReport)
#include "TestReport.moc"
