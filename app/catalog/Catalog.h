// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The catalog of boards and batches (docs/catalog.md): batches; boards
// (serial, batch, mounting face); sessions (kind, start, duration, file,
// temperature statistics); noise parameters per board and axis with their
// intervals and the Allan curves they came from; weight tables, versioned
// per batch, with the session they came from.
//
// Qt SQL: SQLite by default (QStandardPaths::AppDataLocation/catalog.sqlite),
// any location by `--db PATH` or RIMU_CATALOG ("sqlite:PATH", a plain path,
// or "postgresql://user:pass@host:port/db" through QPSQL when that driver is
// installed). The SQL is kept portable (no AUTOINCREMENT, ids allocated in
// the importing transaction, DOUBLE PRECISION, VARCHAR/TEXT), so the same
// migrations run on PostgreSQL.
//
// The schema is versioned: schema_version holds the version of every
// migration applied; opening applies the missing ones, each in one
// transaction. A database newer than this program, a database that is not a
// RIMU catalog and a corrupt file are refused with one clear line.
#include <QSqlDatabase>
#include <QString>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "record/AllanJsonReader.h"
#include "record/RecordingScan.h"
#include "common/Result.h"
#include "fusion/WeightTable.h"

namespace rimu::catalog {

inline constexpr int kSchemaVersion = 4;

// A PostgreSQL location, postgresql://[USER@][HOST][:PORT]/DB[?OPTIONS]:
// OPTIONS are host (a name, an address or a Unix socket directory), port,
// and the libpq parameters sslmode, sslrootcert, sslcert, sslkey, sslcrl,
// service, passfile, connect_timeout, application_name,
// target_session_attrs, passed through. A password (in the URL or as an
// option) is refused: libpq reads it from ~/.pgpass, $PGPASSFILE or a
// service file. Errors name what is wrong.
struct PgConnection {
  QString host, user, database;
  int port = -1;
  QString options;  // "k=v;k=v" (QSqlDatabase::setConnectOptions)
};
Result<PgConnection> pgConnection(const QString& location);

// Where the catalog is: the --db PATH if given, else RIMU_CATALOG, else the
// default file. Returned as a location string ("sqlite:PATH" or a URL).
QString resolveLocation(const QString& db_option);
// QStandardPaths::GenericDataLocation/rimu/catalog.sqlite
// (~/.local/share/rimu/catalog.sqlite): the same for rimu and rimu-station.
QString defaultLocation();

struct BatchRow {
  std::string name, created_utc;
  int boards = 0, sessions = 0, weight_tables = 0;
};
struct BoardRow {
  std::string serial, batch, face, note;
  int sessions = 0;
};
struct SessionRow {
  int64_t id = 0;
  std::string batch, kind, start_utc, file, imported_utc;
  double duration_s = 0;
  std::optional<record::TempStats> temp;  // every board of the session
  int boards = 0;
};

// One board's noise of one session.
struct NoiseRow {
  std::string sensor, axis;  // "gyr", "x"
  allan::Term term = allan::Term::N;
  record::TermValue value;
  record::TermReadout readout;
};
struct BoardSession {
  SessionRow session;
  std::string slot;  // "b1": the board's place in that session's stream
  std::optional<record::TempStats> temp;
  std::vector<NoiseRow> noise;
};
struct BoardHistory {
  BoardRow board;
  std::vector<BoardSession> sessions;  // oldest first
};

// A batch with outliers: for every sensor, axis and term the boards' values
// (each board's newest session), their median and a robust sigma
// (common/Statistics.h: medianAndRobustSigma, 1.4826 MAD); a value more than
// `k_sigma` robust sigmas from the median is an outlier. Needs 3 or more
// boards with the term.
struct TermSpread {
  std::string sensor, axis;
  allan::Term term = allan::Term::N;
  double median_si = 0, sigma_si = 0;
  struct Value {
    std::string serial;
    double value_si = 0, z = 0;  // z = (value - median) / sigma (0 when sigma is 0)
    bool outlier = false;
  };
  std::vector<Value> values;
};
struct BatchView {
  BatchRow batch;
  std::vector<BoardRow> boards;
  std::vector<TermSpread> terms;  // only terms some board has
  double k_sigma = 2;
  int outliers() const;
};

// Two batches compared per sensor and term, pooling axes and boards: median
// and robust sigma of each; the ratio of medians; "differs" when the medians
// are further apart than 2 combined standard errors of the median
// (SE = 1.2533 sigma / sqrt(n) for normal data).
struct TermComparison {
  std::string sensor;
  allan::Term term = allan::Term::N;
  int n_a = 0, n_b = 0;
  double median_a = 0, median_b = 0, sigma_a = 0, sigma_b = 0;
  double ratio = 0;  // median_b / median_a
  bool differs = false;
};

// A calibration file (core/calib, docs/calibration.md) kept in the catalog:
// versioned per cube (1, 2, ... in import order), with the date it was made,
// the session it came from and the boards it calibrates. The file's bytes
// are kept exactly (body, with their length and SHA-256).
struct CalibrationBoardRow {
  std::string board;  // the calibration's board id ("b1")
  std::string kinds;  // what it calibrates: "acc,gyr,align,mag_align,latency,thermal"
};
struct CalibrationRow {
  int64_t id = 0;
  std::string cube;
  int version = 0;
  int64_t session_id = 0;  // 0: none
  std::string calibrated_utc, imported_utc, reference, source, file, sha256;
  int64_t bytes = 0;
  std::vector<CalibrationBoardRow> boards;
};
struct CalibrationImport {
  std::string cube;           // required
  int64_t session_id = 0;     // the session it came from (0: none)
  std::string calibrated_utc;  // when it was made (empty: now)
  std::string file;           // where it was read from
};

struct ImportOptions {
  std::string batch;                          // required unless the table names one
  std::map<std::string, std::string> serial;  // slot "b1" -> serial
  std::map<std::string, std::string> face;    // slot "b1" -> "+X"
  std::string kind = "allan";                 // session kind
  std::string start_utc;                      // empty: unknown
  double duration_s = 0;
  std::string file;                     // what was imported (recorded in the session)
  const record::RecordingScan* scan = nullptr;  // temperatures, DEVICE_INFO serials and faces
  // The source's SHA-256 (hex; SessionFiles::source_sha256): a session of the
  // batch with the same one is not imported again. Empty: not checked.
  std::string source_sha256;
};
struct ImportSummary {
  int64_t session_id = 0;
  bool already = false;  // the source was imported into the batch before, as session_id: nothing written
  int boards = 0, params = 0, points = 0;
  std::vector<std::string> serials;
};

class Catalog {
 public:
  // Opens (creating a SQLite file and its directory when missing) and
  // migrates to kSchemaVersion.
  static Result<Catalog> open(const QString& location);
  Catalog(Catalog&& o) noexcept;
  Catalog& operator=(Catalog&&) = delete;
  Catalog(const Catalog&) = delete;
  ~Catalog();

  const QString& location() const { return location_; }
  int schemaVersion() const { return version_; }

  Result<ImportSummary> importAllan(const record::AllanResult& r, const ImportOptions& opt);
  // A weight table: version = the batch's last + 1. session_id 0 = none.
  Result<int> importWeights(const fusion::WeightTable& t, const std::string& batch,
                            int64_t session_id, const std::string& file);

  // A calibration file's exact bytes; refused with calib::parseCalibration's
  // one-line error when it is not a valid calibration. Version = the
  // cube's last + 1.
  Result<CalibrationRow> importCalibration(const std::string& bytes, const CalibrationImport& in);
  // Oldest first; one cube when given.
  Result<std::vector<CalibrationRow>> calibrations(const std::string& cube = {});
  // The bytes imported as calibration `id`, checked against their SHA-256.
  Result<std::string> calibrationBytes(int64_t id);

  Result<std::vector<BatchRow>> batches();
  // One batch by name (nullopt: none).
  Result<std::optional<BatchRow>> batchRow(const std::string& name);
  Result<std::vector<BoardRow>> boards(const std::string& batch = {});
  Result<std::vector<SessionRow>> sessions(const std::string& batch = {});
  Result<BoardHistory> boardHistory(const std::string& serial);
  Result<BatchView> batch(const std::string& name, double k_sigma = 2);
  Result<std::vector<TermComparison>> compare(const std::string& a, const std::string& b);
  // For reports: the curves of a session's channels (board slot order).
  Result<std::vector<record::ChannelResult>> sessionChannels(int64_t session_id);
  Result<std::vector<std::vector<record::TempPoint>>> sessionTemperatures(int64_t session_id);
  // The newest weight table of a batch (nullopt when none), with its version.
  Result<std::optional<std::pair<int, fusion::WeightTable>>> latestWeights(
      const std::string& batch);
  // The newest session of each board of a batch.
  Result<std::vector<std::pair<BoardRow, int64_t>>> newestSessions(const std::string& batch);

 private:
  explicit Catalog(QString location, QString connection);
  Status migrate();
  QString location_, connection_;
  int version_ = 0;
};

// The migrations, oldest first: version N's statements take a version N-1
// catalog to N (and are recorded in schema_version in the same transaction).
struct Migration {
  int version;
  const char* what;
  std::vector<const char*> sql;
};
const std::vector<Migration>& migrations();

}  // namespace rimu::catalog
