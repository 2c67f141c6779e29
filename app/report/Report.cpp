// SPDX-License-Identifier: GPL-3.0-or-later
#include "report/Report.h"

#include <QFile>
#include <QLoggingCategory>

#include <QFont>
#include <QFontMetricsF>
#include <QPageLayout>
#include <QPageSize>
#include <QPainter>
#include <QPainterPath>
#include <QPdfWriter>
#include <QPolygonF>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "allan/SlopeFit.h"

namespace rimu::report {

Q_LOGGING_CATEGORY(lcReport, "rimu.report", QtWarningMsg)

using allan::Term;
using record::ChannelResult;

std::optional<double> Thresholds::limit(const std::string& sensor, Term t) const {
  auto it = max_display.find({sensor, t});
  if (it == max_display.end()) return std::nullopt;
  return it->second;
}

Thresholds defaultThresholds() {
  Thresholds t;
  // LSM6DSM datasheet, ST DocID028165, Table 3 (mechanical characteristics,
  // high-performance mode, typical): gyroscope rate noise density Rn = 3.8
  // mdps/sqrt(Hz); accelerometer noise density An = 90 ug/sqrt(Hz) (FS +-2 g).
  // N [deg/sqrt(h)] = 60 * deg/s/sqrt(Hz); N [m/s/sqrt(h)] = 60 * m/s^2/sqrt(Hz).
  t.max_display[{"gyr", Term::N}] = 3.8e-3 * 60.0;           // 0.228 deg/sqrt(h)
  t.max_display[{"acc", Term::N}] = 90e-6 * 9.80665 * 60.0;  // 0.0530 m/s/sqrt(h)
  t.source = "LSM6DSM datasheet (ST DocID028165, Table 3, typical noise densities)";
  return t;
}

Result<Thresholds> parseThresholds(const std::string& text, const std::string& source) {
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_object())
    return Error{source + ": expected a JSON object like {\"gyr\": {\"N\": 0.3}, \"acc\": {...}}"};
  Thresholds t;
  t.source = source;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() != "gyr" && it.key() != "acc")
      return Error{source + ": key '" + it.key() + "': expected gyr or acc"};
    if (!it->is_object()) return Error{source + ": " + it.key() + ": expected an object"};
    for (auto jt = it->begin(); jt != it->end(); ++jt) {
      bool found = false;
      for (Term term : allan::kAllTerms)
        if (jt.key() == allan::termName(term)) {
          if (!jt->is_number() || !(jt->get<double>() > 0))
            return Error{source + ": " + it.key() + "." + jt.key() +
                         ": expected a positive number in display units"};
          t.max_display[{it.key(), term}] = jt->get<double>();
          found = true;
        }
      if (!found)
        return Error{source + ": " + it.key() + "." + jt.key() + ": expected Q, N, B, K or R"};
    }
  }
  return t;
}

bool passes(const ReportBoard& b, const Thresholds& t, int* judged) {
  bool ok = true;
  int n = 0;
  for (const record::ChannelResult& c : b.channels)
    for (Term term : allan::kAllTerms) {
      const auto lim = t.limit(c.sensor, term);
      const auto& p = c.params[size_t(term)];
      if (!lim || !p.determined) continue;
      ++n;
      if (allan::toDisplay(c.kind, term, p.value_si) > *lim) ok = false;
    }
  if (judged) *judged = n;
  return ok;
}

// A judged term (one with a limit) whose fit was rejected (issue 18): the
// verdict cannot rest on it, the board is "CHECK" (docs/reports.md).
bool judgesInconsistent(const ReportBoard& b, const Thresholds& t) {
  for (const record::ChannelResult& c : b.channels)
    for (Term term : allan::kAllTerms) {
      const auto& p = c.params[size_t(term)];
      if (t.limit(c.sensor, term) && p.determined && p.inconsistent) return true;
    }
  return false;
}

namespace {
bool hasTemperatures(const ReportInput& in) {
  for (const auto& b : in.boards)
    if (!b.temperature.empty()) return true;
  return false;
}
}  // namespace

int pageCount(const ReportInput& in) {
  return 1 + int(in.boards.size()) + (in.weights ? 1 : 0) + (hasTemperatures(in) ? 1 : 0);
}

namespace {

const QColor kAxis[3] = {QColor(0x1f, 0x77, 0xb4), QColor(0x2c, 0xa0, 0x2c),
                         QColor(0xd6, 0x27, 0x28)};
const QColor kBoardColors[8] = {QColor(0x1f, 0x77, 0xb4), QColor(0xff, 0x7f, 0x0e),
                                QColor(0x2c, 0xa0, 0x2c), QColor(0xd6, 0x27, 0x28),
                                QColor(0x94, 0x67, 0xbd), QColor(0x8c, 0x56, 0x4b),
                                QColor(0xe3, 0x77, 0xc2), QColor(0x7f, 0x7f, 0x7f)};
constexpr double kInf = std::numeric_limits<double>::infinity();
const QColor kInk(0x22, 0x22, 0x22), kGrid(0xdd, 0xdd, 0xdd), kMinor(0xf0, 0xf0, 0xf0);
const QColor kPass(0x1b, 0x7f, 0x3b), kFail(0xc6, 0x28, 0x28), kHead(0x0b, 0x3d, 0x5c);

const char* kSlopeText[5] = {"\u22121", "\u2212\u00bd", "0", "+\u00bd", "+1"};

// Deviations are shown as deg/h (gyroscope) and mg (accelerometer), the units of B.
double devScale(allan::SensorKind k) {
  return k == allan::SensorKind::Gyro ? allan::units::kDegPerRad * 3600.0
                                      : 1000.0 / allan::units::kStandardGravity;
}

QString num(double v, int prec = 4) { return QString::number(v, 'g', prec); }

QString pow10Label(int e) {
  static const char16_t* sup[] = {u"\u2070", u"\u00b9", u"\u00b2", u"\u00b3", u"\u2074",
                                  u"\u2075", u"\u2076", u"\u2077", u"\u2078", u"\u2079"};
  if (e == 0) return QStringLiteral("1");
  if (e == 1) return QStringLiteral("10");
  QString s = QStringLiteral("10");
  if (e < 0) s += QChar(0x207B);
  const QString digits = QString::number(std::abs(e));
  for (QChar c : digits) s += QString::fromUtf16(sup[c.digitValue()]);
  return s;
}

class Doc {
 public:
  Doc(QPdfWriter& w, QPainter& p) : w_(w), p_(p) {
    page_ = p.viewport();
    mm_ = w.resolution() / 25.4;
  }
  double mm(double v) const { return v * mm_; }
  QRectF page() const { return QRectF(0, 0, page_.width(), page_.height()); }
  void font(double pt, bool bold = false, bool italic = false) {
    QFont f(QStringLiteral("DejaVu Sans"));
    f.setPointSizeF(pt);
    f.setBold(bold);
    f.setItalic(italic);
    p_.setFont(f);
  }
  double lineH() const { return QFontMetricsF(p_.font(), &w_).height(); }
  void text(const QRectF& r, const QString& s, int flags = Qt::AlignLeft | Qt::AlignVCenter,
            const QColor& c = kInk) {
    p_.setPen(c);
    p_.drawText(r, flags, s);
  }
  // Header band and footer; returns the top of the content.
  double header(const QString& title, const QString& sub, int pageNo, int pages,
                const QString& footer) {
    const QRectF pg = page();
    p_.fillRect(QRectF(0, 0, pg.width(), mm(14)), kHead);
    font(15, true);
    text(QRectF(mm(4), 0, pg.width() - mm(8), mm(9)), title, Qt::AlignLeft | Qt::AlignBottom,
         Qt::white);
    font(8.5);
    text(QRectF(mm(4), mm(9), pg.width() - mm(8), mm(5)), sub, Qt::AlignLeft | Qt::AlignVCenter,
         QColor(0xd0, 0xe4, 0xf0));
    font(7.5);
    p_.setPen(QPen(kGrid, mm(0.2)));
    p_.drawLine(QPointF(0, pg.height() - mm(6)), QPointF(pg.width(), pg.height() - mm(6)));
    text(QRectF(0, pg.height() - mm(5.5), pg.width(), mm(5)), footer,
         Qt::AlignLeft | Qt::AlignVCenter, QColor(0x66, 0x66, 0x66));
    text(QRectF(0, pg.height() - mm(5.5), pg.width(), mm(5)),
         QStringLiteral("page %1 of %2").arg(pageNo).arg(pages), Qt::AlignRight | Qt::AlignVCenter,
         QColor(0x66, 0x66, 0x66));
    return mm(19);
  }
  double section(double y, const QString& s) {
    font(11, true);
    text(QRectF(0, y, page().width(), mm(7)), s, Qt::AlignLeft | Qt::AlignVCenter, kHead);
    p_.setPen(QPen(kHead, mm(0.3)));
    p_.drawLine(QPointF(0, y + mm(7)), QPointF(page().width(), y + mm(7)));
    return y + mm(9);
  }
  // A table: columns by relative width; the first row is the header.
  struct Cell {
    QString text;
    QColor color = kInk;
    bool bold = false;
  };
  // left_cols: how many leading columns are left-aligned (text); the rest are numbers.
  double table(double y, const std::vector<double>& widths,
               const std::vector<std::vector<Cell>>& rows, double pt = 8, size_t left_cols = 1) {
    double total = 0;
    for (double w : widths) total += w;
    const double W = page().width();
    font(pt);
    const double line = lineH();
    // A cell too wide for its column wraps at word boundaries (a header such
    // as "acc N [m/s/sqrt(h)]" or a long item name is never cut); the row
    // grows to its tallest cell, up to three lines, and only a fourth is
    // elided.
    constexpr int kMaxLines = 3;
    for (size_t r = 0; r < rows.size(); ++r) {
      int lines = 1;
      for (size_t c = 0; c < rows[r].size() && c < widths.size(); ++c) {
        font(pt, r == 0 || rows[r][c].bold);
        const double cw = widths[c] / total * W - mm(2);
        const QRectF need = QFontMetricsF(p_.font(), &w_).boundingRect(
            QRectF(0, 0, cw, line * 100), Qt::TextWordWrap, rows[r][c].text);
        lines = std::max(lines, std::min(kMaxLines, int(std::ceil(need.height() / line - 0.01))));
      }
      const double h = line * (double(lines) + 0.35);
      if (r == 0)
        p_.fillRect(QRectF(0, y, W, h), QColor(0xe8, 0xee, 0xf3));
      else if (r % 2 == 0)
        p_.fillRect(QRectF(0, y, W, h), QColor(0xf7, 0xf9, 0xfb));
      double x = 0;
      for (size_t c = 0; c < rows[r].size() && c < widths.size(); ++c) {
        const double cw = widths[c] / total * W;
        font(pt, r == 0 || rows[r][c].bold);
        const QFontMetricsF fm(p_.font(), &w_);
        QString t = rows[r][c].text;
        if (fm.boundingRect(QRectF(0, 0, cw - mm(2), line * 100), Qt::TextWordWrap, t).height() >
            line * (kMaxLines + 0.5))
          t = fm.elidedText(t, Qt::ElideRight, (cw - mm(2)) * kMaxLines);
        text(QRectF(x + mm(1), y, cw - mm(2), h), t,
             (c < left_cols ? Qt::AlignLeft : Qt::AlignRight) | Qt::AlignVCenter | Qt::TextWordWrap,
             rows[r][c].color);
        x += cw;
      }
      y += h;
    }
    p_.setPen(QPen(kGrid, mm(0.2)));
    p_.drawLine(QPointF(0, y), QPointF(W, y));
    return y + mm(3);
  }
  QPainter& p() { return p_; }
  QPdfWriter& w() { return w_; }

 private:
  QPdfWriter& w_;
  QPainter& p_;
  QRect page_;
  double mm_ = 1;
};

struct LogAxes {
  QRectF r;
  double x0, x1, y0, y1;  // log10 bounds
  QPointF map(double tau, double dev) const {
    const double fx = (std::log10(tau) - x0) / (x1 - x0);
    const double fy = (std::log10(dev) - y0) / (y1 - y0);
    return {r.left() + fx * r.width(), r.bottom() - fy * r.height()};
  }
};

void drawLogFrame(Doc& d, const LogAxes& a, const QString& xlabel, const QString& ylabel) {
  QPainter& p = d.p();
  p.fillRect(a.r, Qt::white);
  for (int e = int(std::floor(a.x0)); e < int(std::ceil(a.x1)); ++e)
    for (int m = 2; m <= 9; ++m) {
      const double x = a.map(m * std::pow(10.0, e), std::pow(10.0, a.y0)).x();
      if (x <= a.r.left() || x >= a.r.right()) continue;
      p.setPen(QPen(kMinor, d.mm(0.15)));
      p.drawLine(QPointF(x, a.r.top()), QPointF(x, a.r.bottom()));
    }
  for (int e = int(std::floor(a.y0)); e < int(std::ceil(a.y1)); ++e)
    for (int m = 2; m <= 9; ++m) {
      const double y = a.map(std::pow(10.0, a.x0), m * std::pow(10.0, e)).y();
      if (y <= a.r.top() || y >= a.r.bottom()) continue;
      p.setPen(QPen(kMinor, d.mm(0.15)));
      p.drawLine(QPointF(a.r.left(), y), QPointF(a.r.right(), y));
    }
  d.font(6.5);
  for (int e = int(std::ceil(a.x0)); e <= int(std::floor(a.x1)); ++e) {
    const double x = a.map(std::pow(10.0, e), std::pow(10.0, a.y0)).x();
    p.setPen(QPen(kGrid, d.mm(0.25)));
    p.drawLine(QPointF(x, a.r.top()), QPointF(x, a.r.bottom()));
    d.text(QRectF(x - d.mm(8), a.r.bottom() + d.mm(0.5), d.mm(16), d.mm(4)), pow10Label(e),
           Qt::AlignHCenter | Qt::AlignTop);
  }
  for (int e = int(std::ceil(a.y0)); e <= int(std::floor(a.y1)); ++e) {
    const double y = a.map(std::pow(10.0, a.x0), std::pow(10.0, e)).y();
    p.setPen(QPen(kGrid, d.mm(0.25)));
    p.drawLine(QPointF(a.r.left(), y), QPointF(a.r.right(), y));
    d.text(QRectF(a.r.left() - d.mm(11), y - d.mm(2), d.mm(10), d.mm(4)), pow10Label(e),
           Qt::AlignRight | Qt::AlignVCenter);
  }
  p.setPen(QPen(kInk, d.mm(0.3)));
  p.setBrush(Qt::NoBrush);
  p.drawRect(a.r);
  d.font(7);
  d.text(QRectF(a.r.left(), a.r.bottom() + d.mm(4.5), a.r.width(), d.mm(4)), xlabel,
         Qt::AlignHCenter | Qt::AlignTop);
  p.save();
  p.translate(a.r.left() - d.mm(14), a.r.center().y());
  p.rotate(-90);
  d.text(QRectF(-a.r.height() / 2, -d.mm(2), a.r.height(), d.mm(4)), ylabel, Qt::AlignCenter);
  p.restore();
}

// The Allan plot of one sensor's three axes.
void allanPlot(Doc& d, const QRectF& box, const QString& title,
               const std::vector<const record::ChannelResult*>& chs) {
  QPainter& p = d.p();
  d.font(9, true);
  d.text(QRectF(box.left(), box.top(), box.width(), d.mm(5)), title,
         Qt::AlignLeft | Qt::AlignVCenter, kHead);
  if (chs.empty()) return;
  const allan::SensorKind kind = chs[0]->kind;
  const double sc = devScale(kind);
  double tmin = kInf, tmax = 0, dmin = kInf, dmax = 0;
  for (const record::ChannelResult* c : chs)
    for (const auto& pt : c->points) {
      if (!(pt.dev > 0)) continue;
      tmin = std::min(tmin, pt.tau_s);
      tmax = std::max(tmax, pt.tau_s);
      dmin = std::min(dmin, (pt.lo > 0 ? pt.lo : pt.dev) * sc);
      dmax = std::max(dmax, std::max(pt.hi, pt.dev) * sc);
    }
  LogAxes a;
  a.r = QRectF(box.left() + d.mm(17), box.top() + d.mm(7), box.width() - d.mm(19),
               box.height() - d.mm(24));
  if (!(tmax > 0)) {
    drawLogFrame(d, {a.r, -2, 3, -1, 2}, QStringLiteral("\u03c4 [s]"), QString());
    d.font(8, false, true);
    d.text(a.r, QStringLiteral("no Allan curve in the result (parameters only)"), Qt::AlignCenter,
           QColor(0x88, 0x88, 0x88));
    return;
  }
  a.x0 = std::floor(std::log10(tmin));
  a.x1 = std::ceil(std::log10(tmax) + 1e-9);
  a.y0 = std::floor(std::log10(dmin));
  a.y1 = std::ceil(std::log10(dmax) + 1e-9);
  if (a.x1 - a.x0 < 1) a.x1 = a.x0 + 1;
  if (a.y1 - a.y0 < 1) a.y1 = a.y0 + 1;
  const QString unit =
      kind == allan::SensorKind::Gyro ? QStringLiteral("deg/h") : QStringLiteral("mg");
  drawLogFrame(d, a, QStringLiteral("averaging time \u03c4 [s]"),
               QStringLiteral("Allan deviation \u03c3(\u03c4) [%1]").arg(unit));
  p.save();
  p.setClipRect(a.r);
  p.setRenderHint(QPainter::Antialiasing);
  for (size_t i = 0; i < chs.size(); ++i) {
    const record::ChannelResult& c = *chs[i];
    const QColor col = kAxis[std::min<size_t>(i, 2)];
    QPolygonF band, line;
    for (const auto& pt : c.points)
      if (pt.dev > 0) band << a.map(pt.tau_s, (pt.hi > 0 ? pt.hi : pt.dev) * sc);
    for (auto it = c.points.rbegin(); it != c.points.rend(); ++it)
      if (it->dev > 0) band << a.map(it->tau_s, (it->lo > 0 ? it->lo : it->dev) * sc);
    QColor fill = col;
    fill.setAlpha(45);
    p.setPen(Qt::NoPen);
    p.setBrush(fill);
    p.drawPolygon(band);
    for (const auto& pt : c.points)
      if (pt.dev > 0) line << a.map(pt.tau_s, pt.dev * sc);
    p.setPen(QPen(col, d.mm(0.45)));
    p.setBrush(Qt::NoBrush);
    p.drawPolyline(line);
    // Slope lines of the read-outs and their read-out points.
    for (Term t : allan::kAllTerms) {
      const auto& ro = c.readout[size_t(t)];
      if (!ro.determined || !(ro.value_si > 0)) continue;
      const double C = ro.value_si * allan::lineCoeffPerValue(t) * sc;
      const double s = allan::termSlope(t);
      QColor lc = col;
      lc.setAlpha(170);
      QPen pen(lc, d.mm(0.25), Qt::DashLine);
      p.setPen(pen);
      const double ta = std::pow(10.0, a.x0), tb = std::pow(10.0, a.x1);
      p.drawLine(a.map(ta, C * std::pow(ta, s)), a.map(tb, C * std::pow(tb, s)));
      // Where the line touches the curve.
      p.setPen(QPen(col, d.mm(0.25)));
      p.setBrush(col);
      const QPointF touch = a.map(ro.tau_s, C * std::pow(ro.tau_s, s));
      p.drawEllipse(touch, d.mm(0.8), d.mm(0.8));
      // Where the value is read (IEEE 952): open marker with the term letter.
      const double rt = allan::readoutTau(t);
      const QPointF rp = rt > 0 ? a.map(rt, C * std::pow(rt, s)) : touch;
      p.setBrush(Qt::white);
      p.drawRect(QRectF(rp.x() - d.mm(0.9), rp.y() - d.mm(0.9), d.mm(1.8), d.mm(1.8)));
      d.font(6, true);
      d.text(QRectF(rp.x() + d.mm(1), rp.y() - d.mm(4), d.mm(6), d.mm(3.5)),
             QString::fromLatin1(allan::termName(t)), Qt::AlignLeft | Qt::AlignVCenter, col);
    }
  }
  p.restore();
  // Legend under the plot.
  d.font(6.5);
  double x = a.r.left();
  const double y = box.bottom() - d.mm(5);
  for (size_t i = 0; i < chs.size() && i < 3; ++i) {
    p.setPen(QPen(kAxis[i], d.mm(0.6)));
    p.drawLine(QPointF(x, y + d.mm(2)), QPointF(x + d.mm(5), y + d.mm(2)));
    d.text(QRectF(x + d.mm(6), y, d.mm(12), d.mm(4)), QString::fromStdString(chs[i]->axis));
    x += d.mm(12);
  }
  (void)x;
}

QString tempText(const std::optional<record::TempStats>& t) {
  if (!t || t->n == 0) return QStringLiteral("\u2013");
  return QStringLiteral("%1 \u2026 %2 \u00b0C")
      .arg(t->min_degC, 0, 'f', 2)
      .arg(t->max_degC, 0, 'f', 2);
}

// Worst (largest) determined value of a term over a board's axes of one sensor.
std::optional<double> worst(const ReportBoard& b, const std::string& sensor, Term t) {
  std::optional<double> w;
  for (const auto& c : b.channels)
    if (c.sensor == sensor && c.params[size_t(t)].determined) {
      const double v = allan::toDisplay(c.kind, t, c.params[size_t(t)].value_si);
      w = w ? std::max(*w, v) : v;
    }
  return w;
}

// What every page's header and footer show: the report's title, page k of n.
struct PageHeading {
  QString title, footer;
  int page = 0, pages = 0;
};

// The first page: the report's items, every board against the thresholds,
// the thresholds and where they come from.
void summaryPage(Doc& d, const ReportInput& in, const PageHeading& h) {
  const double W = d.page().width();
  double y = d.header(QStringLiteral("Characterization report"), h.title, h.page, h.pages, h.footer);
  y = d.section(y, QStringLiteral("Summary"));
  {
    std::vector<std::vector<Doc::Cell>> rows{{{"item"}, {"value"}}};
    for (const auto& [k, v] : in.info)
      rows.push_back({{QString::fromStdString(k)}, {QString::fromStdString(v)}});
    y = d.table(y, {1, 3}, rows, 8, 2);
  }
  y = d.section(y, QStringLiteral("Boards against the thresholds"));
  {
    std::vector<std::vector<Doc::Cell>> rows{{{"board"},
                                              {"serial"},
                                              {"face"},
                                              {"gyr N [\u00b0/\u221ah]"},
                                              {"gyr B [\u00b0/h]"},
                                              {"acc N [m/s/\u221ah]"},
                                              {"acc B [mg]"},
                                              {"temperature"},
                                              {"verdict"}}};
    auto cell = [](std::optional<double> v) {
      return Doc::Cell{v ? num(*v, 3) : QStringLiteral("n.d.")};
    };
    for (const auto& b : in.boards) {
      int judged = 0;
      const bool ok = passes(b, in.thresholds, &judged);
      const bool check = judgesInconsistent(b, in.thresholds);
      rows.push_back({{QString::fromStdString(b.slot)},
                      {QString::fromStdString(b.serial)},
                      {b.face.empty() ? QStringLiteral("\u2013") : QString::fromStdString(b.face)},
                      cell(worst(b, "gyr", Term::N)),
                      cell(worst(b, "gyr", Term::B)),
                      cell(worst(b, "acc", Term::N)),
                      cell(worst(b, "acc", Term::B)),
                      {tempText(b.temp)},
                      {judged == 0 ? QStringLiteral("not judged")
                       : check     ? QStringLiteral("CHECK")
                       : ok        ? QStringLiteral("PASS")
                                   : QStringLiteral("FAIL"),
                       judged == 0 ? kInk
                       : check     ? kFail
                       : ok        ? kPass
                                   : kFail,
                       true}});
    }
    y = d.table(y, {0.6, 1.2, 0.6, 1.2, 1.0, 1.3, 1.0, 1.8, 1.0}, rows, 8, 3);
    d.font(7, false, true);
    d.text(QRectF(0, y - d.mm(2), W, d.mm(5)),
           QStringLiteral("Largest value over the board's three axes; the verdict judges every "
                          "axis and term that has a limit. CHECK: a judged value is the slope "
                          "read-out because the IEEE 952 fit does not hold there (board page)."),
           Qt::AlignLeft | Qt::AlignVCenter, QColor(0x55, 0x55, 0x55));
    y += d.mm(4);
  }
  y = d.section(y, QStringLiteral("Thresholds (pass: value \u2264 limit)"));
  {
    std::vector<std::vector<Doc::Cell>> rows{{{"sensor"}, {"term"}, {"limit"}, {"unit"}}};
    for (const auto& [k, v] : in.thresholds.max_display) {
      const allan::SensorKind kind =
          k.first == "gyr" ? allan::SensorKind::Gyro : allan::SensorKind::Accel;
      rows.push_back({{QString::fromStdString(k.first)},
                      {QString::fromLatin1(allan::termName(k.second))},
                      {num(v, 4)},
                      {QString::fromLatin1(allan::termUnit(kind, k.second).display)}});
    }
    y = d.table(y, {1, 1, 1, 2}, rows, 8, 2);
    d.font(7, false, true);
    d.text(QRectF(0, y - d.mm(2), W, d.mm(10)),
           QStringLiteral("Source: ") + QString::fromStdString(in.thresholds.source) +
               QStringLiteral(". Terms without a limit are not judged; n.d. = not determined by "
                              "the data."),
           Qt::AlignLeft | Qt::AlignTop | Qt::TextWordWrap, QColor(0x55, 0x55, 0x55));
  }
}

// A board's page: its Allan deviation plots, the fit warnings, every term
// with its interval, read-out, limit and verdict.
void boardPage(Doc& d, const ReportInput& in, const ReportBoard& b, const PageHeading& h) {
  const double W = d.page().width();
  double y = d.header(
      QStringLiteral("Board %1 \u2014 %2")
          .arg(QString::fromStdString(b.slot), QString::fromStdString(b.serial)),
      QStringLiteral("%1  \u00b7  face %2  \u00b7  temperature %3")
          .arg(h.title, b.face.empty() ? QStringLiteral("\u2013") : QString::fromStdString(b.face),
               tempText(b.temp)),
      h.page, h.pages, h.footer);
  std::vector<const record::ChannelResult*> gyr, acc;
  for (const auto& c : b.channels) (c.kind == allan::SensorKind::Gyro ? gyr : acc).push_back(&c);
  const double ph = d.mm(95);
  allanPlot(d, QRectF(0, y, W / 2 - d.mm(2), ph), QStringLiteral("Gyroscope"), gyr);
  allanPlot(d, QRectF(W / 2 + d.mm(2), y, W / 2 - d.mm(2), ph), QStringLiteral("Accelerometer"),
            acc);
  y += ph;
  d.font(7, false, true);
  d.text(
      QRectF(0, y - d.mm(1), W, d.mm(8)),
      QStringLiteral("Band: confidence interval of each point. Dashed: the slope lines "
                     "\u22121 Q, \u2212\u00bd N, 0 B, +\u00bd K, +1 R touching the curve "
                     "from below (\u25cf where they touch, \u25a1 where the term is read: "
                     "Q at \u221a3 s, N at 1 s, K at 3 s, R at \u221a2 s, B on the flat line)."),
      Qt::AlignLeft | Qt::AlignTop | Qt::TextWordWrap, QColor(0x55, 0x55, 0x55));
  y += d.mm(8);
  y = d.section(y, QStringLiteral("Noise parameters (IEEE Std 952 fit; interval at the curve's "
                                  "confidence level)"));
  // First: where the fitted model leaves the data's band (issue 18).
  for (const auto& c : b.channels) {
    if (c.fit_warning.empty()) continue;
    d.font(8, true);
    d.text(QRectF(0, y, W, d.mm(9)),
           QString::fromStdString(c.name) + QStringLiteral(": ") +
               QString::fromStdString(c.fit_warning),
           Qt::AlignLeft | Qt::AlignTop | Qt::TextWordWrap, kFail);
    y += d.mm(9);
  }
  std::vector<std::vector<Doc::Cell>> rows{{{"channel"},
                                            {"term"},
                                            {"value"},
                                            {"low"},
                                            {"high"},
                                            {"unit"},
                                            {"read-out"},
                                            {"limit"},
                                            {"verdict"}}};
  for (const auto& c : b.channels)
    for (Term t : allan::kAllTerms) {
      const auto& pv = c.params[size_t(t)];
      const auto& ro = c.readout[size_t(t)];
      if (!pv.determined && t != Term::N && t != Term::B) continue;
      const QString unit = QString::fromLatin1(allan::termUnit(c.kind, t).display);
      const auto lim = in.thresholds.limit(c.sensor, t);
      Doc::Cell verdict{QStringLiteral("\u2013")};
      if (pv.determined && lim) {
        const bool ok = allan::toDisplay(c.kind, t, pv.value_si) <= *lim;
        verdict = {pv.inconsistent ? QStringLiteral("CHECK")
                   : ok            ? QStringLiteral("PASS")
                                   : QStringLiteral("FAIL"),
                   ok && !pv.inconsistent ? kPass : kFail, true};
      }
      rows.push_back({{QString::fromStdString(c.name)},
                      {QString::fromLatin1(allan::termName(t)) + QStringLiteral(" (") +
                       QString::fromUtf8(kSlopeText[int(t)]) + QStringLiteral(")")},
                      {pv.determined ? num(allan::toDisplay(c.kind, t, pv.value_si)) +
                                           (pv.from_readout ? QStringLiteral(" (read-out)")
                                                            : QString())
                                     : QStringLiteral("n.d.")},
                      {pv.determined ? num(allan::toDisplay(c.kind, t, pv.lo_si)) : QString()},
                      {pv.determined ? num(allan::toDisplay(c.kind, t, pv.hi_si)) : QString()},
                      {unit},
                      {ro.determined ? QStringLiteral("%1 @ %2 s")
                                           .arg(num(allan::toDisplay(c.kind, t, ro.value_si), 3),
                                                num(ro.tau_s, 3))
                                     : QString()},
                      {lim ? num(*lim, 3) : QStringLiteral("\u2013")},
                      verdict});
    }
  y = d.table(y, {1.1, 0.8, 1.6, 0.9, 0.9, 1.2, 1.4, 0.7, 0.8}, rows, 7, 2);
}

// The weight table's page: the weights per body axis and how they were made.
void weightsPage(Doc& d, const ReportInput& in, const fusion::WeightTable& t, const PageHeading& h) {
  double y = d.header(
      QStringLiteral("Fusion weights"),
      QStringLiteral("%1  \u00b7  %2").arg(h.title, QString::fromStdString(in.weights_label)),
      h.page, h.pages, h.footer);
  y = d.section(y, QStringLiteral("Weight table (per body axis; each column sums to 1)"));
  std::vector<std::vector<Doc::Cell>> rows{{{"board"}, {"serial"}}};
  for (int s = 0; s < fusion::kSensors; ++s)
    for (const char* ax : {"x", "y", "z"})
      rows[0].push_back({QStringLiteral("%1 %2").arg(
          QString::fromLatin1(fusion::sensorName(fusion::Sensor(s))), QString::fromLatin1(ax))});
  for (size_t bi = 0; bi < t.boards(); ++bi) {
    std::vector<Doc::Cell> r{
        {QString::fromStdString(t.board_ids[bi])},
        {bi < t.serials.size() ? QString::fromStdString(t.serials[bi]) : QString()}};
    for (int s = 0; s < fusion::kSensors; ++s)
      for (int ax = 0; ax < 3; ++ax)
        r.push_back({bi < t.weights[size_t(s)].size()
                         ? QString::number(t.weights[size_t(s)][bi][size_t(ax)], 'f', 4)
                         : QString()});
    rows.push_back(r);
  }
  y = d.table(y, {0.8, 1.4, 1, 1, 1, 1, 1, 1, 1, 1, 1}, rows);
  std::vector<std::vector<Doc::Cell>> meta{{{"property"}, {"value"}}};
  meta.push_back({{"method"}, {QString::fromLatin1(fusion::methodName(t.method))}});
  for (int s = 0; s < fusion::kSensors; ++s)
    meta.push_back({{QStringLiteral("%1 method").arg(fusion::sensorName(fusion::Sensor(s)))},
                    {QString::fromLatin1(fusion::methodName(t.sensor_method[size_t(s)])) +
                     (t.note[size_t(s)].empty()
                          ? QString()
                          : QStringLiteral(" (") + QString::fromStdString(t.note[size_t(s)]) +
                                QStringLiteral(")"))}});
  meta.push_back({{"batch"}, {QString::fromStdString(t.batch)}});
  meta.push_back({{"source"}, {QString::fromStdString(t.source)}});
  meta.push_back({{"created"}, {QString::fromStdString(t.created_utc)}});
  meta.push_back(
      {{"rate"}, {t.rate_hz > 0 ? num(t.rate_hz) + QStringLiteral(" Hz") : QString()}});
  y = d.table(y, {1, 4}, meta, 8, 2);
}

// Every board's temperature over the session against the +-1 degC band, and
// its statistics.
void temperaturePage(Doc& d, const ReportInput& in, const PageHeading& h) {
  const double W = d.page().width();
  double y = d.header(QStringLiteral("Temperature history"), h.title, h.page, h.pages, h.footer);
  double t0 = kInf, t1 = -kInf, lo = kInf, hi = -kInf, sum = 0;
  size_t n = 0;
  for (const auto& b : in.boards)
    for (const auto& pt : b.temperature) {
      t0 = std::min(t0, pt.t_s);
      t1 = std::max(t1, pt.t_s);
      lo = std::min(lo, pt.degC);
      hi = std::max(hi, pt.degC);
      sum += pt.degC;
      ++n;
    }
  const double mean = sum / double(std::max<size_t>(n, 1));
  lo = std::min(lo, mean - 1.5);
  hi = std::max(hi, mean + 1.5);
  if (!(t1 > t0)) t1 = t0 + 1;
  const bool hours = t1 - t0 > 3 * 3600;
  const double tsc = hours ? 1.0 / 3600 : 1.0 / 60;
  QRectF r(d.mm(17), y + d.mm(4), W - d.mm(19), d.mm(110));
  QPainter& pp = d.p();
  pp.fillRect(r, Qt::white);
  auto map = [&](double t, double T) {
    return QPointF(r.left() + (t - t0) / (t1 - t0) * r.width(),
                   r.bottom() - (T - lo) / (hi - lo) * r.height());
  };
  d.font(6.5);
  const double span = (t1 - t0) * tsc;
  const double step = std::pow(10.0, std::floor(std::log10(span / 2)));
  for (double v = 0; v <= span + 1e-9; v += step * (span / step > 8 ? 2 : 1)) {
    const double x = map(t0 + v / tsc, lo).x();
    pp.setPen(QPen(kGrid, d.mm(0.2)));
    pp.drawLine(QPointF(x, r.top()), QPointF(x, r.bottom()));
    d.text(QRectF(x - d.mm(8), r.bottom() + d.mm(0.5), d.mm(16), d.mm(4)), num(v, 3),
           Qt::AlignHCenter | Qt::AlignTop);
  }
  for (double T = std::ceil(lo * 2) / 2; T <= hi; T += (hi - lo) > 10 ? 2 : 0.5) {
    const double yy = map(t0, T).y();
    pp.setPen(QPen(kGrid, d.mm(0.2)));
    pp.drawLine(QPointF(r.left(), yy), QPointF(r.right(), yy));
    d.text(QRectF(r.left() - d.mm(11), yy - d.mm(2), d.mm(10), d.mm(4)), num(T, 4),
           Qt::AlignRight | Qt::AlignVCenter);
  }
  // The +-1 degC stability requirement of issue #7 around the mean.
  pp.setPen(QPen(kFail, d.mm(0.25), Qt::DashLine));
  for (double T : {mean - 1, mean + 1}) pp.drawLine(map(t0, T), map(t1, T));
  pp.save();
  pp.setClipRect(r);
  pp.setRenderHint(QPainter::Antialiasing);
  for (size_t bi = 0; bi < in.boards.size(); ++bi) {
    QPolygonF line;
    for (const auto& pt : in.boards[bi].temperature) line << map(pt.t_s, pt.degC);
    pp.setPen(QPen(kBoardColors[bi % 8], d.mm(0.4)));
    pp.drawPolyline(line);
  }
  pp.restore();
  pp.setPen(QPen(kInk, d.mm(0.3)));
  pp.setBrush(Qt::NoBrush);
  pp.drawRect(r);
  d.font(7);
  d.text(QRectF(r.left(), r.bottom() + d.mm(4.5), r.width(), d.mm(4)),
         hours ? QStringLiteral("device time since start [h]")
               : QStringLiteral("device time since start [min]"),
         Qt::AlignHCenter | Qt::AlignTop);
  pp.save();
  pp.translate(r.left() - d.mm(14), r.center().y());
  pp.rotate(-90);
  d.text(QRectF(-r.height() / 2, -d.mm(2), r.height(), d.mm(4)),
         QStringLiteral("board temperature [\u00b0C]"), Qt::AlignCenter);
  pp.restore();
  double x = r.left();
  const double ly = r.bottom() + d.mm(10);
  d.font(7);
  for (size_t bi = 0; bi < in.boards.size(); ++bi) {
    pp.setPen(QPen(kBoardColors[bi % 8], d.mm(0.6)));
    pp.drawLine(QPointF(x, ly + d.mm(2)), QPointF(x + d.mm(5), ly + d.mm(2)));
    d.text(QRectF(x + d.mm(6), ly, d.mm(22), d.mm(4)),
           QString::fromStdString(in.boards[bi].slot));
    x += d.mm(16);
  }
  pp.setPen(QPen(kFail, d.mm(0.25), Qt::DashLine));
  pp.drawLine(QPointF(x, ly + d.mm(2)), QPointF(x + d.mm(5), ly + d.mm(2)));
  d.text(QRectF(x + d.mm(6), ly, d.mm(80), d.mm(4)),
         QStringLiteral("mean \u00b1 1 \u00b0C (stability requirement)"));
  y = r.bottom() + d.mm(18);
  std::vector<std::vector<Doc::Cell>> rows{{{"board"},
                                            {"min [\u00b0C]"},
                                            {"max [\u00b0C]"},
                                            {"mean [\u00b0C]"},
                                            {"sd [\u00b0C]"},
                                            {"within \u00b11 \u00b0C"}}};
  for (const auto& b : in.boards) {
    if (!b.temp || b.temp->n == 0) continue;
    const bool ok =
        b.temp->max_degC - b.temp->mean_degC <= 1 && b.temp->mean_degC - b.temp->min_degC <= 1;
    rows.push_back(
        {{QString::fromStdString(b.slot)},
         {QString::number(b.temp->min_degC, 'f', 2)},
         {QString::number(b.temp->max_degC, 'f', 2)},
         {QString::number(b.temp->mean_degC, 'f', 2)},
         {QString::number(b.temp->std_degC, 'f', 3)},
         {ok ? QStringLiteral("yes") : QStringLiteral("NO"), ok ? kPass : kFail, true}});
  }
  d.table(y, {1, 1, 1, 1, 1, 1.3}, rows);
}

}  // namespace

Result<int> writeReport(const ReportInput& in, const QString& pdf_path, const Progress& progress) {
  QPdfWriter w(pdf_path);
  w.setPageSize(QPageSize(QPageSize::A4));
  w.setResolution(300);
  w.setPageMargins(QMarginsF(14, 12, 14, 12), QPageLayout::Millimeter);
  w.setTitle(QString::fromStdString(in.title));
  w.setCreator(QStringLiteral("RIMU " RIMU_VERSION));
  QPainter p;
  if (!p.begin(&w)) return Error{pdf_path.toStdString() + ": cannot write the PDF"};
  Doc d(w, p);
  PageHeading h;
  h.pages = pageCount(in);
  h.title = QString::fromStdString(in.title);
  h.footer = QStringLiteral("RIMU %1 characterization report \u2014 %2")
                 .arg(QStringLiteral(RIMU_VERSION), h.title);
  // Before each page: the caller may stop; the half-written file is removed.
  auto next = [&]() {
    if (h.page > 0) w.newPage();
    ++h.page;
    return !progress || progress(h.page - 1, h.pages);
  };
  auto cancelled = [&]() -> Result<int> {
    p.end();
    QFile::remove(pdf_path);
    return Error{pdf_path.toStdString() + ": cancelled"};
  };

  if (!next()) return cancelled();
  summaryPage(d, in, h);
  for (const auto& b : in.boards) {
    if (!next()) return cancelled();
    boardPage(d, in, b, h);
  }
  if (in.weights) {
    if (!next()) return cancelled();
    weightsPage(d, in, *in.weights, h);
  }
  if (hasTemperatures(in)) {
    if (!next()) return cancelled();
    temperaturePage(d, in, h);
  }
  if (!p.end()) return Error{pdf_path.toStdString() + ": writing the PDF failed"};
  if (progress) progress(h.page, h.pages);
  qCInfo(lcReport, "%s: %d pages", qPrintable(pdf_path), h.page);
  return h.page;
}

}  // namespace rimu::report
