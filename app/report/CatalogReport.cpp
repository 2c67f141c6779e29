// SPDX-License-Identifier: GPL-3.0-or-later
#include "report/CatalogReport.h"

#include <algorithm>
#include <cstdio>
#include <optional>

namespace rimu::report {

using namespace rimu::catalog;

std::vector<ReportBoard> reportBoards(const std::vector<record::ChannelResult>& channels) {
  std::vector<ReportBoard> out;
  for (const record::ChannelResult& c : channels) {
    if (!c.isBoard() || !c.has_params) continue;
    auto it = std::find_if(out.begin(), out.end(),
                           [&](const ReportBoard& b) { return b.slot == c.source; });
    if (it == out.end()) {
      out.push_back({});
      out.back().slot = c.source;
      it = out.end() - 1;
    }
    it->channels.push_back(c);
  }
  std::sort(out.begin(), out.end(), [](const ReportBoard& a, const ReportBoard& b) {
    return std::stoi(a.slot.substr(1)) < std::stoi(b.slot.substr(1));
  });
  for (auto& b : out)
    std::stable_sort(b.channels.begin(), b.channels.end(),
                     [](const record::ChannelResult& x, const record::ChannelResult& y) {
                       if (x.kind != y.kind) return x.kind == allan::SensorKind::Gyro;
                       return x.axis < y.axis;
                     });
  return out;
}

Result<ReportInput> batchReport(Catalog& catalog, const std::string& name, double k_sigma) {
  Catalog* cat = &catalog;
  auto view = cat->batch(name, k_sigma);
  if (!view) return view.error();
  auto newest = cat->newestSessions(name);
  if (!newest) return newest.error();
  ReportInput in;
  in.title = "Batch " + name;
  in.info.push_back({"batch", name});
  in.info.push_back({"catalog", cat->location().toStdString()});
  in.info.push_back({"boards", std::to_string(view->boards.size())});
  in.info.push_back({"sessions", std::to_string(view->batch.sessions)});
  char sigma[32];
  std::snprintf(sigma, sizeof sigma, "%.3g", k_sigma);
  in.info.push_back({std::string("outliers (> ") + sigma + " robust sigma from the batch median)",
                     std::to_string(view->outliers())});
  for (const auto& [board, session] : *newest) {
    if (session == 0) continue;
    auto chs = cat->sessionChannels(session);
    if (!chs) return chs.error();
    auto hist = cat->boardHistory(board.serial);
    if (!hist) return hist.error();
    std::string slot;
    std::optional<record::TempStats> temp;
    for (const auto& bs : hist->sessions)
      if (bs.session.id == session) {
        slot = bs.slot;
        temp = bs.temp;
      }
    std::vector<record::ChannelResult> mine;
    for (auto& c : *chs)
      if (c.source == slot) mine.push_back(c);
    auto bl = reportBoards(mine);
    if (bl.empty()) continue;
    ReportBoard b = std::move(bl[0]);
    b.slot = slot;
    b.serial = board.serial;
    b.face = board.face;
    b.temp = temp;
    auto temps = cat->sessionTemperatures(session);
    if (!temps) return temps.error();
    const int i = std::stoi(slot.substr(1)) - 1;
    if (i >= 0 && size_t(i) < temps->size()) b.temperature = (*temps)[size_t(i)];
    in.boards.push_back(std::move(b));
  }
  if (in.boards.empty()) return Error{"catalog: batch '" + name + "' has no characterized boards"};
  auto w = cat->latestWeights(name);
  if (!w) return w.error();
  if (*w) {
    in.weights = (*w)->second;
    in.weights_label = "weight table version " + std::to_string((*w)->first) + " of batch " + name;
  }
  return in;
}

}  // namespace rimu::report
