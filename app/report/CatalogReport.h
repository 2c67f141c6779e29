// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What a report shows, gathered from Allan results or from the catalog: the
// one place `rimu report` and the station's catalog view build a
// ReportInput (docs/reports.md).
#include <string>
#include <vector>

#include "catalog/Catalog.h"
#include "report/Report.h"

namespace rimu::report {

// The board channels (b<N>.gyr.*, b<N>.acc.*) grouped per board, in slot
// order, gyroscope axes before accelerometer axes.
std::vector<ReportBoard> reportBoards(const std::vector<record::ChannelResult>& channels);

// A batch from the catalog: each board's newest session (curves, parameters,
// read-outs, temperatures) and the batch's newest weight table. `k_sigma`
// is the outlier threshold named on the summary. Error when the batch is
// unknown or has no characterized board.
Result<ReportInput> batchReport(catalog::Catalog& cat, const std::string& batch,
                                double k_sigma = 2);

}  // namespace rimu::report
