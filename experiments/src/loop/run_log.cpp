#include "articover/experiments/run_log.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iterator>

#include "articover/core/error.h"
#include "articover/core/field_visitors.h"
#include "articover/planner/plan_json.h"

namespace articover::experiments {
namespace {

std::string Errno() { return std::strerror(errno); }

void WriteAll(int fd, const char* data, size_t size, const std::filesystem::path& path) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path.string(), "", "write failed: " + Errno());
    }
    data += n;
    size -= size_t(n);
  }
}

void FsyncDirectory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // best effort: the rename itself is atomic
  ::fsync(fd);
  ::close(fd);
}

nlohmann::json StateJson(const WorldState& s) {
  return {{"articulation", s.articulation},
          {"base", ToJson(s.base)},
          {"camera_pan_rad", s.camera_pan_rad},
          {"camera_tilt_rad", s.camera_tilt_rad},
          {"camera_height_m", s.camera_height_m}};
}

}  // namespace

DurableAppender::DurableAppender(const std::filesystem::path& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(path.string(), "", "cannot open for writing: " + Errno());
}

DurableAppender DurableAppender::OpenExisting(const std::filesystem::path& path) {
  DurableAppender a;
  a.path_ = path;
  a.fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (a.fd_ < 0) throw InputError(path.string(), "", "cannot open for appending: " + Errno());
  return a;
}

DurableAppender::~DurableAppender() {
  if (fd_ >= 0) ::close(fd_);
}

DurableAppender::DurableAppender(DurableAppender&& other) noexcept
    : fd_(other.fd_), path_(std::move(other.path_)) {
  other.fd_ = -1;
}

DurableAppender& DurableAppender::operator=(DurableAppender&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    path_ = std::move(other.path_);
    other.fd_ = -1;
  }
  return *this;
}

void DurableAppender::AppendLine(const std::string& line) {
  ARTICOVER_CHECK(fd_ >= 0);
  std::string buffer = line;
  buffer.push_back('\n');
  WriteAll(fd_, buffer.data(), buffer.size(), path_);
  if (::fsync(fd_) != 0) throw InputError(path_.string(), "", "fsync failed: " + Errno());
}

std::vector<std::string> ReadCompleteLines(const std::filesystem::path& path) {
  std::vector<std::string> lines;
  std::ifstream in(path, std::ios::binary);
  if (!in) return lines;
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  size_t begin = 0;
  for (size_t nl = text.find('\n'); nl != std::string::npos; nl = text.find('\n', begin)) {
    lines.push_back(text.substr(begin, nl - begin));
    begin = nl + 1;
  }
  return lines;
}

void TruncateToLines(const std::filesystem::path& path, size_t lines) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open for reading: " + Errno());
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  size_t end = 0;
  for (size_t n = 0; n < lines; ++n) {
    const size_t nl = text.find('\n', end);
    if (nl == std::string::npos) {
      throw InputError(
          path.string(), "line " + std::to_string(n + 1),
          "expected " + std::to_string(lines) + " complete lines, found " + std::to_string(n));
    }
    end = nl + 1;
  }
  if (end == text.size()) return;
  if (::truncate(path.c_str(), off_t(end)) != 0) {
    throw InputError(path.string(), "", "truncate failed: " + Errno());
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

void WriteFileAtomic(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(tmp.string(), "", "cannot open for writing: " + Errno());
  try {
    WriteAll(fd, content.data(), content.size(), tmp);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::fsync(fd) != 0) {
    ::close(fd);
    throw InputError(tmp.string(), "", "fsync failed: " + Errno());
  }
  ::close(fd);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    throw InputError(path.string(), "", "rename failed: " + Errno());
  }
  FsyncDirectory(path.parent_path());
}

std::string CsvField(const std::string& text) {
  std::string t = text;
  for (char& c : t) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  if (t.find_first_of(",\"") == std::string::npos) return t;
  std::string q = "\"";
  for (char c : t) {
    if (c == '"') q.push_back('"');
    q.push_back(c);
  }
  q.push_back('"');
  return q;
}

std::string CsvRow(const std::vector<std::string>& fields) {
  std::string row;
  for (size_t i = 0; i < fields.size(); ++i) {
    if (i) row.push_back(',');
    row += CsvField(fields[i]);
  }
  return row;
}

std::string Num(double value, int decimals) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, value);
  // "-0.000000" and "0.000000" must not differ between runs that differ by a rounding sign.
  if (buf[0] == '-') {
    bool zero = true;
    for (const char* p = buf + 1; *p; ++p) {
      if (*p != '0' && *p != '.') zero = false;
    }
    if (zero) return std::string(buf + 1);
  }
  return buf;
}

nlohmann::json ToJson(const Pose2& p) { return {{"x", p.x}, {"y", p.y}, {"yaw", p.yaw}}; }

nlohmann::json ToJson(const SimulationParams& p) {
  return {{"time_step_s", p.time_step_s},
          {"substeps", p.substeps},
          {"gravity_mps2", p.gravity_mps2},
          {"base_linear_speed_mps", p.base_linear_speed_mps},
          {"base_angular_speed_radps", p.base_angular_speed_radps},
          {"base_linear_accel_mps2", p.base_linear_accel_mps2},
          {"base_angular_accel_radps2", p.base_angular_accel_radps2},
          {"base_heading_tolerance_rad", p.base_heading_tolerance_rad},
          {"contact_skin_m", p.contact_skin_m},
          {"base_max_time_s", p.base_max_time_s},
          {"camera_pan_speed_radps", p.camera_pan_speed_radps},
          {"camera_tilt_speed_radps", p.camera_tilt_speed_radps},
          {"joint_gain_per_s", p.joint_gain_per_s},
          {"default_revolute_speed_radps", p.default_revolute_speed_radps},
          {"default_prismatic_speed_mps", p.default_prismatic_speed_mps},
          {"default_revolute_effort_Nm", p.default_revolute_effort_Nm},
          {"default_prismatic_effort_N", p.default_prismatic_effort_N},
          {"joint_damping", p.joint_damping},
          {"joint_friction", p.joint_friction},
          {"hold_part_weight", p.hold_part_weight},
          {"revolute_tolerance_rad", p.revolute_tolerance_rad},
          {"prismatic_tolerance_m", p.prismatic_tolerance_m},
          {"stall_speed_fraction", p.stall_speed_fraction},
          {"stall_time_s", p.stall_time_s},
          {"articulation_max_time_s", p.articulation_max_time_s},
          {"keyframe_speed_per_s", p.keyframe_speed_per_s},
          {"penetration_tolerance_m", p.penetration_tolerance_m},
          {"density_kg_m3", p.density_kg_m3},
          {"min_link_mass_kg", p.min_link_mass_kg},
          {"collision_margin_m", p.collision_margin_m},
          {"touching_ignore_distance_m", p.touching_ignore_distance_m},
          {"friction_coefficient", p.friction_coefficient},
          {"noise_seed", p.noise_seed},
          {"base_noise_translation_fraction", p.base_noise_translation_fraction},
          {"base_noise_rotation_fraction", p.base_noise_rotation_fraction},
          {"base_noise_yaw_rad_per_sqrt_m", p.base_noise_yaw_rad_per_sqrt_m},
          {"articulation_noise_p", p.articulation_noise_p}};
}

nlohmann::json ToJson(const ManipulationParams& p) {
  return {{"reach_m", p.reach_m}, {"clearance_m", p.clearance_m}};
}

nlohmann::json ToJson(const ExecutionResult& r) {
  nlohmann::json wp = nlohmann::json::array();
  for (const auto& p : r.waypoint_poses) wp.push_back(ToJson(p));
  return {{"achieved", StateJson(r.achieved)},
          {"sim_time_s", r.sim_time_s},
          {"steps", r.steps},
          {"reached", r.reached},
          {"blocked", r.blocked},
          {"timed_out", r.timed_out},
          {"blocked_by", r.blocked_by},
          {"driven_length_m", r.driven_length_m},
          {"waypoint_poses", wp},
          {"achieved_q", r.achieved_q},
          {"events", r.events}};
}

namespace {

// How the automatic ROIs and articulations were found (docs/world-format.md).
nlohmann::json AutoSummaryJson(const World& w) {
  nlohmann::json dropped = nlohmann::json::array();
  for (const DroppedJoint& d : w.auto_outcome.dropped_joints) {
    dropped.push_back({{"joint", d.joint}, {"reason", d.reason}});
  }
  const AutoRequest::Rois k = w.auto_request.rois;
  return {{"rois", k == AutoRequest::Rois::kOff        ? "off"
                   : k == AutoRequest::Rois::kRevealed ? "revealed"
                                                       : "visible"},
          {"faces", w.auto_request.all_faces ? "all" : "up"},
          {"articulations", w.auto_request.articulations ? "auto" : "listed"},
          {"backend", w.auto_outcome.backend},
          {"dropped_joints", dropped}};
}

}  // namespace

nlohmann::json WorldSummaryJson(const World& w) {
  nlohmann::json j;
  j["name"] = w.name;
  j["source"] = w.source.string();
  j["floor_z"] = w.floor_z;
  j["costs"] = planner::ToJson(w.costs);
  j["grid"] = FieldsJson(w.grid);
  const Robot& r = w.robot;
  j["robot"] = {{"footprint_radius_m", r.footprint_radius_m},
                {"camera",
                 {{"fov_h_rad", r.camera.fov_h_rad},
                  {"fov_v_rad", r.camera.fov_v_rad()},
                  {"width", r.camera.width},
                  {"height", r.camera.height},
                  {"near_m", r.camera.near_m},
                  {"far_m", r.camera.far_m}}},
                {"pan_min_rad", r.pan_min_rad},
                {"pan_max_rad", r.pan_max_rad},
                {"tilt_min_rad", r.tilt_min_rad},
                {"tilt_max_rad", r.tilt_max_rad},
                {"height_band_min_m", r.height_band_min_m},
                {"height_band_max_m", r.height_band_max_m},
                {"initial_pose", ToJson(r.initial_pose)}};
  nlohmann::json objects = nlohmann::json::array();
  for (const auto& o : w.objects) {
    objects.push_back({{"name", o.name},
                       {"kind", o.kind},
                       {"joint", o.joint >= 0 && size_t(o.joint) < w.joints.size()
                                     ? w.joints[size_t(o.joint)].name
                                     : std::string()},
                       {"q_closed", o.q_closed},
                       {"q_open", o.q_open},
                       {"p0", o.p0},
                       {"cost", {{"fixed", o.cost.fixed}, {"per_unit", o.cost.per_unit}}}});
  }
  j["objects"] = objects;
  nlohmann::json rois = nlohmann::json::array();
  for (const auto& roi : w.rois) {
    rois.push_back({{"name", roi.name},
                    {"texel_count", roi.texel_count},
                    {"texture_width", roi.texture_width},
                    {"texture_height", roi.texture_height},
                    {"area_m2", roi.area_m2},
                    {"texels_per_m", roi.texels_per_m}});
  }
  j["rois"] = rois;
  j["total_roi_texels"] = w.TotalRoiTexels();
  if (w.auto_request.rois != AutoRequest::Rois::kOff || w.auto_request.articulations) {
    j["auto"] = AutoSummaryJson(w);  // only worlds that ask for automatic parts have the key
  }
  nlohmann::json reach = nlohmann::json::array();
  for (const auto& s : w.reachable) {
    nlohmann::json e = {{"name", s.name},
                        {"kind", s.kind == ReachableSurface::Kind::kPlane ? "plane" : "sphere"}};
    if (s.kind == ReachableSurface::Kind::kPlane) {
      e["min_m"] = {s.region.min().x(), s.region.min().y()};
      e["max_m"] = {s.region.max().x(), s.region.max().y()};
      e["z_min"] = s.z_min;
      e["z_max"] = s.z_max;
    } else {
      e["center"] = {s.center.x(), s.center.y(), s.center.z()};
      e["radius"] = s.radius;
    }
    reach.push_back(e);
  }
  j["reachable"] = reach;
  nlohmann::json anchors = nlohmann::json::array();
  for (const auto& a : w.panorama_anchors) anchors.push_back(a.name);
  j["panorama_anchors"] = anchors;
  j["load_warnings"] = w.load_report.warnings;
  return j;
}

std::string UtcNowIso8601() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, int(ms));
  return buf;
}

}  // namespace articover::experiments
