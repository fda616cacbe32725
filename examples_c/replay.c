/* Replays a scene written by `liranet simulate --out DIR` through the C ABI: the map, then every
 * pose, lidar sweep and radar frame in stream order; inputs at 10 Hz once 0.5 s of history exist.
 * Format: docs/SIMULATOR.md (little-endian; this reader assumes a little-endian host).
 *
 *   replay DIR [config-json] */
#include <liranet.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static unsigned char *slurp(const char *dir, const char *name, size_t *len) {
  char path[4096];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *f = fopen(path, "rb");
  if (!f) {
    fprintf(stderr, "cannot open %s\n", path);
    return NULL;
  }
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  unsigned char *buf = (unsigned char *)malloc((size_t)n);
  if (fread(buf, 1, (size_t)n, f) != (size_t)n) {
    fclose(f);
    free(buf);
    return NULL;
  }
  fclose(f);
  *len = (size_t)n;
  return buf;
}

#define CHECK(call)                                                                  \
  do {                                                                               \
    liranet_status s_ = (call);                                                      \
    if (s_ != LIRANET_STATUS_OK) {                                                   \
      fprintf(stderr, "%s: %s: %s\n", #call, liranet_status_str(s_), liranet_last_error()); \
      return 1;                                                                      \
    }                                                                                \
  } while (0)

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s SCENE_DIR [config-json]\n", argv[0]);
    return 2;
  }
  size_t map_len = 0, stream_len = 0;
  unsigned char *map = slurp(argv[1], "map.bin", &map_len);
  unsigned char *stream = slurp(argv[1], "stream.bin", &stream_len);
  if (!map || !stream || map_len < 156 || memcmp(map, "LRNMAP01", 8) != 0 || stream_len < 8 ||
      memcmp(stream, "LRNSTRM1", 8) != 0) {
    fprintf(stderr, "not a liranet scene directory (format 1): %s\n", argv[1]);
    return 1;
  }
  liranet_context *ctx = NULL;
  CHECK(liranet_context_create(argc > 2 ? argv[2] : NULL, NULL, &ctx));

  liranet_map_raster raster;
  memset(&raster, 0, sizeof raster);
  memcpy(&raster.width, map + 8, 4);
  memcpy(&raster.height, map + 12, 4);
  memcpy(&raster.channels, map + 16, 4);
  memcpy(&raster.meters_per_pixel, map + 20, 8);
  memcpy(raster.pose, map + 28, 128);
  raster.dtype = LIRANET_MAP_U8;
  raster.layout = LIRANET_MAP_HWC;
  raster.data = map + 156;
  raster.data_bytes = map_len - 156;
  CHECK(liranet_set_map(ctx, &raster));

  size_t off = 8, poses = 0, sweeps = 0, radars = 0, runs = 0;
  int64_t first_lidar = -1;
  double feat_ms = 0.0;
  uint64_t radar_pts = 0, assoc = 0;
  while (off + 152 <= stream_len) {
    unsigned char kind = stream[off];
    uint32_t sensor, n, k;
    int64_t t;
    double m[16];
    memcpy(&sensor, stream + off + 4, 4);
    memcpy(&t, stream + off + 8, 8);
    memcpy(m, stream + off + 16, 128);
    memcpy(&n, stream + off + 144, 4);
    memcpy(&k, stream + off + 148, 4);
    off += 152;
    const float *pts = (const float *)(stream + off);
    off += (size_t)n * k * 4;
    if (off > stream_len) {
      fprintf(stderr, "truncated stream\n");
      return 1;
    }
    if (kind == 1) {
      CHECK(liranet_push_pose(ctx, t, m));
      ++poses;
    } else if (kind == 2) {
      liranet_lidar_sweep s;
      memset(&s, 0, sizeof s);
      s.timestamp_us = t;
      memcpy(s.extrinsic, m, sizeof m);
      s.points = pts;
      s.num_points = n;
      s.layout = liranet_lidar_layout_packed_xyzi();
      CHECK(liranet_push_lidar(ctx, &s));
      ++sweeps;
      if (first_lidar < 0) first_lidar = t;
      if (t - first_lidar >= 500000 && sweeps % 2 == 0) {
        liranet_inputs *in = NULL;
        CHECK(liranet_compute_inputs(ctx, t, &in));
        liranet_inputs_info info;
        CHECK(liranet_inputs_get_info(in, &info));
        feat_ms += info.buffering_ms + info.motion_ms + info.features_ms;
        for (uint32_t q = 0; q < info.radar_sweeps; ++q) radar_pts += info.radar_points_per_sweep[q];
        assoc += info.radar_cells_associated;
        if (info.lidar_sweeps_present != info.lidar_sweeps || !info.map_present) {
          fprintf(stderr, "t=%lld: %u/%u lidar sweeps, map %u\n", (long long)t, info.lidar_sweeps_present,
                  info.lidar_sweeps, info.map_present);
          return 1;
        }
        liranet_inputs_destroy(in);
        ++runs;
      }
    } else if (kind == 3) {
      liranet_radar_frame f;
      memset(&f, 0, sizeof f);
      f.timestamp_us = t;
      f.sensor_id = sensor;
      memcpy(f.extrinsic, m, sizeof m);
      f.points = pts;
      f.num_points = n;
      f.layout = liranet_radar_layout_packed();
      CHECK(liranet_push_radar(ctx, &f));
      ++radars;
    } else {
      fprintf(stderr, "unknown record kind %u\n", kind);
      return 1;
    }
  }
  printf("replayed %zu poses, %zu lidar sweeps, %zu radar frames; %zu input sets at 10 Hz, "
         "%.1f radar points and %.0f associated cells per set, %.2f ms per set\n",
         poses, sweeps, radars, runs, runs ? (double)radar_pts / runs : 0.0, runs ? (double)assoc / runs : 0.0,
         runs ? feat_ms / runs : 0.0);
  liranet_context_destroy(ctx);
  free(map);
  free(stream);
  return runs > 0 ? 0 : 1;
}
