// A thin RAII shell over the sqlite3 C API for the journal: one connection, prepared statements,
// and every failure as a SqliteError with SQLite's own message. Nothing outside the journal
// module sees SQLite.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace maintbot::journal::internal {

class SqliteError : public std::runtime_error {
 public:
  SqliteError(int code, const std::string& message) : std::runtime_error(message), code_(code) {}
  [[nodiscard]] int code() const noexcept { return code_; }
  // The file exists but is not an SQLite database (SQLITE_NOTADB).
  [[nodiscard]] bool not_a_database() const noexcept;

 private:
  int code_;
};

class Database {
 public:
  enum class Mode { kCreate, kReadWrite, kReadOnly };
  Database(const std::filesystem::path& path, Mode mode);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  void exec(const char* sql);
  [[nodiscard]] std::int64_t last_insert_rowid() const;
  [[nodiscard]] sqlite3* get() const noexcept { return db_; }

 private:
  sqlite3* db_ = nullptr;
};

class Statement {
 public:
  Statement(Database& db, const char* sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Parameters are 1-based, as in SQL.
  Statement& bind(int i, double v);
  Statement& bind(int i, std::int64_t v);
  Statement& bind(int i, int v) { return bind(i, static_cast<std::int64_t>(v)); }
  Statement& bind(int i, std::string_view text);
  Statement& bind(int i, const char* text) { return bind(i, std::string_view(text)); }
  Statement& bind(int i, const std::string& text) { return bind(i, std::string_view(text)); }
  Statement& bind(int i, const std::optional<std::string>& text);  // NULL when empty
  Statement& bind(int i, const std::optional<std::int64_t>& v);
  Statement& bind_blob(int i, std::string_view bytes);

  // Advances to the next row; false when there is none.
  bool step();
  // Runs a statement that returns no rows, and resets it for the next bindings.
  void run();

  // Columns are 0-based, as in sqlite3_column_*.
  [[nodiscard]] bool is_null(int i) const;
  [[nodiscard]] double real(int i) const;
  [[nodiscard]] std::int64_t integer(int i) const;
  [[nodiscard]] std::string text(int i) const;  // also a blob's bytes

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace maintbot::journal::internal
