#include "maintbot/journal/journal.hpp"

#include <fcntl.h>
#include <fmt/chrono.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "maintbot/experiments/record_json.hpp"
#include "maintbot/journal/codec.hpp"
#include "maintbot/journal/sqlite.hpp"

namespace maintbot::journal {
namespace {

namespace fs = std::filesystem;
using internal::Database;
using internal::SqliteError;
using internal::Statement;
using nlohmann::json;

// One row per skill primitive: inserted when it starts, its end columns filled when it ends. A
// row whose end is NULL is a primitive the process was killed in; a resume runs it again in a
// new row with the same ap_index.
constexpr const char* kSchema = R"sql(
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE run (
  id INTEGER PRIMARY KEY CHECK (id = 1),
  scenario TEXT NOT NULL,
  fingerprint TEXT NOT NULL,
  campaign_seed INTEGER NOT NULL,
  trials_per_scenario INTEGER NOT NULL,
  seed INTEGER NOT NULL,
  profile TEXT NOT NULL,
  trial_index INTEGER NOT NULL,
  options TEXT NOT NULL,
  X_WA_true TEXT NOT NULL,
  X_WA_perceived TEXT NOT NULL,
  observations TEXT NOT NULL,
  perception TEXT NOT NULL,
  plan TEXT NOT NULL,
  planning_time_ms REAL NOT NULL,
  started_at TEXT NOT NULL,
  finished_at TEXT,
  success INTEGER,
  result TEXT);
CREATE TABLE primitive (
  seq INTEGER PRIMARY KEY AUTOINCREMENT,
  ap_index INTEGER NOT NULL,
  stage TEXT NOT NULL,
  sense TEXT NOT NULL,
  mp_index INTEGER NOT NULL,
  phase TEXT NOT NULL,
  attempt INTEGER NOT NULL,
  name TEXT NOT NULL,
  kind TEXT NOT NULL,
  component TEXT,
  component_index INTEGER,
  rule TEXT NOT NULL,
  X_WG TEXT NOT NULL,
  t_start REAL NOT NULL,
  started_at TEXT NOT NULL,
  t_end REAL,
  ended_at TEXT,
  outcome TEXT,
  signal TEXT,
  cause TEXT,
  detail TEXT,
  result TEXT,
  world TEXT,
  executor TEXT,
  sim_time REAL,
  sim_snapshot BLOB,
  paths TEXT);
CREATE TABLE resumption (
  seq INTEGER PRIMARY KEY AUTOINCREMENT,
  resumed_at TEXT NOT NULL,
  from_ap_index INTEGER NOT NULL,
  interrupted TEXT NOT NULL,
  pid INTEGER NOT NULL);
)sql";

std::string now_utc() {
  const auto now = std::chrono::system_clock::now();
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  return fmt::format("{:%Y-%m-%dT%H:%M:%S}.{:03d}Z",
                     fmt::gmtime(std::chrono::system_clock::to_time_t(now)), ms);
}

// FNV-1a over the bytes of the files a trial is built from: a resume refuses when they changed.
std::string fingerprint(const std::vector<fs::path>& files) {
  std::uint64_t h = 14695981039346656037ull;
  for (const fs::path& file : files) {
    std::ifstream in(file, std::ios::binary);
    if (!in) return "unreadable " + file.string();
    for (auto it = std::istreambuf_iterator<char>(in); it != std::istreambuf_iterator<char>();
         ++it) {
      h = (h ^ static_cast<unsigned char>(*it)) * 1099511628211ull;
    }
  }
  return fmt::format("fnv1a64:{:016x}", h);
}

// WAL: a commit appends to the log and readers never block the writer (the kill test polls the
// file while the trial writes it). synchronous=FULL: every commit is on disk before the next
// primitive starts, so it survives a power cut too, not only a killed process; one fsync per
// primitive end costs nothing against a primitive's seconds.
void configure_for_writing(Database& db) {
  db.exec("PRAGMA journal_mode=WAL;");
  db.exec("PRAGMA synchronous=FULL;");
}

// One writer per journal: two processes continuing the same run would interleave their rows. An
// advisory lock on "<journal>-lock", held while the Journal lives; a killed process loses it with
// its descriptors. Not on the database file itself: closing any descriptor of that file drops the
// process's POSIX locks on it, SQLite's included.
class WriterLock {
 public:
  explicit WriterLock(const fs::path& journal) {
    const fs::path lock = journal.string() + "-lock";
    fd_ = open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw JournalError(journal, "cannot open its lock file " + lock.string());
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      close(fd_);
      throw JournalError(journal, "in use by another maintbot process");
    }
  }
  ~WriterLock() { close(fd_); }
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace

JournalError::JournalError(const fs::path& path, const std::string& why)
    : ScenarioError(fmt::format("journal '{}': {}", path.string(), why)) {}

struct Journal::Impl {
  fs::path path;
  JournalContext context;
  const model::Assembly& prior;
  WriterLock lock;  // before the database: taken first, released last
  Database db;
  // Resuming: what the rebuilt trial must agree with.
  bool resuming = false;
  std::string recorded_plan;
  std::string recorded_world;
  std::string interrupted;
  std::size_t next_index = 0;  // ap_index of the next primitive
  std::int64_t current_row = -1;

  Impl(fs::path p, JournalContext c, const model::Assembly& a, Database::Mode mode)
      : path(std::move(p)), context(std::move(c)), prior(a), lock(path), db(path, mode) {}

  // Runs `write` in one transaction; any SQLite failure becomes a JournalError naming the file.
  template <class Write>
  void transaction(const char* what, Write&& write) {
    try {
      db.exec("BEGIN IMMEDIATE;");
      try {
        write();
        db.exec("COMMIT;");
      } catch (...) {
        db.exec("ROLLBACK;");
        throw;
      }
    } catch (const SqliteError& e) {
      throw JournalError(path, fmt::format("cannot record {}: {}", what, e.what()));
    }
  }
};

Journal::Journal(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Journal::~Journal() = default;

std::unique_ptr<Journal> Journal::create(const fs::path& path, JournalContext context,
                                         const model::Assembly& prior) {
  std::error_code ec;
  if (fs::exists(path, ec)) {
    throw JournalError(path, "exists already; resume it with 'maintbot resume' or remove it");
  }
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  try {
    auto impl = std::make_unique<Impl>(path, std::move(context), prior, Database::Mode::kCreate);
    configure_for_writing(impl->db);
    impl->transaction("the schema", [&] {
      impl->db.exec(kSchema);
      Statement meta(impl->db, "INSERT INTO meta (key, value) VALUES (?, ?)");
      for (const auto& [key, value] :
           {std::pair<std::string, std::string>{"format", std::string(kFormat)},
            {"schema_version", std::to_string(kSchemaVersion)},
            {"created_at", now_utc()}}) {
        meta.bind(1, key).bind(2, value).run();
      }
    });
    return std::unique_ptr<Journal>(new Journal(std::move(impl)));
  } catch (const SqliteError& e) {
    throw JournalError(path, fmt::format("cannot be created: {}", e.what()));
  }
}

JournalProgress read_progress(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw JournalError(path, "no such file");
  JournalProgress progress;
  try {
    Database db(path, Database::Mode::kReadOnly);
    Statement run(db, "SELECT finished_at IS NOT NULL, result FROM run");
    if (!run.step()) return progress;
    progress.started = true;
    progress.finished = run.integer(0) != 0;
    progress.result = run.text(1);
    Statement counts(db, "SELECT count(*), count(t_end) FROM primitive");
    if (counts.step()) {
      progress.primitives_started = static_cast<int>(counts.integer(0));
      progress.primitives_ended = static_cast<int>(counts.integer(1));
    }
    Statement world(
        db, "SELECT world FROM primitive WHERE t_end IS NOT NULL ORDER BY seq DESC LIMIT 1");
    if (world.step()) progress.world = world.text(0);
  } catch (const SqliteError& e) {
    throw JournalError(path, fmt::format("cannot be read: {}", e.what()));
  }
  return progress;
}

ResumePoint Journal::read(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw JournalError(path, "no such file");
  if (!fs::is_regular_file(path, ec)) throw JournalError(path, "not a file");
  ResumePoint point;
  try {
    // Read-write: opening runs SQLite's recovery of a log a killed writer left behind.
    Database db(path, Database::Mode::kReadWrite);
    std::string format;
    try {
      Statement q(db, "SELECT value FROM meta WHERE key = 'format'");
      if (q.step()) format = q.text(0);
    } catch (const SqliteError& e) {
      if (e.not_a_database())
        throw JournalError(path, "not a maintbot journal (not an SQLite database)");
      throw JournalError(path, fmt::format("not a maintbot journal ({})", e.what()));
    }
    if (format != kFormat) throw JournalError(path, "not a maintbot journal (no format tag)");
    {
      Statement q(db, "SELECT value FROM meta WHERE key = 'schema_version'");
      const std::string version = q.step() ? q.text(0) : "none";
      if (version != std::to_string(kSchemaVersion)) {
        throw JournalError(path, fmt::format("schema version {}, this maintbot reads version {}",
                                             version, kSchemaVersion));
      }
    }
    Statement run(
        db,
        "SELECT scenario, fingerprint, campaign_seed, trials_per_scenario, options, "
        "X_WA_true, X_WA_perceived, planning_time_ms, finished_at, success, observations, "
        "perception FROM run");
    if (!run.step()) {
      throw JournalError(path,
                         "no run header: the run was stopped before it started; run it again");
    }
    if (!run.is_null(8)) {
      throw JournalError(
          path, fmt::format("the run already finished at {} ({}); nothing to resume", run.text(8),
                            run.integer(9) != 0 ? "succeeded" : "failed"));
    }
    point.context.scenario = run.text(0);
    point.context.campaign_seed = static_cast<std::uint64_t>(run.integer(2));
    point.context.trials_per_scenario = static_cast<int>(run.integer(3));
    point.options = options_from_json(json::parse(run.text(4)));
    point.resume.world.X_WA_true = pose_from_json(json::parse(run.text(5)));
    point.resume.world.X_WA_perceived = pose_from_json(json::parse(run.text(6)));
    point.resume.planning_time_ms = run.real(7);
    point.resume.world.observations = observations_from_json(json::parse(run.text(10)));
    point.resume.world.perception = perception_from_json(json::parse(run.text(11)));
    const std::string recorded = run.text(1);
    const std::string now = fingerprint({point.context.scenario, point.options.arm_mjcf});
    if (recorded != now) {
      throw JournalError(path, fmt::format("its scenario '{}' or arm '{}' is not what it was when "
                                           "the run started ({} then, {} now)",
                                           point.context.scenario.string(), point.options.arm_mjcf,
                                           recorded, now));
    }
    Statement rows(db,
                   "SELECT ap_index, stage, name, kind, component_index, mp_index, X_WG, result, "
                   "executor, sim_time, sim_snapshot, paths FROM primitive WHERE t_end IS NOT NULL "
                   "ORDER BY seq");
    while (rows.step()) {
      if (rows.integer(0) != static_cast<std::int64_t>(point.resume.done.size())) {
        throw JournalError(path, fmt::format("primitive {} is recorded after {} others",
                                             rows.integer(0), point.resume.done.size()));
      }
      experiments::JournaledPrimitive p;
      p.stage = rows.text(1) == to_string(experiments::TrialStage::kAssembly)
                    ? experiments::TrialStage::kAssembly
                    : experiments::TrialStage::kDisassembly;
      p.name = rows.text(2);
      p.kind = enum_from_string(rows.text(3), skills::ApKind::kProcess);
      if (!rows.is_null(4)) p.component = static_cast<std::size_t>(rows.integer(4));
      p.mp_index = static_cast<std::size_t>(rows.integer(5));
      p.X_WG = pose_from_json(json::parse(rows.text(6)));
      p.result = result_from_json(json::parse(rows.text(7)));
      point.resume.done.push_back(std::move(p));
      point.resume.checkpoint.executor = executor_from_json(json::parse(rows.text(8)));
      point.resume.checkpoint.sim_time_s = rows.real(9);
      point.resume.checkpoint.sim = rows.text(10);
      point.resume.checkpoint.paths = paths_from_json(json::parse(rows.text(11)));
    }
    Statement open(db,
                   "SELECT ap_index, name, mp_index, stage FROM primitive WHERE t_end IS NULL AND "
                   "ap_index = ? ORDER BY seq DESC LIMIT 1");
    open.bind(1, static_cast<std::int64_t>(point.resume.done.size()));
    if (open.step()) {
      point.interrupted = fmt::format("primitive {} '{}' of MP {} in the {} run", open.integer(0),
                                      open.text(1), open.integer(2), open.text(3));
    }
  } catch (const SqliteError& e) {
    throw JournalError(path, fmt::format("cannot be read: {}", e.what()));
  } catch (const json::exception& e) {
    throw JournalError(path, fmt::format("holds a record it cannot parse: {}", e.what()));
  } catch (const std::invalid_argument& e) {
    throw JournalError(path, fmt::format("holds a record it cannot parse: {}", e.what()));
  }
  return point;
}

std::unique_ptr<Journal> Journal::resume(const fs::path& path, const ResumePoint& point,
                                         const model::Assembly& prior) {
  try {
    auto impl = std::make_unique<Impl>(path, point.context, prior, Database::Mode::kReadWrite);
    configure_for_writing(impl->db);
    impl->resuming = true;
    impl->next_index = point.resume.done.size();
    impl->interrupted = point.interrupted;
    Statement plan(impl->db, "SELECT plan FROM run");
    if (plan.step()) impl->recorded_plan = plan.text(0);
    Statement world(
        impl->db, "SELECT world FROM primitive WHERE t_end IS NOT NULL ORDER BY seq DESC LIMIT 1");
    if (world.step()) impl->recorded_world = world.text(0);
    return std::unique_ptr<Journal>(new Journal(std::move(impl)));
  } catch (const SqliteError& e) {
    throw JournalError(path, fmt::format("cannot be opened to continue: {}", e.what()));
  }
}

void Journal::begin(const experiments::TrialStart& start) {
  Impl& s = *impl_;
  const std::string plan = plan_to_json(start.disassembly, s.prior).dump();
  if (s.resuming) {
    if (plan != s.recorded_plan) {
      throw experiments::ResumeError(fmt::format(
          "journal '{}': the planner now gives another disassembly plan than the one recorded",
          s.path.string()));
    }
    return;
  }
  s.transaction("the run header", [&] {
    Statement q(s.db,
                "INSERT INTO run (id, scenario, fingerprint, campaign_seed, trials_per_scenario, "
                "seed, profile, trial_index, options, X_WA_true, X_WA_perceived, observations, "
                "perception, plan, planning_time_ms, started_at) VALUES (1, ?, ?, ?, ?, ?, ?, ?, "
                "?, ?, ?, ?, ?, ?, ?, ?)");
    q.bind(1, s.context.scenario.string())
        .bind(2, fingerprint({s.context.scenario, start.options.arm_mjcf}))
        .bind(3, static_cast<std::int64_t>(s.context.campaign_seed))
        .bind(4, s.context.trials_per_scenario)
        .bind(5, static_cast<std::int64_t>(start.options.seed))
        .bind(6, start.options.profile)
        .bind(7, start.options.index)
        .bind(8, options_to_json(start.options).dump())
        .bind(9, pose_to_json(start.world.X_WA_true).dump())
        .bind(10, pose_to_json(start.world.X_WA_perceived).dump())
        .bind(11, observations_to_json(start.world.observations).dump())
        .bind(12, perception_to_json(start.world.perception).dump())
        .bind(13, plan)
        .bind(14, start.planning_time_ms)
        .bind(15, now_utc())
        .run();
  });
}

void Journal::primitive_started(experiments::TrialStage stage, const skills::ApStart& start) {
  Impl& s = *impl_;
  const skills::SkillPrimitive& ap = start.ap;
  s.transaction("a primitive's start", [&] {
    Statement q(s.db,
                "INSERT INTO primitive (ap_index, stage, sense, mp_index, phase, attempt, name, "
                "kind, component, component_index, rule, X_WG, t_start, started_at) VALUES (?, ?, "
                "?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    q.bind(1, static_cast<std::int64_t>(s.next_index))
        .bind(2, experiments::to_string(stage))
        .bind(3, planning::to_string(start.sense))
        .bind(4, static_cast<std::int64_t>(ap.mp_index))
        .bind(5, skills::to_string(start.phase))
        .bind(6, start.attempt)
        .bind(7, ap.name)
        .bind(8, skills::to_string(ap.kind))
        .bind(9, ap.component ? std::optional(s.prior.component(*ap.component).name)
                              : std::optional<std::string>())
        .bind(10, ap.component ? std::optional(static_cast<std::int64_t>(*ap.component))
                               : std::optional<std::int64_t>())
        .bind(11, ap.rule)
        .bind(12, pose_to_json(ap.hm.X_WG).dump())
        .bind(13, start.t_start)
        .bind(14, now_utc())
        .run();
    s.current_row = s.db.last_insert_rowid();
  });
}

void Journal::primitive_ended(experiments::TrialStage, const skills::ApRecord& record,
                              const skills::WorldState& world,
                              const experiments::TrialCheckpoint& checkpoint) {
  Impl& s = *impl_;
  s.transaction("a primitive's end", [&] {
    Statement q(s.db,
                "UPDATE primitive SET t_end = ?, ended_at = ?, outcome = ?, signal = ?, cause = ?, "
                "detail = ?, result = ?, world = ?, executor = ?, sim_time = ?, sim_snapshot = ?, "
                "paths = ? WHERE seq = ?");
    q.bind(1, record.t_end)
        .bind(2, now_utc())
        .bind(3, skills::to_string(record.result.outcome))
        .bind(4, skills::to_string(record.result.signal))
        .bind(5, skills::to_string(record.cause))
        .bind(6, record.result.detail)
        .bind(7, result_to_json(record.result).dump())
        .bind(8, world_to_json(world, s.prior).dump())
        .bind(9, executor_to_json(checkpoint.executor).dump())
        .bind(10, checkpoint.sim_time_s)
        .bind_blob(11, checkpoint.sim)
        .bind(12, paths_to_json(checkpoint.paths).dump())
        .bind(13, s.current_row)
        .run();
  });
  ++s.next_index;
}

void Journal::resumed(const skills::WorldState& world) {
  Impl& s = *impl_;
  if (!s.recorded_world.empty() && world_to_json(world, s.prior).dump() != s.recorded_world) {
    throw experiments::ResumeError(fmt::format(
        "journal '{}': the world state re-derived from the recorded primitives is not the one "
        "recorded after the last of them",
        s.path.string()));
  }
  s.transaction("the resumption", [&] {
    Statement q(
        s.db,
        "INSERT INTO resumption (resumed_at, from_ap_index, interrupted, pid) VALUES (?, ?, "
        "?, ?)");
    q.bind(1, now_utc())
        .bind(2, static_cast<std::int64_t>(s.next_index))
        .bind(3, s.interrupted)
        .bind(4, static_cast<std::int64_t>(getpid()))
        .run();
  });
}

void Journal::finished(const experiments::TrialRecord& record) {
  Impl& s = *impl_;
  s.transaction("the run's end", [&] {
    Statement q(s.db, "UPDATE run SET finished_at = ?, success = ?, result = ? WHERE id = 1");
    q.bind(1, now_utc())
        .bind(2, record.success ? 1 : 0)
        .bind(3, experiments::trial_to_json(record).dump())
        .run();
  });
}

}  // namespace maintbot::journal
