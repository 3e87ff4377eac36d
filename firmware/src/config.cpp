#include "firmware/config.hpp"

namespace tt::fw {

AppConfig default_config() noexcept {
  AppConfig c{};
  c.path = make_figure8(25.0F, 10.0F);
  return c;
}

}  // namespace tt::fw
