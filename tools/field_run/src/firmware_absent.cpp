// Built when firmware/include/firmware/app.hpp is not in the tree: no firmware controller.
#include "field_run/controller.hpp"

namespace tt::field_run {

std::unique_ptr<ControllerUnderTest> make_firmware(std::string& why, ClockMode /*clock*/) {
  why = "this build does not contain the firmware App (firmware/include/firmware/app.hpp is missing)";
  return nullptr;
}

}  // namespace tt::field_run

#include <stdexcept>

#include "field_run/audit.hpp"

namespace tt::field_run {

LogAudit audit_log(const std::vector<std::uint8_t>& /*bytes*/, double /*clock_hz*/) {
  throw std::runtime_error("flight-log audit needs the firmware's recorder layout, and this build has no firmware");
}

}  // namespace tt::field_run
