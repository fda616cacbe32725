/* Degraded operation through the C ABI (issue 11, point 3): the inputs info says which sensors
 * contributed and which were missing, one LIRANET_DEGRADED_* flag per case; and the integrator
 * findings about sensor input (point 8): zero-detection radar frames, non-finite lidar points.
 * Run one case: test_degraded <name>; all: test_degraded. */
#include "test_common.h"

#include <stdint.h>

typedef struct {
  uint32_t id;
  int64_t stop_us; /* last frame at or before this */
  size_t detections;
} radar_spec;

/* Radar `id`'s frames are at id*3 ms + k*77 ms (13 Hz). */
static int64_t radar_newest(uint32_t id, int64_t stop, int64_t t) {
  int64_t until = stop < t ? stop : t;
  int64_t first = (int64_t)id * 3000;
  return first + (until - first) / 77000 * 77000;
}

static int is_skipped(int64_t t, const int64_t *skip, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (skip[i] == t) return 1;
  return 0;
}

/* Poses every 10 ms over [0, until] (the ego along x at 10 m/s), lidar every 50 ms but at `skip`,
 * the radars of `r`; each frame pushed right after the pose that covers it. */
static int feed(liranet_context *ctx, int64_t until, const int64_t *skip, size_t nskip, const radar_spec *r, size_t nr) {
  float det[3 * 5];
  for (int k = 0; k < 3; ++k) {
    det[5 * k + 0] = 20.0f;
    det[5 * k + 1] = (float)k;
    det[5 * k + 2] = 0.0f;
    det[5 * k + 3] = 1.0f;
    det[5 * k + 4] = -3.0f;
  }
  int64_t next[8];
  for (size_t k = 0; k < nr; ++k) next[k] = (int64_t)r[k].id * 3000;
  float *ring = make_ring(100, 10.0f);
  double m[16];
  for (int64_t t = 0; t <= until; t += 10000) {
    pose_xy_yaw(10.0 * (double)t * 1e-6, 0.0, 0.0, m);
    CHECK_STATUS(liranet_push_pose(ctx, t, m), LIRANET_STATUS_OK);
    if (t % 50000 == 0 && !is_skipped(t, skip, nskip)) {
      liranet_lidar_sweep s = lidar_sweep(t, ring, 100);
      CHECK_STATUS(liranet_push_lidar(ctx, &s), LIRANET_STATUS_OK);
    }
    for (size_t k = 0; k < nr; ++k) {
      while (next[k] <= t && next[k] <= r[k].stop_us) {
        liranet_radar_frame f = radar_frame(next[k], r[k].id, r[k].detections ? det : NULL, r[k].detections);
        CHECK_STATUS(liranet_push_radar(ctx, &f), LIRANET_STATUS_OK);
        next[k] += 77000;
      }
    }
  }
  free(ring);
  return 0;
}

static unsigned char *map_data;

/* A 200 x 200 px map at 0.5 m/px with its origin at (-50, -50). */
static int set_map(liranet_context *ctx) {
  liranet_map_raster mr;
  memset(&mr, 0, sizeof mr);
  mr.width = 200;
  mr.height = 200;
  mr.channels = 3;
  mr.dtype = LIRANET_MAP_U8;
  mr.layout = LIRANET_MAP_HWC;
  mr.meters_per_pixel = 0.5;
  identity(mr.pose);
  mr.pose[12] = -50.0;
  mr.pose[13] = -50.0;
  if (!map_data) {
    map_data = (unsigned char *)malloc(200 * 200 * 3);
    memset(map_data, 255, 200 * 200 * 3);
  }
  mr.data = map_data;
  mr.data_bytes = 200 * 200 * 3;
  CHECK_STATUS(liranet_set_map(ctx, &mr), LIRANET_STATUS_OK);
  return 0;
}

static int info_at(liranet_context *ctx, int64_t t, liranet_inputs_info *info) {
  liranet_inputs *in = NULL;
  CHECK_STATUS(liranet_compute_inputs(ctx, t, &in), LIRANET_STATUS_OK);
  CHECK_STATUS(liranet_inputs_get_info(in, info), LIRANET_STATUS_OK);
  liranet_inputs_destroy(in);
  return 0;
}

#define EXPECT_FLAGS(info, want)                                                           \
  do {                                                                                     \
    if ((info).degraded != (uint32_t)(want)) {                                             \
      fprintf(stderr, "%s:%d: degraded 0x%x, want 0x%x\n", __FILE__, __LINE__,             \
              (unsigned)(info).degraded, (unsigned)(want));                                \
      return 1;                                                                            \
    }                                                                                      \
  } while (0)

static int test_all_present(void) {
  liranet_context *ctx;
  CHECK_STATUS(liranet_context_create(NULL, NULL, &ctx), LIRANET_STATUS_OK);
  radar_spec r[2] = {{1, 2000000, 3}, {2, 2000000, 3}};
  CHECK(feed(ctx, 2000000, NULL, 0, r, 2) == 0);
  CHECK(set_map(ctx) == 0);
  liranet_inputs_info info;
  CHECK(info_at(ctx, 1500000, &info) == 0);
  EXPECT_FLAGS(info, 0);
  CHECK(info.radars_known == 2 && info.radar_sensors == 2);
  CHECK(info.radar_ids[0] == 1 && info.radar_ids[1] == 2);
  CHECK(info.radar_newest_us[0] == radar_newest(1, 2000000, 1500000));
  CHECK(info.radar_newest_us[1] == radar_newest(2, 2000000, 1500000));
  CHECK(info.radar_stale[0] == 0 && info.radar_stale[1] == 0);
  CHECK(info.lidar_sweeps_present == 5 && info.map_present == 1 && info.pose_extrapolated_us == 0);
  liranet_context_destroy(ctx);
  return 0;
}

static int test_radar_removed(void) {
  /* The only radar stops at 1 s; radar.stale_after_s = 0.3 s, radar history 0.5 s. */
  liranet_context *ctx;
  CHECK_STATUS(liranet_context_create(NULL, NULL, &ctx), LIRANET_STATUS_OK);
  /* The stream goes on to each reference time (the buffers keep 1 s before their newest frame). */
  radar_spec r[1] = {{1, 1000000, 3}};
  CHECK(feed(ctx, 1150000, NULL, 0, r, 1) == 0);
  CHECK(set_map(ctx) == 0);
  int64_t last = radar_newest(1, 1000000, 1000000);
  liranet_inputs_info info;
  CHECK(info_at(ctx, 1150000, &info) == 0); /* 0.22 s after its last frame */
  EXPECT_FLAGS(info, 0);
  liranet_context_destroy(ctx);
  CHECK_STATUS(liranet_context_create(NULL, NULL, &ctx), LIRANET_STATUS_OK);
  CHECK(feed(ctx, 1350000, NULL, 0, r, 1) == 0);
  CHECK(set_map(ctx) == 0);
  CHECK(info_at(ctx, 1350000, &info) == 0); /* 0.42 s: stale, its frames still in the history */
  EXPECT_FLAGS(info, LIRANET_DEGRADED_RADAR_STALE);
  CHECK(info.radar_sensors == 1 && info.radars_known == 1);
  CHECK(info.radar_ids[0] == 1 && info.radar_newest_us[0] == last && info.radar_stale[0] == 1);
  liranet_context_destroy(ctx);
  CHECK_STATUS(liranet_context_create(NULL, NULL, &ctx), LIRANET_STATUS_OK);
  CHECK(feed(ctx, 1700000, NULL, 0, r, 1) == 0);
  CHECK(set_map(ctx) == 0);
  CHECK(info_at(ctx, 1700000, &info) == 0); /* 0.77 s: no radar at all */
  EXPECT_FLAGS(info, LIRANET_DEGRADED_NO_RADAR | LIRANET_DEGRADED_RADAR_STALE);
  CHECK(info.radar_sensors == 0 && info.radars_known == 1 && info.radar_newest_us[0] == last);
  for (uint32_t m = 0; m < info.radar_sweeps; ++m) CHECK(info.radar_points_per_sweep[m] == 0);
  liranet_context_destroy(ctx);
  return 0;
}

static int test_radar_stale(void) {
  /* Radar 1 lives on, radar 2 stops at 1 s, radar 3 only ever sends empty frames (points NULL). */
  liranet_context *ctx;
  CHECK_STATUS(liranet_context_create(NULL, NULL, &ctx), LIRANET_STATUS_OK);
  radar_spec r[3] = {{1, 2000000, 3}, {2, 1000000, 3}, {3, 2000000, 0}};
  CHECK(feed(ctx, 2000000, NULL, 0, r, 3) == 0);
  CHECK(set_map(ctx) == 0);
  liranet_inputs_info info;
  CHECK(info_at(ctx, 1500000, &info) == 0);
  EXPECT_FLAGS(info, LIRANET_DEGRADED_RADAR_STALE);
  CHECK(info.radars_known == 3);
  CHECK(info.radar_ids[0] == 1 && info.radar_stale[0] == 0 && info.radar_newest_us[0] == radar_newest(1, 2000000, 1500000));
  CHECK(info.radar_ids[1] == 2 && info.radar_stale[1] == 1 && info.radar_newest_us[1] == radar_newest(2, 1000000, 1500000));
  CHECK(info.radar_ids[2] == 3 && info.radar_stale[2] == 0 && info.radar_newest_us[2] == radar_newest(3, 2000000, 1500000));
  CHECK(info.radar_sensors == 2); /* radars 1 and 3 have frames in the history */
  liranet_context_destroy(ctx);
  return 0;
}

static int test_lidar_gaps(void) {
  liranet_context *ctx;
  CHECK_STATUS(liranet_context_create(NULL, NULL, &ctx), LIRANET_STATUS_OK);
  radar_spec r[1] = {{1, 2000000, 3}};
  int64_t skip[3] = {1250000, 1300000, 1350000}; /* slot 2 of t = 1.5 s targets 1.3 s */
  CHECK(feed(ctx, 1500000, skip, 3, r, 1) == 0);
  CHECK(set_map(ctx) == 0);
  liranet_inputs_info info;
  CHECK(info_at(ctx, 1500000, &info) == 0);
  EXPECT_FLAGS(info, LIRANET_DEGRADED_LIDAR_SLOTS_MISSING);
  CHECK(info.lidar_sweeps_present == 4 && info.lidar_timestamps_us[2] == INT64_MIN);
  /* No sweep near the reference time at all: NO_DATA, as before. */
  liranet_inputs *in = NULL;
  CHECK_STATUS(liranet_compute_inputs(ctx, 1300000, &in), LIRANET_STATUS_NO_DATA);
  CHECK(in == NULL);
  liranet_context_destroy(ctx);
  /* Before the gap every slot has its sweep. */
  CHECK_STATUS(liranet_context_create(NULL, NULL, &ctx), LIRANET_STATUS_OK);
  CHECK(feed(ctx, 1000000, skip, 3, r, 1) == 0);
  CHECK(set_map(ctx) == 0);
  CHECK(info_at(ctx, 1000000, &info) == 0);
  EXPECT_FLAGS(info, 0);
  liranet_context_destroy(ctx);
  return 0;
}

static int test_map_absent(void) {
  liranet_context *ctx;
  CHECK_STATUS(liranet_context_create(NULL, NULL, &ctx), LIRANET_STATUS_OK);
  radar_spec r[1] = {{1, 2000000, 3}};
  CHECK(feed(ctx, 2000000, NULL, 0, r, 1) == 0);
  liranet_inputs_info info;
  CHECK(info_at(ctx, 1500000, &info) == 0);
  EXPECT_FLAGS(info, LIRANET_DEGRADED_NO_MAP);
  CHECK(info.map_present == 0);
  CHECK(set_map(ctx) == 0);
  CHECK(info_at(ctx, 1500000, &info) == 0);
  EXPECT_FLAGS(info, 0);
  liranet_context_destroy(ctx);
  return 0;
}

static int test_pose_extrapolated(void) {
  liranet_context *ctx;
  CHECK_STATUS(liranet_context_create(NULL, NULL, &ctx), LIRANET_STATUS_OK);
  radar_spec r[1] = {{1, 1000000, 3}};
  CHECK(feed(ctx, 1000000, NULL, 0, r, 1) == 0);
  CHECK(set_map(ctx) == 0);
  float *ring = make_ring(100, 10.0f);
  liranet_lidar_sweep s = lidar_sweep(1030000, ring, 100); /* 30 ms past the newest pose */
  CHECK_STATUS(liranet_push_lidar(ctx, &s), LIRANET_STATUS_OK);
  free(ring);
  liranet_inputs_info info;
  CHECK(info_at(ctx, 1030000, &info) == 0);
  EXPECT_FLAGS(info, LIRANET_DEGRADED_POSE_EXTRAPOLATED);
  CHECK(info.pose_extrapolated_us == 30000);
  double m[16];
  pose_xy_yaw(11.0, 0.0, 0.0, m);
  CHECK_STATUS(liranet_push_pose(ctx, 1100000, m), LIRANET_STATUS_OK);
  CHECK(info_at(ctx, 1030000, &info) == 0);
  EXPECT_FLAGS(info, 0);
  CHECK(info.pose_extrapolated_us == 0);
  liranet_context_destroy(ctx);
  return 0;
}

static int test_zero_detection_radar(void) {
  liranet_context *ctx;
  CHECK_STATUS(liranet_context_create(NULL, NULL, &ctx), LIRANET_STATUS_OK);
  CHECK(push_poses(ctx, 1.0) == 0);
  float *ring = make_ring(100, 10.0f);
  liranet_lidar_sweep s = lidar_sweep(500000, ring, 100);
  CHECK_STATUS(liranet_push_lidar(ctx, &s), LIRANET_STATUS_OK);
  free(ring);
  liranet_radar_frame f = radar_frame(450000, 7, NULL, 0); /* alive, nothing seen */
  CHECK_STATUS(liranet_push_radar(ctx, &f), LIRANET_STATUS_OK);
  CHECK_STATUS(liranet_push_radar(ctx, &f), LIRANET_STATUS_DUPLICATE_TIMESTAMP);
  liranet_inputs_info info;
  CHECK(info_at(ctx, 500000, &info) == 0);
  CHECK((info.degraded & (LIRANET_DEGRADED_NO_RADAR | LIRANET_DEGRADED_RADAR_STALE)) == 0);
  CHECK(info.radar_sensors == 1 && info.radars_known == 1 && info.radar_ids[0] == 7 && info.radar_newest_us[0] == 450000);
  for (uint32_t m = 0; m < info.radar_sweeps; ++m) CHECK(info.radar_points_per_sweep[m] == 0);
  liranet_context_destroy(ctx);
  return 0;
}

/* The compact config with lidar.skip_non_finite set, edited in its JSON. */
static char *config_with_skip(void) {
  liranet_context *ctx;
  if (liranet_context_create(NULL, NULL, &ctx) != LIRANET_STATUS_OK) return NULL;
  size_t len = 0;
  liranet_context_get_config(ctx, NULL, 0, &len);
  char *json = (char *)malloc(len + 1);
  liranet_context_get_config(ctx, json, len + 1, &len);
  liranet_context_destroy(ctx);
  char *p = strstr(json, "\"skip_non_finite\": false");
  if (!p) return NULL;
  memcpy(p + strlen("\"skip_non_finite\": "), "true ", 5); /* "false" -> "true " */
  return json;
}

static int test_skip_non_finite(void) {
  float *ring = make_ring(100, 10.0f);
  ring[4 * 10 + 0] = NAN;     /* x */
  ring[4 * 60 + 3] = INFINITY; /* intensity */
  liranet_context *ctx;
  CHECK_STATUS(liranet_context_create(NULL, NULL, &ctx), LIRANET_STATUS_OK);
  CHECK(push_poses(ctx, 1.0) == 0);
  liranet_lidar_sweep s = lidar_sweep(500000, ring, 100);
  CHECK_STATUS(liranet_push_lidar(ctx, &s), LIRANET_STATUS_NON_FINITE); /* the default refuses */
  liranet_context_destroy(ctx);
  char *json = config_with_skip();
  CHECK(json != NULL);
  CHECK_STATUS(liranet_context_create(json, NULL, &ctx), LIRANET_STATUS_OK);
  free(json);
  CHECK(push_poses(ctx, 1.0) == 0);
  CHECK_STATUS(liranet_push_lidar(ctx, &s), LIRANET_STATUS_OK);
  liranet_inputs_info info;
  CHECK(info_at(ctx, 500000, &info) == 0);
  CHECK(info.lidar_points_skipped[0] == 2);
  CHECK(info.lidar_points_in_grid[0] == 98);
  liranet_context_destroy(ctx);
  free(ring);
  return 0;
}

typedef struct {
  const char *name;
  int (*fn)(void);
} test_case;

static const test_case TESTS[] = {
    {"all_present", test_all_present},
    {"radar_removed", test_radar_removed},
    {"radar_stale", test_radar_stale},
    {"lidar_gaps", test_lidar_gaps},
    {"map_absent", test_map_absent},
    {"pose_extrapolated", test_pose_extrapolated},
    {"zero_detection_radar", test_zero_detection_radar},
    {"skip_non_finite", test_skip_non_finite},
};

int main(int argc, char **argv) {
  size_t n = sizeof TESTS / sizeof TESTS[0];
  int failed = 0, ran = 0;
  for (size_t i = 0; i < n; ++i) {
    if (argc > 1 && strcmp(argv[1], TESTS[i].name) != 0) continue;
    ++ran;
    int rc = TESTS[i].fn();
    printf("%s %s\n", rc ? "FAIL" : "ok  ", TESTS[i].name);
    failed += rc != 0;
  }
  free(map_data);
  if (ran == 0) {
    fprintf(stderr, "no test named %s\n", argc > 1 ? argv[1] : "");
    return 2;
  }
  return failed ? 1 : 0;
}
