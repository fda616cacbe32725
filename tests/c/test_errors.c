/* Bad input through the C ABI: one test per case. Each gets its own status and a message saying
 * what was wrong, and the context then accepts the next valid frame with its data intact.
 * Run one case: test_errors <name>; all: test_errors. */
#include "test_common.h"

#define N_RING 1000

typedef struct {
  liranet_context *ctx;
  float *ring;
} fixture;

static int setup(fixture *f) {
  f->ring = make_ring(N_RING, 10.0f);
  CHECK_STATUS(liranet_context_create("{\"preset\":\"compact\"}", NULL, &f->ctx), LIRANET_STATUS_OK);
  CHECK(push_poses(f->ctx, 1.0) == 0);
  liranet_lidar_sweep s = lidar_sweep(500000, f->ring, N_RING);
  CHECK_STATUS(liranet_push_lidar(f->ctx, &s), LIRANET_STATUS_OK);
  return 0;
}

static void teardown(fixture *f) {
  liranet_context_destroy(f->ctx);
  free(f->ring);
}

/* The message names what was wrong: both the thread's and the context's copy contain `needle`. */
static int message_says(liranet_context *ctx, const char *needle) {
  const char *m = liranet_last_error();
  if (m == NULL || strstr(m, needle) == NULL) {
    fprintf(stderr, "thread message %s lacks \"%s\"\n", m ? m : "(null)", needle);
    return 1;
  }
  if (ctx != NULL) {
    char buf[1024];
    size_t n = liranet_context_last_error(ctx, buf, sizeof buf);
    if (n == 0 || strstr(buf, needle) == NULL) {
      fprintf(stderr, "context message %s lacks \"%s\"\n", buf, needle);
      return 1;
    }
  }
  return 0;
}

/* After an error: the data held before is intact (the sweep at 0.5 s still builds inputs with
 * its 1000 ring points in the grid), and the next valid frame is accepted. */
static int still_usable(fixture *f, int64_t next_t) {
  liranet_inputs *in = NULL;
  CHECK_STATUS(liranet_compute_inputs(f->ctx, 500000, &in), LIRANET_STATUS_OK);
  liranet_inputs_info info;
  CHECK_STATUS(liranet_inputs_get_info(in, &info), LIRANET_STATUS_OK);
  CHECK(info.lidar_timestamps_us[0] == 500000);
  CHECK(info.lidar_points_in_grid[0] == N_RING);
  liranet_inputs_destroy(in);
  liranet_lidar_sweep s = lidar_sweep(next_t, f->ring, N_RING);
  CHECK_STATUS(liranet_push_lidar(f->ctx, &s), LIRANET_STATUS_OK);
  CHECK_STATUS(liranet_compute_inputs(f->ctx, next_t, &in), LIRANET_STATUS_OK);
  liranet_inputs_destroy(in);
  return 0;
}

#define WITH_FIXTURE(...)           \
  fixture f;                        \
  if (setup(&f)) return 1;          \
  int rc_ = 0;                      \
  do { __VA_ARGS__ } while (0);     \
  teardown(&f);                     \
  return rc_;

#define EXPECT(call, status, needle)                  \
  do {                                                \
    liranet_status got_ = (call);                     \
    if (got_ != (status)) {                           \
      fprintf(stderr, "%s returned %d (%s), want %s\n  last error: %s\n", #call, (int)got_, \
              liranet_status_str(got_), #status, liranet_last_error());                    \
      rc_ = 1;                                        \
      break;                                          \
    }                                                 \
    if (message_says(f.ctx, needle)) { rc_ = 1; break; } \
  } while (0)

#define THEN_USABLE(t) \
  if (!rc_) rc_ = still_usable(&f, t)

static int test_null_out_ctx(void) {
  CHECK_STATUS(liranet_context_create(NULL, NULL, NULL), LIRANET_STATUS_NULL_POINTER);
  CHECK(strstr(liranet_last_error(), "out_ctx") != NULL);
  return 0;
}

static int test_null_ctx(void) {
  double m[16];
  identity(m);
  CHECK_STATUS(liranet_push_pose(NULL, 0, m), LIRANET_STATUS_NULL_POINTER);
  CHECK(strstr(liranet_last_error(), "ctx") != NULL);
  liranet_inputs *in = NULL;
  CHECK_STATUS(liranet_compute_inputs(NULL, 0, &in), LIRANET_STATUS_NULL_POINTER);
  CHECK(in == NULL);
  return 0;
}

static int test_null_sweep(void) {
  WITH_FIXTURE({
    EXPECT(liranet_push_lidar(f.ctx, NULL), LIRANET_STATUS_NULL_POINTER, "sweep");
    THEN_USABLE(600000);
  })
}

static int test_null_points(void) {
  WITH_FIXTURE({
    liranet_lidar_sweep s = lidar_sweep(600000, NULL, 10);
    EXPECT(liranet_push_lidar(f.ctx, &s), LIRANET_STATUS_NULL_POINTER, "points");
    THEN_USABLE(600000);
  })
}

static int test_null_pose(void) {
  WITH_FIXTURE({
    EXPECT(liranet_push_pose(f.ctx, 2000000, NULL), LIRANET_STATUS_NULL_POINTER, "pose");
    THEN_USABLE(600000);
  })
}

static int test_null_out_inputs(void) {
  WITH_FIXTURE({
    EXPECT(liranet_compute_inputs(f.ctx, 500000, NULL), LIRANET_STATUS_NULL_POINTER, "out_inputs");
    THEN_USABLE(600000);
  })
}

static int test_nan_coordinate(void) {
  WITH_FIXTURE({
    float *bad = make_ring(N_RING, 10.0f);
    bad[4 * 17 + 1] = NAN;
    liranet_lidar_sweep s = lidar_sweep(600000, bad, N_RING);
    EXPECT(liranet_push_lidar(f.ctx, &s), LIRANET_STATUS_NON_FINITE, "point 17 field y");
    free(bad);
    THEN_USABLE(600000);
  })
}

static int test_inf_coordinate(void) {
  WITH_FIXTURE({
    float *bad = make_ring(N_RING, 10.0f);
    bad[4 * 999 + 2] = INFINITY;
    liranet_lidar_sweep s = lidar_sweep(600000, bad, N_RING);
    EXPECT(liranet_push_lidar(f.ctx, &s), LIRANET_STATUS_NON_FINITE, "point 999 field z");
    free(bad);
    THEN_USABLE(600000);
  })
}

static int test_nan_radar_velocity(void) {
  WITH_FIXTURE({
    float det[5] = {20.0f, 1.0f, 0.0f, 5.0f, NAN};
    liranet_radar_frame r = radar_frame(450000, 3, det, 1);
    EXPECT(liranet_push_radar(f.ctx, &r), LIRANET_STATUS_NON_FINITE, "radial_velocity");
    det[4] = -2.0f;
    rc_ = liranet_push_radar(f.ctx, &r) != LIRANET_STATUS_OK;
    THEN_USABLE(600000);
  })
}

static int test_nan_pose(void) {
  WITH_FIXTURE({
    double m[16];
    identity(m);
    m[13] = NAN;
    EXPECT(liranet_push_pose(f.ctx, 2000000, m), LIRANET_STATUS_NON_FINITE, "element 13");
    THEN_USABLE(600000);
  })
}

static int test_nan_extrinsic(void) {
  WITH_FIXTURE({
    liranet_lidar_sweep s = lidar_sweep(600000, f.ring, N_RING);
    s.extrinsic[0] = NAN;
    EXPECT(liranet_push_lidar(f.ctx, &s), LIRANET_STATUS_NON_FINITE, "lidar extrinsic");
    THEN_USABLE(600000);
  })
}

static int test_row_major_pose(void) {
  WITH_FIXTURE({
    double m[16];
    identity(m);
    m[3] = 5.0; /* translation written row-major lands in the bottom row */
    EXPECT(liranet_push_pose(f.ctx, 2000000, m), LIRANET_STATUS_INVALID_POSE, "column-major");
    THEN_USABLE(600000);
  })
}

static int test_zero_points(void) {
  WITH_FIXTURE({
    liranet_lidar_sweep s = lidar_sweep(600000, f.ring, 0);
    EXPECT(liranet_push_lidar(f.ctx, &s), LIRANET_STATUS_EMPTY_INPUT, "num_points is 0");
    THEN_USABLE(600000);
  })
}

/* A radar frame with zero detections is a normal radar cycle ("alive, nothing seen"): accepted,
 * with or without a points pointer. */
static int test_zero_radar_points(void) {
  WITH_FIXTURE({
    float det[5] = {20.0f, 1.0f, 0.0f, 5.0f, 1.0f};
    liranet_radar_frame r = radar_frame(450000, 3, det, 0);
    if (liranet_push_radar(f.ctx, &r) != LIRANET_STATUS_OK) rc_ = 1;
    r = radar_frame(460000, 3, NULL, 0);
    if (!rc_ && liranet_push_radar(f.ctx, &r) != LIRANET_STATUS_OK) rc_ = 1;
    /* NULL points with detections is still a NULL pointer. */
    r = radar_frame(470000, 3, NULL, 2);
    if (!rc_) EXPECT(liranet_push_radar(f.ctx, &r), LIRANET_STATUS_NULL_POINTER, "points");
    THEN_USABLE(600000);
  })
}

static liranet_map_raster small_map(const unsigned char *data, size_t bytes);

/* The header's status table, checked where the issue found it inexact. */
static int test_stride_above_max(void) {
  WITH_FIXTURE({
    liranet_lidar_sweep s = lidar_sweep(600000, f.ring, N_RING);
    s.layout.stride = LIRANET_MAX_STRIDE + 4;
    EXPECT(liranet_push_lidar(f.ctx, &s), LIRANET_STATUS_BAD_LAYOUT, "exceeds 4096 bytes");
    THEN_USABLE(600000);
  })
}

static int test_map_bad_dtype(void) {
  WITH_FIXTURE({
    unsigned char data[48] = {0};
    liranet_map_raster m = small_map(data, sizeof data);
    m.dtype = 9;
    EXPECT(liranet_set_map(f.ctx, &m), LIRANET_STATUS_INVALID_MAP, "unknown map dtype 9");
    THEN_USABLE(600000);
  })
}

static int test_map_bad_layout(void) {
  WITH_FIXTURE({
    unsigned char data[48] = {0};
    liranet_map_raster m = small_map(data, sizeof data);
    m.layout = 5;
    EXPECT(liranet_set_map(f.ctx, &m), LIRANET_STATUS_INVALID_MAP, "unknown map layout 5");
    THEN_USABLE(600000);
  })
}

static int test_map_short_data(void) {
  WITH_FIXTURE({
    unsigned char data[48] = {0};
    liranet_map_raster m = small_map(data, 47);
    EXPECT(liranet_set_map(f.ctx, &m), LIRANET_STATUS_INVALID_MAP, "data_bytes 47 is less than the 48 bytes");
    THEN_USABLE(600000);
  })
}

static int test_too_many_radars(void) {
  WITH_FIXTURE({
    float det[5] = {20.0f, 1.0f, 0.0f, 5.0f, 1.0f};
    for (uint32_t id = 0; id < LIRANET_MAX_RADARS && !rc_; ++id) {
      liranet_radar_frame r = radar_frame(450000, 100 + id, det, 1);
      if (liranet_push_radar(f.ctx, &r) != LIRANET_STATUS_OK) rc_ = 1;
    }
    liranet_radar_frame r = radar_frame(450000, 7, det, 1);
    if (!rc_) EXPECT(liranet_push_radar(f.ctx, &r), LIRANET_STATUS_INVALID_ARGUMENT, "limit 64");
    /* A known radar still pushes. */
    r = radar_frame(460000, 100, det, 1);
    if (!rc_ && liranet_push_radar(f.ctx, &r) != LIRANET_STATUS_OK) rc_ = 1;
    THEN_USABLE(600000);
  })
}

static int test_forged_context(void) {
  /* NULL is NULL_POINTER; a non-NULL handle that is no context is INVALID_CONTEXT. */
  double m[16];
  identity(m);
  CHECK_STATUS(liranet_push_pose(NULL, 0, m), LIRANET_STATUS_NULL_POINTER);
  CHECK_STATUS(liranet_push_pose((liranet_context *)0x42, 0, m), LIRANET_STATUS_INVALID_CONTEXT);
  return 0;
}

static int test_too_many_points(void) {
  WITH_FIXTURE({
    size_t n = 400001; /* compact: lidar.max_points_per_sweep = 400000 */
    float *big = (float *)calloc(n * 4, sizeof(float));
    liranet_lidar_sweep s = lidar_sweep(600000, big, n);
    EXPECT(liranet_push_lidar(f.ctx, &s), LIRANET_STATUS_TOO_MANY_POINTS, "400001 points exceed the limit of 400000");
    free(big);
    THEN_USABLE(600000);
  })
}

static int test_too_many_radar_points(void) {
  WITH_FIXTURE({
    size_t n = 4097; /* compact: radar.max_points_per_frame = 4096 */
    float *big = (float *)calloc(n * 5, sizeof(float));
    liranet_radar_frame r = radar_frame(450000, 1, big, n);
    EXPECT(liranet_push_radar(f.ctx, &r), LIRANET_STATUS_TOO_MANY_POINTS, "4097 points");
    free(big);
    THEN_USABLE(600000);
  })
}

static int test_stride_too_small(void) {
  WITH_FIXTURE({
    liranet_lidar_sweep s = lidar_sweep(600000, f.ring, N_RING);
    s.layout.stride = 12; /* intensity at offset 12 needs 16 bytes */
    EXPECT(liranet_push_lidar(f.ctx, &s), LIRANET_STATUS_BAD_LAYOUT, "stride 12 bytes is smaller than field intensity");
    THEN_USABLE(600000);
  })
}

static int test_radar_stride_too_small(void) {
  WITH_FIXTURE({
    float det[5] = {20.0f, 1.0f, 0.0f, 5.0f, 1.0f};
    liranet_radar_frame r = radar_frame(450000, 3, det, 1);
    r.layout.stride = 16; /* radial velocity at 16 needs 20 */
    EXPECT(liranet_push_radar(f.ctx, &r), LIRANET_STATUS_BAD_LAYOUT, "radial_velocity");
    THEN_USABLE(600000);
  })
}

static int test_non_monotonic_lidar(void) {
  WITH_FIXTURE({
    liranet_lidar_sweep s = lidar_sweep(400000, f.ring, N_RING);
    EXPECT(liranet_push_lidar(f.ctx, &s), LIRANET_STATUS_NON_MONOTONIC_TIMESTAMP, "older than the newest");
    THEN_USABLE(600000);
  })
}

static int test_duplicate_lidar(void) {
  WITH_FIXTURE({
    liranet_lidar_sweep s = lidar_sweep(500000, f.ring, N_RING);
    EXPECT(liranet_push_lidar(f.ctx, &s), LIRANET_STATUS_DUPLICATE_TIMESTAMP, "500000");
    THEN_USABLE(600000);
  })
}

static int test_non_monotonic_pose(void) {
  WITH_FIXTURE({
    double m[16];
    identity(m);
    EXPECT(liranet_push_pose(f.ctx, 5000, m), LIRANET_STATUS_NON_MONOTONIC_TIMESTAMP, "pose at 5000");
    THEN_USABLE(600000);
  })
}

static int test_duplicate_pose(void) {
  WITH_FIXTURE({
    double m[16];
    pose_xy_yaw(10.0, 0, 0, m);
    EXPECT(liranet_push_pose(f.ctx, 1000000, m), LIRANET_STATUS_DUPLICATE_TIMESTAMP, "1000000");
    THEN_USABLE(600000);
  })
}

static int test_non_monotonic_radar(void) {
  WITH_FIXTURE({
    float det[5] = {20.0f, 1.0f, 0.0f, 5.0f, 1.0f};
    liranet_radar_frame r = radar_frame(450000, 2, det, 1);
    CHECK_STATUS(liranet_push_radar(f.ctx, &r), LIRANET_STATUS_OK);
    r.timestamp_us = 440000;
    EXPECT(liranet_push_radar(f.ctx, &r), LIRANET_STATUS_NON_MONOTONIC_TIMESTAMP, "sensor 2");
    r.sensor_id = 4; /* another radar may be behind the first one */
    if (!rc_) rc_ = liranet_push_radar(f.ctx, &r) != LIRANET_STATUS_OK;
    THEN_USABLE(600000);
  })
}

static int test_duplicate_radar(void) {
  WITH_FIXTURE({
    float det[5] = {20.0f, 1.0f, 0.0f, 5.0f, 1.0f};
    liranet_radar_frame r = radar_frame(450000, 2, det, 1);
    CHECK_STATUS(liranet_push_radar(f.ctx, &r), LIRANET_STATUS_OK);
    EXPECT(liranet_push_radar(f.ctx, &r), LIRANET_STATUS_DUPLICATE_TIMESTAMP, "sensor 2");
    THEN_USABLE(600000);
  })
}

static int test_sweep_not_covered_by_poses(void) {
  WITH_FIXTURE({
    /* Poses cover [0, 1] s (+50 ms extrapolation); a sweep at 1.2 s is not covered. */
    liranet_lidar_sweep s = lidar_sweep(1200000, f.ring, N_RING);
    EXPECT(liranet_push_lidar(f.ctx, &s), LIRANET_STATUS_POSE_NOT_COVERED, "lidar sweep at 1200000");
    THEN_USABLE(600000);
  })
}

static int test_radar_not_covered_by_poses(void) {
  WITH_FIXTURE({
    float det[5] = {20.0f, 1.0f, 0.0f, 5.0f, 1.0f};
    liranet_radar_frame r = radar_frame(-100000, 2, det, 1);
    EXPECT(liranet_push_radar(f.ctx, &r), LIRANET_STATUS_POSE_NOT_COVERED, "radar frame from sensor 2");
    THEN_USABLE(600000);
  })
}

static int test_reference_not_covered(void) {
  WITH_FIXTURE({
    liranet_inputs *in = NULL;
    EXPECT(liranet_compute_inputs(f.ctx, 3000000, &in), LIRANET_STATUS_POSE_NOT_COVERED, "reference time");
    if (!rc_ && in != NULL) rc_ = 1;
    THEN_USABLE(600000);
  })
}

static int test_no_lidar_near_reference(void) {
  WITH_FIXTURE({
    liranet_inputs *in = NULL;
    EXPECT(liranet_compute_inputs(f.ctx, 800000, &in), LIRANET_STATUS_NO_DATA, "no lidar sweep");
    THEN_USABLE(600000);
  })
}

static liranet_map_raster small_map(const unsigned char *data, size_t bytes) {
  liranet_map_raster m;
  memset(&m, 0, sizeof m);
  m.width = 4;
  m.height = 4;
  m.channels = 3;
  m.dtype = LIRANET_MAP_U8;
  m.layout = LIRANET_MAP_HWC;
  m.meters_per_pixel = 0.5;
  identity(m.pose);
  m.data = data;
  m.data_bytes = bytes;
  return m;
}

static int test_map_zero_size(void) {
  WITH_FIXTURE({
    unsigned char data[48] = {0};
    liranet_map_raster m = small_map(data, sizeof data);
    m.width = 0;
    EXPECT(liranet_set_map(f.ctx, &m), LIRANET_STATUS_INVALID_MAP, "width and height must be > 0");
    THEN_USABLE(600000);
  })
}

static int test_map_channel_mismatch(void) {
  WITH_FIXTURE({
    unsigned char data[64] = {0};
    liranet_map_raster m = small_map(data, sizeof data);
    m.channels = 4;
    EXPECT(liranet_set_map(f.ctx, &m), LIRANET_STATUS_MAP_CHANNEL_MISMATCH, "4 channels, the config expects 3");
    THEN_USABLE(600000);
  })
}

static int test_map_failure_keeps_previous_map(void) {
  WITH_FIXTURE({
    unsigned char data[48];
    memset(data, 255, sizeof data);
    liranet_map_raster m = small_map(data, sizeof data);
    m.width = 160; /* 80 m at 0.5 m/px covers the whole compact grid */
    m.height = 160;
    unsigned char *big = (unsigned char *)malloc(160 * 160 * 3);
    memset(big, 255, 160 * 160 * 3);
    m.data = big;
    m.data_bytes = 160 * 160 * 3;
    identity(m.pose);
    m.pose[12] = -35.0; /* raster origin 40 m behind and right of the ego at 0.5 s (x = 5) */
    m.pose[13] = -40.0;
    CHECK_STATUS(liranet_set_map(f.ctx, &m), LIRANET_STATUS_OK);
    liranet_map_raster bad = m;
    bad.meters_per_pixel = NAN;
    EXPECT(liranet_set_map(f.ctx, &bad), LIRANET_STATUS_INVALID_MAP, "meters_per_pixel");
    liranet_inputs *in = NULL;
    if (!rc_) {
      CHECK_STATUS(liranet_compute_inputs(f.ctx, 500000, &in), LIRANET_STATUS_OK);
      liranet_inputs_info info;
      liranet_inputs_get_info(in, &info);
      liranet_tensor t;
      liranet_inputs_get_tensor(in, LIRANET_TENSOR_MAP, &t);
      const float *v = (const float *)t.data;
      /* centre cell of the grid lies well inside the raster: value 1 */
      size_t h = t.shape[1], w = t.shape[2];
      if (!info.map_present || fabsf(v[(h / 2) * w + w / 2] - 1.0f) > 1e-6f) rc_ = 1;
      liranet_inputs_destroy(in);
    }
    free(big);
    THEN_USABLE(600000);
  })
}

static int test_malformed_json(void) {
  liranet_context *ctx = (liranet_context *)0x1;
  CHECK_STATUS(liranet_context_create("{\"lidar\": [1, 2", NULL, &ctx), LIRANET_STATUS_CONFIG_PARSE);
  CHECK(ctx == NULL);
  CHECK(strstr(liranet_last_error(), "config parse error") != NULL);
  /* then a valid create works */
  CHECK_STATUS(liranet_context_create(NULL, NULL, &ctx), LIRANET_STATUS_OK);
  liranet_context_destroy(ctx);
  return 0;
}

static int test_invalid_config_value(void) {
  liranet_context *ctx = NULL;
  CHECK_STATUS(liranet_context_create(NULL, NULL, &ctx), LIRANET_STATUS_OK);
  size_t len = 0;
  CHECK_STATUS(liranet_context_get_config(ctx, NULL, 0, &len), LIRANET_STATUS_BUFFER_TOO_SMALL);
  char *json = (char *)malloc(len + 16);
  CHECK_STATUS(liranet_context_get_config(ctx, json, len + 1, &len), LIRANET_STATUS_OK);
  liranet_context_destroy(ctx);
  char *p = strstr(json, "\"grid_ratio\": 0.25");
  CHECK(p != NULL);
  memcpy(p + strlen("\"grid_ratio\": "), "7.00", 4); /* 0.25 -> 7.00 */
  liranet_context *bad = NULL;
  CHECK_STATUS(liranet_context_create(json, NULL, &bad), LIRANET_STATUS_CONFIG_INVALID);
  CHECK(bad == NULL);
  CHECK(strstr(liranet_last_error(), "radar.grid_ratio") != NULL);
  free(json);
  return 0;
}

static int test_missing_weights_file(void) {
  liranet_context *ctx = NULL;
  CHECK_STATUS(liranet_context_create(NULL, "/nonexistent/liranet.safetensors", &ctx), LIRANET_STATUS_WEIGHTS);
  CHECK(ctx == NULL);
  CHECK(strstr(liranet_last_error(), "/nonexistent/liranet.safetensors") != NULL);
  return 0;
}

static int test_destroyed_context(void) {
  fixture f;
  if (setup(&f)) return 1;
  liranet_context *stale = f.ctx;
  CHECK_STATUS(liranet_context_destroy(stale), LIRANET_STATUS_OK);
  double m[16];
  identity(m);
  CHECK_STATUS(liranet_push_pose(stale, 2000000, m), LIRANET_STATUS_INVALID_CONTEXT);
  CHECK(strstr(liranet_last_error(), "not a live context") != NULL);
  liranet_lidar_sweep s = lidar_sweep(600000, f.ring, N_RING);
  CHECK_STATUS(liranet_push_lidar(stale, &s), LIRANET_STATUS_INVALID_CONTEXT);
  CHECK_STATUS(liranet_context_destroy(stale), LIRANET_STATUS_INVALID_CONTEXT);
  char buf[8];
  CHECK(liranet_context_last_error(stale, buf, sizeof buf) == 0);
  /* A fresh context is unaffected. */
  free(f.ring);
  if (setup(&f)) return 1;
  CHECK(f.ctx != stale);
  int rc = still_usable(&f, 600000);
  teardown(&f);
  return rc;
}

static int test_unknown_tensor_id(void) {
  WITH_FIXTURE({
    liranet_inputs *in = NULL;
    CHECK_STATUS(liranet_compute_inputs(f.ctx, 500000, &in), LIRANET_STATUS_OK);
    liranet_tensor t;
    if (liranet_inputs_get_tensor(in, 42, &t) != LIRANET_STATUS_INVALID_ARGUMENT) rc_ = 1;
    if (strstr(liranet_last_error(), "unknown tensor id 42") == NULL) rc_ = 1;
    liranet_inputs_destroy(in);
    THEN_USABLE(600000);
  })
}

static int test_unknown_scalar_type(void) {
  WITH_FIXTURE({
    liranet_lidar_sweep s = lidar_sweep(600000, f.ring, N_RING);
    s.layout.scalar_type = 7;
    EXPECT(liranet_push_lidar(f.ctx, &s), LIRANET_STATUS_BAD_LAYOUT, "unknown scalar_type 7");
    THEN_USABLE(600000);
  })
}

static int test_timestamp_out_of_range(void) {
  WITH_FIXTURE({
    double m[16];
    identity(m);
    EXPECT(liranet_push_pose(f.ctx, INT64_MAX, m), LIRANET_STATUS_INVALID_ARGUMENT, "outside");
    liranet_inputs *in = NULL;
    if (!rc_ && liranet_compute_inputs(f.ctx, INT64_MIN, &in) != LIRANET_STATUS_INVALID_ARGUMENT) rc_ = 1;
    THEN_USABLE(600000);
  })
}

static int test_run_without_model(void) {
  WITH_FIXTURE({
    liranet_result *r = (liranet_result *)0x1;
    EXPECT(liranet_run(f.ctx, 500000, &r), LIRANET_STATUS_NO_MODEL, "without weights");
    if (!rc_ && r != NULL) rc_ = 1;
    if (!rc_ && liranet_result_num_objects(NULL) != 0) rc_ = 1;
    liranet_result_destroy(NULL);
    THEN_USABLE(600000);
  })
}

static int test_status_strings(void) {
  for (int s = 0; s <= LIRANET_STATUS_RECORDING; ++s) {
    CHECK(liranet_status_str((liranet_status)s) != NULL);
    CHECK(strcmp(liranet_status_str((liranet_status)s), "unknown status") != 0);
  }
  CHECK(strcmp(liranet_status_str(-3), "unknown status") == 0);
  CHECK(strcmp(liranet_status_str(LIRANET_STATUS_RECORDING + 1), "unknown status") == 0);
  CHECK(strcmp(liranet_version(), LIRANET_VERSION_STRING) == 0);
  return 0;
}

/* The flight recorder's refusals: NULL and empty paths, a folder that does not exist, a second
 * start; each leaves the context usable and the first recording intact. */
static int test_recording_refusals(void) {
  fixture f;
  if (setup(&f)) return 1;
  CHECK_STATUS(liranet_context_start_recording(f.ctx, NULL), LIRANET_STATUS_NULL_POINTER);
  CHECK_STATUS(liranet_context_start_recording(f.ctx, ""), LIRANET_STATUS_INVALID_ARGUMENT);
  CHECK(message_says(f.ctx, "path is empty") == 0);
  CHECK_STATUS(liranet_context_start_recording(f.ctx, "/nonexistent-liranet-dir/x.lrec"), LIRANET_STATUS_RECORDING);
  CHECK(message_says(f.ctx, "/nonexistent-liranet-dir/x.lrec") == 0);
  CHECK_STATUS(liranet_context_start_recording(NULL, "x.lrec"), LIRANET_STATUS_NULL_POINTER);
  CHECK_STATUS(liranet_context_stop_recording(NULL), LIRANET_STATUS_NULL_POINTER);
  CHECK_STATUS(liranet_context_stop_recording(f.ctx), LIRANET_STATUS_OK); /* not recording: a no-op */
  char path[] = "test_errors_recording.lrec";
  CHECK_STATUS(liranet_context_start_recording(f.ctx, path), LIRANET_STATUS_OK);
  CHECK_STATUS(liranet_context_start_recording(f.ctx, path), LIRANET_STATUS_RECORDING);
  CHECK(message_says(f.ctx, "already recording") == 0);
  double m[16];
  pose_xy_yaw(10.0, 0.0, 0.0, m);
  CHECK_STATUS(liranet_push_pose(f.ctx, 1010000, m), LIRANET_STATUS_OK);
  CHECK_STATUS(liranet_context_stop_recording(f.ctx), LIRANET_STATUS_OK);
  /* The file: magic, version 1, and more than a header (the held state and the pose). */
  FILE *fp = fopen(path, "rb");
  CHECK(fp != NULL);
  unsigned char head[12];
  CHECK(fread(head, 1, 12, fp) == 12);
  fseek(fp, 0, SEEK_END);
  long len = ftell(fp);
  fclose(fp);
  remove(path);
  CHECK(memcmp(head, "LIRAREC\0\1\0\0\0", 12) == 0);
  CHECK(len > 1000);
  teardown(&f);
  return 0;
}

typedef struct {
  const char *name;
  int (*fn)(void);
} test_case;

static const test_case TESTS[] = {
    {"null_out_ctx", test_null_out_ctx},
    {"null_ctx", test_null_ctx},
    {"null_sweep", test_null_sweep},
    {"null_points", test_null_points},
    {"null_pose", test_null_pose},
    {"null_out_inputs", test_null_out_inputs},
    {"nan_coordinate", test_nan_coordinate},
    {"inf_coordinate", test_inf_coordinate},
    {"nan_radar_velocity", test_nan_radar_velocity},
    {"nan_pose", test_nan_pose},
    {"nan_extrinsic", test_nan_extrinsic},
    {"row_major_pose", test_row_major_pose},
    {"zero_points", test_zero_points},
    {"zero_radar_points", test_zero_radar_points},
    {"stride_above_max", test_stride_above_max},
    {"map_bad_dtype", test_map_bad_dtype},
    {"map_bad_layout", test_map_bad_layout},
    {"map_short_data", test_map_short_data},
    {"too_many_radars", test_too_many_radars},
    {"forged_context", test_forged_context},
    {"too_many_points", test_too_many_points},
    {"too_many_radar_points", test_too_many_radar_points},
    {"stride_too_small", test_stride_too_small},
    {"radar_stride_too_small", test_radar_stride_too_small},
    {"unknown_scalar_type", test_unknown_scalar_type},
    {"non_monotonic_lidar", test_non_monotonic_lidar},
    {"duplicate_lidar", test_duplicate_lidar},
    {"non_monotonic_pose", test_non_monotonic_pose},
    {"duplicate_pose", test_duplicate_pose},
    {"non_monotonic_radar", test_non_monotonic_radar},
    {"duplicate_radar", test_duplicate_radar},
    {"sweep_not_covered_by_poses", test_sweep_not_covered_by_poses},
    {"radar_not_covered_by_poses", test_radar_not_covered_by_poses},
    {"reference_not_covered", test_reference_not_covered},
    {"no_lidar_near_reference", test_no_lidar_near_reference},
    {"map_zero_size", test_map_zero_size},
    {"map_channel_mismatch", test_map_channel_mismatch},
    {"map_failure_keeps_previous_map", test_map_failure_keeps_previous_map},
    {"malformed_json", test_malformed_json},
    {"invalid_config_value", test_invalid_config_value},
    {"missing_weights_file", test_missing_weights_file},
    {"destroyed_context", test_destroyed_context},
    {"unknown_tensor_id", test_unknown_tensor_id},
    {"timestamp_out_of_range", test_timestamp_out_of_range},
    {"run_without_model", test_run_without_model},
    {"status_strings", test_status_strings},
    {"recording_refusals", test_recording_refusals},
};

int main(int argc, char **argv) {
  size_t n = sizeof TESTS / sizeof TESTS[0];
  if (argc > 1 && strcmp(argv[1], "--list") == 0) {
    for (size_t i = 0; i < n; ++i) printf("%s\n", TESTS[i].name);
    return 0;
  }
  int failed = 0, ran = 0;
  for (size_t i = 0; i < n; ++i) {
    if (argc > 1 && strcmp(argv[1], TESTS[i].name) != 0) continue;
    ++ran;
    int rc = TESTS[i].fn();
    printf("%s %s\n", rc ? "FAIL" : "ok  ", TESTS[i].name);
    failed += rc != 0;
  }
  if (ran == 0) {
    fprintf(stderr, "no test named %s\n", argc > 1 ? argv[1] : "");
    return 2;
  }
  return failed ? 1 : 0;
}
