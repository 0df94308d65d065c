#pragma once
// Crash-safe run logs (docs/closed_loop.md): append-only row files whose every row is on disk
// when AppendRow returns (one write(2) of the whole line, then fsync), and whole files replaced
// atomically (write a temporary in the same directory, fsync, rename, fsync the directory), so
// that a run killed at any moment leaves complete rows and a parseable manifest.
// Also the JSON form of the simulation's parameter and result types.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "articover/core/world.h"
#include "articover/sim/physics.h"

namespace articover::experiments {

/// An append-only text file of lines. Not thread-safe.
class DurableAppender {
 public:
  DurableAppender() = default;
  /// Creates (truncates) `path`. Throws InputError(path, "", why) when it cannot be opened.
  explicit DurableAppender(const std::filesystem::path& path);
  /// Opens an existing `path` for appending after its last byte (resume). Throws InputError
  /// when it does not exist or cannot be opened.
  static DurableAppender OpenExisting(const std::filesystem::path& path);
  ~DurableAppender();
  DurableAppender(DurableAppender&& other) noexcept;
  DurableAppender& operator=(DurableAppender&& other) noexcept;
  DurableAppender(const DurableAppender&) = delete;
  DurableAppender& operator=(const DurableAppender&) = delete;

  bool is_open() const { return fd_ >= 0; }
  /// Appends `line` plus '\n' with one write(2) (retried on partial writes) and fsyncs. Throws
  /// InputError(path, "", why) on an I/O error.
  void AppendLine(const std::string& line);
  const std::filesystem::path& path() const { return path_; }

 private:
  int fd_ = -1;
  std::filesystem::path path_;
};

/// The complete lines of a log file (each ended by '\n', the '\n' not included): a line that a
/// killed writer left without its '\n' is not returned. A missing file gives no lines.
std::vector<std::string> ReadCompleteLines(const std::filesystem::path& path);

/// Cuts `path` after its first `lines` complete lines (truncate(2) + fsync): what a resumed run
/// drops of a half-written or uncommitted tail. Throws InputError when the file has fewer.
void TruncateToLines(const std::filesystem::path& path, size_t lines);

/// Replaces `path` with `content` atomically (tmp + fsync + rename + directory fsync).
/// Throws InputError(path, "", why) on an I/O error.
void WriteFileAtomic(const std::filesystem::path& path, const std::string& content);

/// One CSV field: quoted (with doubled quotes) when it holds a comma, quote or line break;
/// line breaks are replaced by spaces so that a row is always one line.
std::string CsvField(const std::string& text);
/// A CSV row from fields (already formatted; CsvField is applied to each).
std::string CsvRow(const std::vector<std::string>& fields);
/// Fixed-precision number ("%.*f"); non-finite values give "nan", "inf", "-inf".
std::string Num(double value, int decimals = 6);

/// JSON forms of the simulation's types (field names = the C++ member names). The planner's
/// types have theirs in articover/planner/plan_json.h.
nlohmann::json ToJson(const Pose2& pose);
nlohmann::json ToJson(const SimulationParams& params);
nlohmann::json ToJson(const ManipulationParams& params);
nlohmann::json ToJson(const ExecutionResult& result);
/// The world's effective task parameters: name, source, costs, grid, robot, objects, ROIs,
/// reachable surfaces, panorama anchors (not the geometry).
nlohmann::json WorldSummaryJson(const World& world);

/// Current UTC time as ISO 8601 with milliseconds ("2026-12-13T06:51:00.123Z").
std::string UtcNowIso8601();

}  // namespace articover::experiments
