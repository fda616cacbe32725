/* Shared helpers for the C ABI tests. */
#ifndef LIRANET_TEST_COMMON_H
#define LIRANET_TEST_COMMON_H

#include <liranet.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CHECK(cond)                                                                    \
  do {                                                                                 \
    if (!(cond)) {                                                                     \
      fprintf(stderr, "%s:%d: check failed: %s\n  last error: %s\n", __FILE__,        \
              __LINE__, #cond, liranet_last_error());                                  \
      return 1;                                                                        \
    }                                                                                  \
  } while (0)

#define CHECK_STATUS(call, want)                                                       \
  do {                                                                                 \
    liranet_status got_ = (call);                                                      \
    if (got_ != (want)) {                                                              \
      fprintf(stderr, "%s:%d: %s returned %d (%s), want %d (%s)\n  last error: %s\n",  \
              __FILE__, __LINE__, #call, (int)got_, liranet_status_str(got_),          \
              (int)(want), liranet_status_str(want), liranet_last_error());            \
      return 1;                                                                        \
    }                                                                                  \
  } while (0)

/* A planar pose x, y, yaw as a column-major double[16]. */
static inline void pose_xy_yaw(double x, double y, double yaw, double m[16]) {
  memset(m, 0, 16 * sizeof(double));
  m[0] = cos(yaw);
  m[1] = sin(yaw);
  m[4] = -sin(yaw);
  m[5] = cos(yaw);
  m[10] = 1.0;
  m[12] = x;
  m[13] = y;
  m[15] = 1.0;
}

static inline void identity(double m[16]) { pose_xy_yaw(0, 0, 0, m); }

/* The ego drives along x at 10 m/s; poses every 10 ms over [0, seconds]. */
static inline int push_poses(liranet_context *ctx, double seconds) {
  double m[16];
  for (int i = 0; i <= (int)(seconds * 100.0 + 0.5); ++i) {
    double t = i * 0.01;
    pose_xy_yaw(10.0 * t, 0.0, 0.0, m);
    liranet_status s = liranet_push_pose(ctx, (int64_t)(i * 10000), m);
    if (s != LIRANET_STATUS_OK) {
      fprintf(stderr, "push_pose failed: %s\n", liranet_last_error());
      return 1;
    }
  }
  return 0;
}

/* A lidar sweep of n packed float[4] points on a ring of radius r in front of the ego. */
static inline float *make_ring(size_t n, float r) {
  float *p = (float *)malloc(n * 4 * sizeof(float));
  for (size_t i = 0; i < n; ++i) {
    float a = (float)i / (float)n * 6.2831853f;
    p[4 * i + 0] = r * cosf(a);
    p[4 * i + 1] = r * sinf(a);
    p[4 * i + 2] = -1.0f; /* sensor frame; the mount raises it */
    p[4 * i + 3] = 0.5f;
  }
  return p;
}

static inline liranet_lidar_sweep lidar_sweep(int64_t t, const float *pts, size_t n) {
  liranet_lidar_sweep s;
  memset(&s, 0, sizeof s);
  s.timestamp_us = t;
  pose_xy_yaw(1.0, 0.0, 0.0, s.extrinsic);
  s.extrinsic[14] = 1.8; /* roof mount at z = 1.8 m */
  s.points = pts;
  s.num_points = n;
  s.layout = liranet_lidar_layout_packed_xyzi();
  return s;
}

static inline liranet_radar_frame radar_frame(int64_t t, uint32_t id, const float *pts, size_t n) {
  liranet_radar_frame f;
  memset(&f, 0, sizeof f);
  f.timestamp_us = t;
  f.sensor_id = id;
  pose_xy_yaw(3.6, 0.0, 0.0, f.extrinsic);
  f.extrinsic[14] = 0.5;
  f.points = pts;
  f.num_points = n;
  f.layout = liranet_radar_layout_packed();
  return f;
}

#endif
