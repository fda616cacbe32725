/* Thread safety: a pose thread, a lidar thread and two radar threads push into one context while
 * a reader thread computes inputs, as sensor driver callbacks do. Checks that every call returns
 * a legitimate status, that nothing is lost (the final inputs see every sensor), and that a
 * context destroyed while a reader is running is answered with LIRANET_STATUS_INVALID_CONTEXT. */
#define _POSIX_C_SOURCE 200809L
#include "test_common.h"

#include <pthread.h>
#include <stdatomic.h>

#define SECONDS 3.0
static liranet_context *ctx;
static atomic_llong pose_until; /* newest pose timestamp pushed */
static atomic_int failures;
static atomic_int done_writers;
static atomic_llong lidar_pushed; /* newest lidar sweep accepted */
static atomic_llong sensor_at[3]; /* progress of the lidar and the two radar threads */

/* Real pose streams run at wall-clock pace; here the pose thread only keeps at most 0.5 s ahead
 * of the slowest sensor thread, so no frame falls out of the pose history's retention window. */
static void wait_sensors(int64_t t) {
  for (;;) {
    int64_t slowest = INT64_MAX;
    for (int k = 0; k < 3; ++k) {
      int64_t v = atomic_load(&sensor_at[k]);
      if (v < slowest) slowest = v;
    }
    if (slowest >= t - 500000) return;
    struct timespec ts = {0, 100000};
    nanosleep(&ts, NULL);
  }
}

static void wait_pose(int64_t t) {
  while (atomic_load(&pose_until) < t) {
    struct timespec ts = {0, 100000};
    nanosleep(&ts, NULL);
  }
}

static void *pose_thread(void *arg) {
  (void)arg;
  double m[16];
  for (int i = 0; i <= (int)(SECONDS * 100); ++i) {
    pose_xy_yaw(10.0 * i * 0.01, 0.0, 0.0, m);
    wait_sensors((int64_t)i * 10000);
    if (liranet_push_pose(ctx, (int64_t)i * 10000, m) != LIRANET_STATUS_OK) atomic_fetch_add(&failures, 1);
    atomic_store(&pose_until, (int64_t)i * 10000);
  }
  atomic_fetch_add(&done_writers, 1);
  return NULL;
}

static void *lidar_thread(void *arg) {
  (void)arg;
  float *ring = make_ring(20000, 15.0f);
  for (int i = 0; i < (int)(SECONDS * 20); ++i) {
    int64_t t = (int64_t)i * 50000 + 1234;
    wait_pose(t);
    atomic_store(&sensor_at[0], t);
    liranet_lidar_sweep s = lidar_sweep(t, ring, 20000);
    liranet_status ps = liranet_push_lidar(ctx, &s);
    if (ps == LIRANET_STATUS_OK) atomic_store(&lidar_pushed, t);
    if (ps != LIRANET_STATUS_OK) { fprintf(stderr, "lidar: %s\n", liranet_last_error()); atomic_fetch_add(&failures, 1); }
  }
  free(ring);
  atomic_store(&sensor_at[0], INT64_MAX);
  atomic_fetch_add(&done_writers, 1);
  return NULL;
}

static void *radar_thread(void *arg) {
  uint32_t id = (uint32_t)(size_t)arg;
  float det[3 * 5];
  for (int k = 0; k < 3; ++k) {
    det[5 * k + 0] = 20.0f + (float)k;
    det[5 * k + 1] = (float)id;
    det[5 * k + 2] = 0.0f;
    det[5 * k + 3] = 10.0f;
    det[5 * k + 4] = -10.0f; /* static target seen from an ego at 10 m/s */
  }
  for (int i = 0; i < (int)(SECONDS * 13); ++i) {
    int64_t t = (int64_t)i * 76923 + 5000 * (int64_t)id;
    wait_pose(t);
    atomic_store(&sensor_at[id], t);
    liranet_radar_frame f = radar_frame(t, id, det, 3);
    if (liranet_push_radar(ctx, &f) != LIRANET_STATUS_OK) { fprintf(stderr, "radar: %s\n", liranet_last_error()); atomic_fetch_add(&failures, 1); }
  }
  atomic_store(&sensor_at[id], INT64_MAX);
  atomic_fetch_add(&done_writers, 1);
  return NULL;
}

static atomic_int reads_ok;

static void *reader_thread(void *arg) {
  (void)arg;
  while (atomic_load(&done_writers) < 4) {
    int64_t t = atomic_load(&lidar_pushed);
    if (t < 0) continue;
    liranet_inputs *in = NULL;
    liranet_status s = liranet_compute_inputs(ctx, t, &in);
    if (s == LIRANET_STATUS_OK) {
      liranet_inputs_info info;
      liranet_inputs_get_info(in, &info);
      if (info.lidar_points_in_grid[0] != 20000) { fprintf(stderr, "reader: %llu points in grid\n", (unsigned long long)info.lidar_points_in_grid[0]); atomic_fetch_add(&failures, 1); }
      liranet_inputs_destroy(in);
      atomic_fetch_add(&reads_ok, 1);
    } else {
      fprintf(stderr, "reader: unexpected %s: %s\n", liranet_status_str(s), liranet_last_error());
      atomic_fetch_add(&failures, 1);
    }
  }
  return NULL;
}

static void *destroy_race_reader(void *arg) {
  liranet_context *c = (liranet_context *)arg;
  for (int i = 0; i < 200; ++i) {
    liranet_inputs *in = NULL;
    liranet_status s = liranet_compute_inputs(c, 59 * 50000 + 1234, &in);
    if (s == LIRANET_STATUS_OK) {
      liranet_inputs_destroy(in);
    } else if (s != LIRANET_STATUS_INVALID_CONTEXT) {
      atomic_fetch_add(&failures, 1);
    }
  }
  return NULL;
}

int main(void) {
  CHECK_STATUS(liranet_context_create(NULL, NULL, &ctx), LIRANET_STATUS_OK);
  atomic_store(&pose_until, -1);
  atomic_store(&lidar_pushed, -1);
  pthread_t th[5];
  pthread_create(&th[0], NULL, pose_thread, NULL);
  pthread_create(&th[1], NULL, lidar_thread, NULL);
  pthread_create(&th[2], NULL, radar_thread, (void *)(size_t)1);
  pthread_create(&th[3], NULL, radar_thread, (void *)(size_t)2);
  pthread_create(&th[4], NULL, reader_thread, NULL);
  for (int i = 0; i < 5; ++i) pthread_join(th[i], NULL);
  CHECK(atomic_load(&failures) == 0);
  CHECK(atomic_load(&reads_ok) > 0);
  /* Nothing lost: the last reference time sees 5 lidar sweeps and both radars. */
  liranet_inputs *in = NULL;
  CHECK_STATUS(liranet_compute_inputs(ctx, 59 * 50000 + 1234, &in), LIRANET_STATUS_OK);
  liranet_inputs_info info;
  CHECK_STATUS(liranet_inputs_get_info(in, &info), LIRANET_STATUS_OK);
  CHECK(info.lidar_sweeps_present == 5);
  CHECK(info.radar_sensors == 2);
  uint64_t total = 0;
  for (uint32_t m = 0; m < info.radar_sweeps; ++m) total += info.radar_points_per_sweep[m];
  /* 0.5 s of history at 13 Hz from 2 radars with 3 detections each: 6 or 7 frames per radar. */
  CHECK(total >= 2 * 6 * 3 && total <= 2 * 7 * 3);
  /* The static target compensates to ~0 m/s. */
  liranet_tensor pts;
  CHECK_STATUS(liranet_inputs_get_tensor(in, LIRANET_TENSOR_RADAR_POINTS, &pts), LIRANET_STATUS_OK);
  const float *p = (const float *)pts.data;
  for (uint64_t i = 0; i < pts.shape[0]; ++i) {
    float v = sqrtf(p[5 * i + 3] * p[5 * i + 3] + p[5 * i + 4] * p[5 * i + 4]);
    if (v > 0.3f) {
      fprintf(stderr, "static detection %llu compensated to %f m/s\n", (unsigned long long)i, v);
      return 1;
    }
  }
  liranet_inputs_destroy(in);

  /* Destroy while other threads are computing: they get OK or INVALID_CONTEXT, never a crash. */
  pthread_t r[2];
  pthread_create(&r[0], NULL, destroy_race_reader, ctx);
  pthread_create(&r[1], NULL, destroy_race_reader, ctx);
  struct timespec ts = {0, 2000000};
  nanosleep(&ts, NULL);
  CHECK_STATUS(liranet_context_destroy(ctx), LIRANET_STATUS_OK);
  pthread_join(r[0], NULL);
  pthread_join(r[1], NULL);
  CHECK(atomic_load(&failures) == 0);
  printf("ok   threads (%d concurrent input reads)\n", atomic_load(&reads_ok));
  return 0;
}
