// The header compiles alone as C++17 with -Wall -Wextra -Werror -pedantic.
#include <liranet.h>

int main() {
  liranet_status s = LIRANET_STATUS_OK;
  liranet_radar_layout r = liranet_radar_layout_packed();
  return static_cast<int>(s) + (r.stride == 20 ? 0 : 1);
}
