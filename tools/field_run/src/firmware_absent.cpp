// Built when firmware/include/firmware/app.hpp is not in the tree: no firmware controller.
#include "field_run/controller.hpp"

namespace tt::field_run {

std::unique_ptr<ControllerUnderTest> make_firmware(std::string& why) {
  why = "this build does not contain the firmware App (firmware/include/firmware/app.hpp is missing)";
  return nullptr;
}

}  // namespace tt::field_run
