/* The log callback (issue 11, point 4): levels, the rate limit per message kind, and threads
 * (messages from several threads at once, the callback replaced while they log, and no call
 * into the old callback once liranet_set_log_callback has returned).
 * Run one case: test_log <name>; all: test_log. */
#define _POSIX_C_SOURCE 200809L
#include "test_common.h"

#include <pthread.h>
#include <stdatomic.h>

#define MAX_MSGS 4096

typedef struct {
  pthread_mutex_t mu;
  int n;
  uint32_t level[MAX_MSGS];
  char text[MAX_MSGS][256];
} collector;

static void collect(void *user_data, uint32_t level, const char *message) {
  collector *c = (collector *)user_data;
  pthread_mutex_lock(&c->mu);
  if (c->n < MAX_MSGS) {
    c->level[c->n] = level;
    snprintf(c->text[c->n], sizeof c->text[c->n], "%s", message);
    c->n++;
  }
  pthread_mutex_unlock(&c->mu);
}

/* Messages containing `needle`; the level of the last one into *level. */
static int count(collector *c, const char *needle, uint32_t *level) {
  int k = 0;
  pthread_mutex_lock(&c->mu);
  for (int i = 0; i < c->n; ++i) {
    if (strstr(c->text[i], needle)) {
      ++k;
      if (level) *level = c->level[i];
    }
  }
  pthread_mutex_unlock(&c->mu);
  return k;
}

static collector *new_collector(void) {
  collector *c = (collector *)calloc(1, sizeof *c);
  pthread_mutex_init(&c->mu, NULL);
  return c;
}

static void free_collector(collector *c) {
  pthread_mutex_destroy(&c->mu);
  free(c);
}

static void sleep_ms(long ms) {
  struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
  nanosleep(&ts, NULL);
}

static int test_levels(void) {
  collector *c = new_collector();
  /* Default: no callback, nothing logged (and nothing to crash on). */
  liranet_context *ctx;
  CHECK_STATUS(liranet_context_create(NULL, NULL, &ctx), LIRANET_STATUS_OK);
  CHECK_STATUS(liranet_set_log_rate_limit(0, 0), LIRANET_STATUS_OK);
  CHECK_STATUS(liranet_set_log_callback(collect, c), LIRANET_STATUS_OK);
  CHECK_STATUS(liranet_set_log_level(LIRANET_LOG_WARN), LIRANET_STATUS_OK);
  CHECK(push_poses(ctx, 1.0) == 0);
  double m[16];
  identity(m);
  /* A refused frame is a warning: out of order, or dropped. */
  CHECK_STATUS(liranet_push_pose(ctx, 5000, m), LIRANET_STATUS_NON_MONOTONIC_TIMESTAMP);
  uint32_t lv = 0;
  CHECK(count(c, "liranet_push_pose: frame out of order, dropped (non-monotonic timestamp): non-monotonic timestamp: pose at 5000", &lv) == 1);
  CHECK(lv == LIRANET_LOG_WARN);
  m[13] = NAN;
  CHECK_STATUS(liranet_push_pose(ctx, 2000000, m), LIRANET_STATUS_NON_FINITE);
  CHECK(count(c, "liranet_push_pose: frame dropped (non-finite value)", &lv) == 1 && lv == LIRANET_LOG_WARN);
  /* Another failure is an error. */
  liranet_inputs *in = NULL;
  CHECK_STATUS(liranet_compute_inputs(ctx, 500000, &in), LIRANET_STATUS_NO_DATA);
  CHECK(count(c, "liranet_compute_inputs: failed (no data)", &lv) == 1 && lv == LIRANET_LOG_ERROR);
  /* A degraded run is a warning (no radar, no map, lidar slots missing). */
  float *ring = make_ring(100, 10.0f);
  liranet_lidar_sweep s = lidar_sweep(500000, ring, 100);
  CHECK_STATUS(liranet_push_lidar(ctx, &s), LIRANET_STATUS_OK);
  CHECK_STATUS(liranet_compute_inputs(ctx, 500000, &in), LIRANET_STATUS_OK);
  liranet_inputs_destroy(in);
  CHECK(count(c, "degraded inputs at 500000 µs: no radar, lidar slots missing, no map", &lv) == 1 && lv == LIRANET_LOG_WARN);
  /* A frame at or before a reference time already computed arrived late. */
  float det[5] = {20.0f, 1.0f, 0.0f, 5.0f, 1.0f};
  liranet_radar_frame r = radar_frame(480000, 2, det, 1);
  CHECK_STATUS(liranet_push_radar(ctx, &r), LIRANET_STATUS_OK);
  CHECK(count(c, "late frame: radar frame from sensor 2 at 480000 µs arrived after a run at 500000 µs", &lv) == 1 && lv == LIRANET_LOG_WARN);
  /* Info and debug are below the warn level: context lifecycle is not logged now... */
  liranet_context *other;
  CHECK_STATUS(liranet_context_create(NULL, NULL, &other), LIRANET_STATUS_OK);
  CHECK(count(c, "created", NULL) == 0);
  liranet_context_destroy(other);
  /* ...but is at the info level, and per-run details only at debug (run needs a model: none). */
  CHECK_STATUS(liranet_set_log_level(LIRANET_LOG_INFO), LIRANET_STATUS_OK);
  CHECK_STATUS(liranet_context_create(NULL, NULL, &other), LIRANET_STATUS_OK);
  CHECK(count(c, "created (config \"compact\")", &lv) == 1 && lv == LIRANET_LOG_INFO);
  CHECK_STATUS(liranet_context_destroy(other), LIRANET_STATUS_OK);
  CHECK(count(c, "destroyed", &lv) == 1 && lv == LIRANET_LOG_INFO);
  /* Only errors. */
  CHECK_STATUS(liranet_set_log_level(LIRANET_LOG_ERROR), LIRANET_STATUS_OK);
  CHECK_STATUS(liranet_push_pose(ctx, 5000, m), LIRANET_STATUS_NON_FINITE);
  CHECK(count(c, "frame dropped (non-finite value)", NULL) == 1);
  /* Unknown levels are refused and change nothing. */
  CHECK_STATUS(liranet_set_log_level(0), LIRANET_STATUS_INVALID_ARGUMENT);
  CHECK_STATUS(liranet_set_log_level(LIRANET_LOG_DEBUG + 1), LIRANET_STATUS_INVALID_ARGUMENT);
  CHECK(strstr(liranet_last_error(), "unknown level 5") != NULL);
  CHECK_STATUS(liranet_push_pose(ctx, 5000, m), LIRANET_STATUS_NON_FINITE);
  CHECK(count(c, "frame dropped (non-finite value)", NULL) == 1);
  /* Removed: nothing more arrives. */
  CHECK_STATUS(liranet_set_log_level(LIRANET_LOG_DEBUG), LIRANET_STATUS_OK);
  CHECK_STATUS(liranet_set_log_callback(NULL, NULL), LIRANET_STATUS_OK);
  int before = c->n;
  CHECK_STATUS(liranet_push_pose(ctx, 5000, m), LIRANET_STATUS_NON_FINITE);
  CHECK(c->n == before);
  liranet_context_destroy(ctx);
  free(ring);
  free_collector(c);
  CHECK_STATUS(liranet_set_log_level(LIRANET_LOG_INFO), LIRANET_STATUS_OK);
  return 0;
}

static int test_rate_limit(void) {
  collector *c = new_collector();
  liranet_context *ctx;
  CHECK_STATUS(liranet_context_create(NULL, NULL, &ctx), LIRANET_STATUS_OK);
  CHECK(push_poses(ctx, 1.0) == 0);
  CHECK_STATUS(liranet_set_log_rate_limit(3, 0), LIRANET_STATUS_INVALID_ARGUMENT);
  CHECK_STATUS(liranet_set_log_rate_limit(3, 400), LIRANET_STATUS_OK);
  CHECK_STATUS(liranet_set_log_callback(collect, c), LIRANET_STATUS_OK);
  double m[16];
  identity(m);
  /* A broken pose source: 50 duplicates; and 50 out-of-order lidar sweeps, another kind. */
  for (int i = 0; i < 50; ++i) CHECK_STATUS(liranet_push_pose(ctx, 1000000, m), LIRANET_STATUS_DUPLICATE_TIMESTAMP);
  float *ring = make_ring(10, 10.0f);
  liranet_lidar_sweep s = lidar_sweep(500000, ring, 10);
  CHECK_STATUS(liranet_push_lidar(ctx, &s), LIRANET_STATUS_OK);
  for (int i = 0; i < 50; ++i) {
    s.timestamp_us = 400000 + i;
    CHECK_STATUS(liranet_push_lidar(ctx, &s), LIRANET_STATUS_NON_MONOTONIC_TIMESTAMP);
  }
  CHECK(count(c, "liranet_push_pose: frame out of order", NULL) == 3);
  CHECK(count(c, "liranet_push_lidar: frame out of order", NULL) == 3);
  CHECK(count(c, "suppressed", NULL) == 0);
  /* The next window lets one through and says how many were held back. */
  sleep_ms(450);
  CHECK_STATUS(liranet_push_pose(ctx, 1000000, m), LIRANET_STATUS_DUPLICATE_TIMESTAMP);
  CHECK(count(c, "liranet_push_pose: frame out of order", NULL) == 4);
  CHECK(count(c, "(47 similar message(s) suppressed)", NULL) == 1);
  /* No limit. */
  CHECK_STATUS(liranet_set_log_rate_limit(0, 0), LIRANET_STATUS_OK);
  for (int i = 0; i < 50; ++i) CHECK_STATUS(liranet_push_pose(ctx, 1000000, m), LIRANET_STATUS_DUPLICATE_TIMESTAMP);
  CHECK(count(c, "liranet_push_pose: frame out of order", NULL) == 54);
  CHECK_STATUS(liranet_set_log_callback(NULL, NULL), LIRANET_STATUS_OK);
  CHECK_STATUS(liranet_set_log_rate_limit(LIRANET_LOG_DEFAULT_BURST, LIRANET_LOG_DEFAULT_WINDOW_MS), LIRANET_STATUS_OK);
  liranet_context_destroy(ctx);
  free(ring);
  free_collector(c);
  return 0;
}

/* ---- threads ------------------------------------------------------------------------------ */

#define WORKERS 4
static liranet_context *shared_ctx;
static atomic_int stop_workers;
static atomic_int inside; /* threads inside the slow callback now */
static atomic_int calls_total;
static atomic_int bad_user_data;
static atomic_int live_tag[2]; /* 1 while the user_data tag k may be called */
static int tags[2] = {0, 1};

static void slow_callback(void *user_data, uint32_t level, const char *message) {
  (void)level;
  atomic_fetch_add(&inside, 1);
  int k = *(int *)user_data;
  if (k < 0 || k > 1 || !atomic_load(&live_tag[k])) atomic_fetch_add(&bad_user_data, 1);
  if (strstr(message, "frame out of order") == NULL) atomic_fetch_add(&bad_user_data, 1);
  atomic_fetch_add(&calls_total, 1);
  struct timespec ts = {0, 200000};
  nanosleep(&ts, NULL);
  atomic_fetch_sub(&inside, 1);
}

static void *worker(void *arg) {
  (void)arg;
  double m[16];
  identity(m);
  while (!atomic_load(&stop_workers)) {
    /* Always refused: an old duplicate pose. */
    liranet_push_pose(shared_ctx, 0, m);
  }
  return NULL;
}

static int test_threads(void) {
  CHECK_STATUS(liranet_context_create(NULL, NULL, &shared_ctx), LIRANET_STATUS_OK);
  CHECK(push_poses(shared_ctx, 0.1) == 0);
  CHECK_STATUS(liranet_set_log_rate_limit(0, 0), LIRANET_STATUS_OK);
  pthread_t th[WORKERS];
  for (int i = 0; i < WORKERS; ++i) pthread_create(&th[i], NULL, worker, NULL);
  /* Swap the callback between two user_data tags while the workers log; once a swap returns,
   * the old tag must never be seen again (the swap waits for calls in flight). */
  int rounds = 0, overlap = 0;
  for (; rounds < 200; ++rounds) {
    int k = rounds % 2;
    atomic_store(&live_tag[k], 1);
    CHECK_STATUS(liranet_set_log_callback(slow_callback, &tags[k]), LIRANET_STATUS_OK);
    atomic_store(&live_tag[1 - k], 0); /* the previous tag is retired */
    sleep_ms(1);
    if (atomic_load(&inside) > 1) ++overlap;
  }
  CHECK_STATUS(liranet_set_log_callback(NULL, NULL), LIRANET_STATUS_OK);
  CHECK(atomic_load(&inside) == 0);
  atomic_store(&live_tag[0], 0);
  atomic_store(&live_tag[1], 0);
  int after = atomic_load(&calls_total);
  sleep_ms(20);
  CHECK(atomic_load(&calls_total) == after); /* nothing after removal */
  atomic_store(&stop_workers, 1);
  for (int i = 0; i < WORKERS; ++i) pthread_join(th[i], NULL);
  CHECK(atomic_load(&bad_user_data) == 0);
  CHECK(after > 0);
  CHECK(overlap > 0); /* the callback ran on several threads at once */
  CHECK_STATUS(liranet_set_log_rate_limit(LIRANET_LOG_DEFAULT_BURST, LIRANET_LOG_DEFAULT_WINDOW_MS), LIRANET_STATUS_OK);
  liranet_context_destroy(shared_ctx);
  printf("     %d callbacks from %d threads over %d swaps\n", after, WORKERS, rounds);
  return 0;
}

typedef struct {
  const char *name;
  int (*fn)(void);
} test_case;

static const test_case TESTS[] = {
    {"levels", test_levels},
    {"rate_limit", test_rate_limit},
    {"threads", test_threads},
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
  if (ran == 0) {
    fprintf(stderr, "no test named %s\n", argc > 1 ? argv[1] : "");
    return 2;
  }
  return failed ? 1 : 0;
}
