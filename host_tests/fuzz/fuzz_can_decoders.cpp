// libFuzzer harness: CAN frame decoders. Input: 4 bytes identifier, 1 byte DLC, up to 8 data
// bytes. Properties checked (abort = finding): J1939 unpack/pack round trip, the machine-info
// decoder's fields stay in range, a decoded curvature re-encodes to the same raw value.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "drivers/can/isobus_guidance.hpp"
#include "drivers/can/j1939.hpp"

namespace j1939 = tt::drivers::j1939;
namespace iso = tt::drivers::isobus;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 5U) {
    return 0;
  }
  tt::drivers::hal::CanFrame f{};
  std::uint32_t id = 0U;
  std::memcpy(&id, data, 4U);
  f.id = id & j1939::kIdMask;
  f.extended = true;
  f.dlc = data[4];  // deliberately unchecked: the decoders must check it
  const std::size_t n = size - 5U < 8U ? size - 5U : 8U;
  std::memcpy(f.data.data(), data + 5, n);

  const j1939::Id u = j1939::unpack(f.id);
  if (j1939::pack(u) != f.id) {
    std::abort();
  }
  const iso::MachineInfo mi = iso::decode_machine_info(f);
  if (mi.limit_status > 7U || mi.exit_reason > 63U) {
    std::abort();
  }
  std::uint16_t raw = 0U;
  std::memcpy(&raw, f.data.data(), 2U);
  iso::Curvature c{};
  if (iso::decode_curvature(raw, c)) {
    if (iso::encode_curvature(c) != raw) {
      std::abort();
    }
  }
  return 0;
}
