// Timing audit of a flight-recorder log (the firmware's FlightRecorder::export_to() binary), so
// that a log from a real vehicle is audited by the same tables as a simulated run. Host-only.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "field_run/controller.hpp"

namespace tt::field_run {

struct LogAudit {
  std::uint32_t records = 0U;
  std::uint32_t dropped = 0U;                 ///< records overwritten in the ring before export
  std::vector<TimingRow> timing;              ///< CeNMPC / NMHE phases, per-cycle totals, 5 Hz task
  std::map<std::string, double> counters;     ///< fallbacks, iterations, cycle jitter, delay, slips
};

/// Decode and audit a log. `clock_hz` converts the log's cycle-counter ticks (1e9 for the Linux
/// board, 25e6 for the mps2 SysTick). Throws std::runtime_error naming what is wrong with the log
/// (bad magic, version or record size mismatch, truncation), or if this build has no firmware.
[[nodiscard]] LogAudit audit_log(const std::vector<std::uint8_t>& bytes, double clock_hz);

/// Read a whole file (throws std::runtime_error).
[[nodiscard]] std::vector<std::uint8_t> read_binary(const std::string& path);

/// The audit as a Markdown table in the form of the paper's Table I.
[[nodiscard]] std::string audit_markdown(const LogAudit& a, const std::string& title);

}  // namespace tt::field_run
