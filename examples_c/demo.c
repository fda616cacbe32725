/* liranet C demo, two modes:
 *
 *   demo_c [config-json]                 a synthetic drive generated here: an ego at 10 m/s on a
 *                                        curving road, a 20 Hz lidar seeing three vehicles and the
 *                                        ground, five radars at ~13 Hz (not synchronised), 100 Hz
 *                                        poses, an HD-map raster; input tensors summarised at 10 Hz.
 *   demo_c --scene DIR [config] [weights] replays a scene written by `liranet simulate --out DIR`
 *                                        (docs/SIMULATOR.md; little-endian host assumed): the map,
 *                                        then every pose, lidar sweep and radar frame in stream
 *                                        order; inputs at 10 Hz once 0.5 s of history exist; with
 *                                        weights, liranet_run at 10 Hz: vehicles and trajectories.
 *
 * Build (no CMake needed):  gcc -std=c99 -Iinclude examples_c/demo.c -Ltarget/release -lliranet -lm
 * or with CMake:            find_package(liranet CONFIG REQUIRED) + liranet::liranet */
#include <liranet.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FAIL(what)                                                              \
  do {                                                                          \
    fprintf(stderr, "%s failed: %s\n", what, liranet_last_error());             \
    return 1;                                                                   \
  } while (0)

static void pose_xy_yaw(double x, double y, double z, double yaw, double m[16]) {
  memset(m, 0, 16 * sizeof(double));
  m[0] = cos(yaw);
  m[1] = sin(yaw);
  m[4] = -sin(yaw);
  m[5] = cos(yaw);
  m[10] = 1.0;
  m[12] = x;
  m[13] = y;
  m[14] = z;
  m[15] = 1.0;
}

/* Ego: 10 m/s, yaw rate 0.1 rad/s. */
static void ego_at(double t, double *x, double *y, double *yaw) {
  const double v = 10.0, w = 0.1, r = v / w;
  *yaw = w * t;
  *x = r * sin(*yaw);
  *y = r * (1.0 - cos(*yaw));
}

/* Three vehicles in the world: centre, yaw, speed (along their heading). */
typedef struct { double x0, y0, yaw, speed, len, wid; } vehicle;
static const vehicle CARS[3] = {
    {25.0, 3.5, 0.0, 12.0, 4.6, 1.9},  /* ahead, faster than us */
    {-15.0, -3.5, 0.0, 0.0, 4.4, 1.8}, /* parked behind-right */
    {40.0, -8.0, 1.2, 6.0, 12.0, 2.5}, /* a bus crossing */
};

static void car_at(const vehicle *c, double t, double *x, double *y) {
  *x = c->x0 + c->speed * t * cos(c->yaw);
  *y = c->y0 + c->speed * t * sin(c->yaw);
}

/* World point -> sensor frame given the ego pose and a planar mount (mx, my, mz, myaw). */
static void world_to_sensor(double t, double wx, double wy, double wz, double mx, double my, double mz,
                            double myaw, float out[3]) {
  double ex, ey, eyaw;
  ego_at(t, &ex, &ey, &eyaw);
  double dx = wx - ex, dy = wy - ey;
  double vx = cos(eyaw) * dx + sin(eyaw) * dy - mx; /* vehicle frame, minus mount */
  double vy = -sin(eyaw) * dx + cos(eyaw) * dy - my;
  out[0] = (float)(cos(myaw) * vx + sin(myaw) * vy);
  out[1] = (float)(-sin(myaw) * vx + cos(myaw) * vy);
  out[2] = (float)(wz - mz);
}

static unsigned rng_state = 12345u;
static double frand(void) { /* uniform [0, 1) */
  rng_state = rng_state * 1103515245u + 12345u;
  return (double)((rng_state >> 8) & 0xFFFFFF) / 16777216.0;
}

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

static int replay_scene(const char *dir, const char *config, const char *weights) {
  size_t map_len = 0, stream_len = 0;
  unsigned char *map = slurp(dir, "map.bin", &map_len);
  unsigned char *stream = slurp(dir, "stream.bin", &stream_len);
  if (!map || !stream || map_len < 156 || memcmp(map, "LRNMAP01", 8) != 0 || stream_len < 8 ||
      memcmp(stream, "LRNSTRM1", 8) != 0) {
    fprintf(stderr, "not a liranet scene directory (format 1): %s\n", dir);
    return 1;
  }
  liranet_context *ctx = NULL;
  CHECK(liranet_context_create(config, weights, &ctx));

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
  double feat_ms = 0.0, run_ms = 0.0;
  size_t vehicles = 0;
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
        if (weights) {
          liranet_result *res = NULL;
          CHECK(liranet_run(ctx, t, &res));
          size_t n_obj = liranet_result_num_objects(res);
          vehicles += n_obj;
          liranet_timings tm;
          CHECK(liranet_result_get_timings(res, &tm, NULL));
          run_ms += tm.buffering_ms + tm.features_ms + tm.network_ms + tm.decode_ms;
          if (off + 152 > stream_len || runs % 50 == 0) {
            printf("t=%.2fs: %zu vehicles (network %.1f ms, decode %.2f ms)\n", t * 1e-6, n_obj, tm.network_ms, tm.decode_ms);
            for (size_t q = 0; q < n_obj && q < 5; ++q) {
              liranet_object o;
              CHECK(liranet_result_get_object(res, q, &o));
              liranet_waypoint wp[32];
              double prob = 0.0;
              size_t nw = 0;
              CHECK(liranet_result_get_mode(res, q, 0, &prob, wp, 32, &nw));
              printf("  vehicle %zu at (%6.1f, %6.1f) yaw %5.2f %.1fx%.1f m score %.2f; mode 0 (p %.2f):", q, o.x, o.y, o.yaw,
                     o.length, o.width, o.score, prob);
              for (size_t k = 0; k < nw; ++k) printf(" %.1fs(%.1f,%.1f±%.1f)", wp[k].t, wp[k].x, wp[k].y, wp[k].sigma_x);
              printf("\n");
            }
          }
          liranet_result_destroy(res);
        }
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
  if (weights && runs) printf("%.1f vehicles per run, %.1f ms per run (all stages)\n", (double)vehicles / runs, run_ms / runs);
  liranet_context_destroy(ctx);
  free(map);
  free(stream);
  return runs > 0 ? 0 : 1;
}

int main(int argc, char **argv) {
  if (argc > 1 && strcmp(argv[1], "--scene") == 0) {
    if (argc < 3) {
      fprintf(stderr, "usage: %s --scene DIR [config-json|\"\"] [weights.safetensors]\n", argv[0]);
      return 2;
    }
    return replay_scene(argv[2], argc > 3 && argv[3][0] ? argv[3] : NULL, argc > 4 ? argv[4] : NULL);
  }
  const char *config = argc > 1 ? argv[1] : "{\"preset\":\"compact\"}";
  printf("liranet %s (header %s)\n", liranet_version(), LIRANET_VERSION_STRING);
  liranet_context *ctx = NULL;
  if (liranet_context_create(config, NULL, &ctx) != LIRANET_STATUS_OK) FAIL("liranet_context_create");

  /* HD map: a 200 m x 200 m raster at 0.5 m/px, 3 channels (drivable, centreline, boundary),
   * for a straight east-west road 14 m wide through y = 0. */
  const unsigned W = 400, H = 400, C = 3;
  unsigned char *raster = (unsigned char *)calloc((size_t)W * H * C, 1);
  for (unsigned i = 0; i < H; ++i) {
    double y = -100.0 + i * 0.5;
    for (unsigned j = 0; j < W; ++j) {
      unsigned char *p = raster + ((size_t)i * W + j) * C;
      p[0] = fabs(y) < 7.0 ? 255 : 0;
      p[1] = fabs(fabs(y) - 3.5) < 0.3 ? 255 : 0;
      p[2] = fabs(fabs(y) - 7.0) < 0.3 ? 255 : 0;
    }
  }
  liranet_map_raster map;
  memset(&map, 0, sizeof map);
  map.width = W;
  map.height = H;
  map.channels = C;
  map.dtype = LIRANET_MAP_U8;
  map.layout = LIRANET_MAP_HWC;
  map.meters_per_pixel = 0.5;
  pose_xy_yaw(-60.0, -100.0, 0.0, 0.0, map.pose);
  map.data = raster;
  map.data_bytes = (size_t)W * H * C;
  if (liranet_set_map(ctx, &map) != LIRANET_STATUS_OK) FAIL("liranet_set_map");

  /* Five radars: front, front-left, front-right, rear-left, rear-right (x, y, yaw). */
  const double RADARS[5][3] = {{3.6, 0.0, 0.0}, {3.4, 0.8, 0.8}, {3.4, -0.8, -0.8}, {-0.9, 0.8, 2.3}, {-0.9, -0.8, -2.3}};
  const int64_t RADAR_PERIOD = 76923, RADAR_PHASE[5] = {0, 11000, 23000, 37000, 52000};
  const int64_t LIDAR_PERIOD = 50000, LIDAR_PHASE = 3000;
  const size_t LIDAR_MAX = 40000;
  float *lidar = (float *)malloc(LIDAR_MAX * 4 * sizeof(float));
  float radar[64 * 5];

  const int64_t END = 3000000;
  int64_t next_radar[5];
  for (int k = 0; k < 5; ++k) next_radar[k] = RADAR_PHASE[k];
  int64_t next_lidar = LIDAR_PHASE, next_run = 600000 + LIDAR_PHASE;
  double pose[16];
  /* Poses lead the sensors by one pose period, as a localisation stream does. */
  for (int64_t t = 0; t <= END; t += 10000) {
    double ex, ey, eyaw;
    ego_at(t * 1e-6, &ex, &ey, &eyaw);
    pose_xy_yaw(ex, ey, 0.0, eyaw, pose);
    if (liranet_push_pose(ctx, t, pose) != LIRANET_STATUS_OK) FAIL("liranet_push_pose");
    for (int k = 0; k < 5; ++k) {
      while (next_radar[k] <= t) {
        double ts = next_radar[k] * 1e-6;
        size_t n = 0;
        double ex2, ey2, eyaw2;
        ego_at(ts, &ex2, &ey2, &eyaw2);
        for (int c = 0; c < 3; ++c) {
          double cx, cy;
          car_at(&CARS[c], ts, &cx, &cy);
          for (int d = 0; d < 2 && n < 64; ++d) {
            float s[3];
            world_to_sensor(ts, cx + (frand() - 0.5) * CARS[c].len * 0.5, cy + (frand() - 0.5), 0.7, RADARS[k][0],
                            RADARS[k][1], 0.5, RADARS[k][2], s);
            double range = sqrt(s[0] * s[0] + s[1] * s[1]);
            double az = atan2(s[1], s[0]);
            if (s[0] <= 0.5 || fabs(az) > 1.0 || range > 150.0) continue; /* field of view */
            /* Raw radial velocity = (v_target - v_sensor) . u, computed in the world frame. */
            double u_wx = cos(eyaw2 + RADARS[k][2] + az), u_wy = sin(eyaw2 + RADARS[k][2] + az);
            double vtx = CARS[c].speed * cos(CARS[c].yaw), vty = CARS[c].speed * sin(CARS[c].yaw);
            double lever_x = cos(eyaw2) * RADARS[k][0] - sin(eyaw2) * RADARS[k][1];
            double lever_y = sin(eyaw2) * RADARS[k][0] + cos(eyaw2) * RADARS[k][1];
            double vsx = 10.0 * cos(eyaw2) - 0.1 * lever_y, vsy = 10.0 * sin(eyaw2) + 0.1 * lever_x;
            float *r = radar + 5 * n++;
            r[0] = s[0];
            r[1] = s[1];
            r[2] = s[2];
            r[3] = (float)(10.0 + 5.0 * CARS[c].len / 12.0);
            r[4] = (float)((vtx - vsx) * u_wx + (vty - vsy) * u_wy);
          }
        }
        if (n > 0) {
          liranet_radar_frame f;
          memset(&f, 0, sizeof f);
          f.timestamp_us = next_radar[k];
          f.sensor_id = (uint32_t)k;
          pose_xy_yaw(RADARS[k][0], RADARS[k][1], 0.5, RADARS[k][2], f.extrinsic);
          f.points = radar;
          f.num_points = n;
          f.layout = liranet_radar_layout_packed();
          if (liranet_push_radar(ctx, &f) != LIRANET_STATUS_OK) FAIL("liranet_push_radar");
        }
        next_radar[k] += RADAR_PERIOD;
      }
    }
    if (next_lidar <= t) {
      double ts = next_lidar * 1e-6;
      size_t n = 0;
      /* Ground ring returns plus points on each vehicle's sides. */
      for (int i = 0; i < 20000 && n < LIDAR_MAX; ++i) {
        double a = frand() * 6.2831853, r = 3.0 + frand() * 45.0;
        float *p = lidar + 4 * n++;
        p[0] = (float)(r * cos(a));
        p[1] = (float)(r * sin(a));
        p[2] = -1.8f;
        p[3] = 0.1f;
      }
      for (int c = 0; c < 3; ++c) {
        double cx, cy;
        car_at(&CARS[c], ts, &cx, &cy);
        for (int i = 0; i < 800 && n < LIDAR_MAX; ++i) {
          double u = (frand() - 0.5) * CARS[c].len, v = (frand() - 0.5) * CARS[c].wid;
          double wx = cx + cos(CARS[c].yaw) * u - sin(CARS[c].yaw) * v;
          double wy = cy + sin(CARS[c].yaw) * u + cos(CARS[c].yaw) * v;
          float s[3];
          world_to_sensor(ts, wx, wy, 0.3 + frand() * 1.3, 1.0, 0.0, 1.8, 0.0, s);
          float *p = lidar + 4 * n++;
          p[0] = s[0];
          p[1] = s[1];
          p[2] = s[2];
          p[3] = 0.6f;
        }
      }
      liranet_lidar_sweep sw;
      memset(&sw, 0, sizeof sw);
      sw.timestamp_us = next_lidar;
      pose_xy_yaw(1.0, 0.0, 1.8, 0.0, sw.extrinsic);
      sw.points = lidar;
      sw.num_points = n;
      sw.layout = liranet_lidar_layout_packed_xyzi();
      if (liranet_push_lidar(ctx, &sw) != LIRANET_STATUS_OK) FAIL("liranet_push_lidar");
      next_lidar += LIDAR_PERIOD;
    }
    if (next_run <= t) {
      liranet_inputs *in = NULL;
      if (liranet_compute_inputs(ctx, next_run, &in) != LIRANET_STATUS_OK) FAIL("liranet_compute_inputs");
      liranet_inputs_info info;
      liranet_inputs_get_info(in, &info);
      printf("t=%.2fs lidar sweeps %u/%u (in grid: %llu) radar pts/sweep", next_run * 1e-6, info.lidar_sweeps_present,
             info.lidar_sweeps, (unsigned long long)info.lidar_points_in_grid[0]);
      for (uint32_t m = 0; m < info.radar_sweeps; ++m) printf(" %llu", (unsigned long long)info.radar_points_per_sweep[m]);
      printf(" from %u radars, cells associated %llu, map %s | %.2f + %.2f + %.2f ms\n", info.radar_sensors,
             (unsigned long long)info.radar_cells_associated, info.map_present ? "yes" : "no", info.buffering_ms,
             info.motion_ms, info.features_ms);
      if (next_run + 100000 > END) {
        const char *names[6] = {"lidar_occupancy", "radar_points", "radar_point_sweep", "radar_index", "radar_features", "map"};
        for (uint32_t k = 0; k < 6; ++k) {
          liranet_tensor tt;
          liranet_inputs_get_tensor(in, k, &tt);
          double sum = 0.0;
          uint64_t nz = 0;
          for (uint64_t e = 0; e < tt.num_elements; ++e) {
            double v = tt.dtype == LIRANET_DTYPE_F32 ? ((const float *)tt.data)[e] : (double)((const int32_t *)tt.data)[e];
            if (tt.dtype == LIRANET_DTYPE_I32 ? v >= 0 : v != 0.0) ++nz;
            sum += v;
          }
          printf("  %-18s %s [", names[k], tt.dtype == LIRANET_DTYPE_F32 ? "f32" : "i32");
          for (uint32_t d = 0; d < tt.ndim; ++d) printf("%s%llu", d ? ", " : "", (unsigned long long)tt.shape[d]);
          printf("]  %llu %s, sum %.1f\n", (unsigned long long)nz, tt.dtype == LIRANET_DTYPE_I32 ? "valid" : "non-zero", sum);
        }
      }
      liranet_inputs_destroy(in);
      next_run += 100000;
    }
  }
  free(lidar);
  free(raster);
  liranet_context_destroy(ctx);
  return 0;
}
