/* The header compiles alone as C99 with -Wall -Wextra -Werror -pedantic. */
#include <liranet.h>

int main(void) {
  liranet_status s = LIRANET_STATUS_OK;
  liranet_lidar_layout l = liranet_lidar_layout_pcl_xyzi();
  return (int)s + (l.stride == 32 ? 0 : 1);
}
