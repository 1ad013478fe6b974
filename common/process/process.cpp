#include "process.hpp"

#include <malloc.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <vector>

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include "recorder.hpp"
#include "version.hpp"
#include "world.hpp"

namespace swarm {

void tune_allocator() {
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
}

std::shared_ptr<spdlog::logger> make_logger(const std::string& name, const std::filesystem::path& file, bool append,
                                            bool quiet) {
  std::vector<spdlog::sink_ptr> sinks{std::make_shared<spdlog::sinks::stderr_color_sink_mt>()};
  if (quiet) sinks.front()->set_level(spdlog::level::err);
  if (!file.empty()) {
    if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
    sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(file.string(), !append));
  }
  auto log = std::make_shared<spdlog::logger>(name, sinks.begin(), sinks.end());
  log->set_pattern("[%H:%M:%S.%e] [%n] [%l] %v");
  log->flush_on(spdlog::level::info);
  return log;
}

ProgressLine::ProgressLine(bool quiet, std::size_t targets)
    : quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0), targets_(targets) {}

void ProgressLine::update(const MetricsRow& m) {
  if (quiet_ || (!tty_ && m.step % 200 != 0)) return;
  std::fprintf(stderr, "%sstep %6u  t=%7.1fs  uncertainty=%.4f  coverage=%5.1f%%  targets=%d/%zu  lambda2=%.3g%s",
               tty_ ? "\r" : "", m.step, m.t, m.avg_uncertainty, 100 * m.coverage, m.targets_confirmed, targets_,
               m.lambda2, tty_ ? "   " : "\n");
  printed_ = true;
}

void ProgressLine::finish() {
  if (printed_ && tty_) std::fputc('\n', stderr);
  printed_ = false;
}

namespace {
const std::chrono::steady_clock::time_point kEpoch = std::chrono::steady_clock::now();
}

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now() - kEpoch).count(); }

std::chrono::steady_clock::time_point at_s(double s) {
  return kEpoch + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
}

void print_summary(const RunSummary& s, double wall_s, const std::string& dir) {
  std::cout << summary_table(s) << "  wall time         " << wall_s << " s\n  run folder        " << dir << "\n";
}

void log_notices(spdlog::logger& log, const std::vector<Notice>& notices) {
  for (const auto& n : notices)
    log.log(n.level == Notice::Level::Info ? spdlog::level::info
            : n.level == Notice::Level::Warn ? spdlog::level::warn
                                              : spdlog::level::err,
            n.text);
}

Provenance make_provenance(const MissionConfig& cfg) {
  const auto& b = build_info();
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  return {b.version, b.git_revision, b.git_dirty, b.build_type, b.fastdds_version, text_hash(to_yaml(cfg)), host};
}

std::string make_world_id() {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::system_clock::now().time_since_epoch());
  std::string id = std::string(host) + "-" + std::to_string(getpid()) + "-" + std::to_string(ms.count());
  for (char& c : id)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '.' && c != '_') c = '_';
  return id.substr(0, 64);
}

std::uint64_t peak_rss_kb() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::strtoull(line.c_str() + 6, nullptr, 10);
  return 0;
}

}  // namespace swarm
