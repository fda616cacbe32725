/* The flight recorder through the C ABI (issue 11, points 1 and 2).
 *
 *   test_recording replay    SCENE_DIR WEIGHTS LIRANET_CLI SCRATCH_DIR
 *     A simulated scene is pushed from three threads (poses; lidar; the five radars) while a
 *     planner thread calls liranet_run at 10 Hz, with a recording on. The planner builds the
 *     canonical bytes of every result itself, from liranet_result_get_object / _get_mode (the
 *     layout docs/RECORDING.md specifies). Then `liranet replay --recording … --out-bin … --verify`
 *     re-runs the recording in a fresh pipeline: its exit status says every replayed result equals
 *     the recorded one, and its binary output must equal the planner's bytes, byte for byte.
 *
 *   test_recording truncated SCENE_DIR WEIGHTS LIRANET_CLI SCRATCH_DIR
 *     A recording of the first seconds of the scene is cut at 1000 pseudo-random offsets after its
 *     header (the file truncated in place, longest cut first). The test finds the record
 *     boundaries itself from the framing (u32 length | body | u32 CRC) and each cut must replay
 *     (`liranet replay --no-model`) without error to exactly the records wholly before the cut,
 *     reported as truncated. Cuts inside the header must fail cleanly (exit status 2, a message).
 *
 * Little-endian hosts (the canonical encoding is little-endian; the test writes native values).
 */
#define _POSIX_C_SOURCE 200809L
#include "scene_reader.h"
#include "test_common.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define MAX_EVENTS 65536
#define MAX_RUNS 256

typedef struct {
  unsigned char *p;
  size_t n, cap;
} bytes;

static void put(bytes *b, const void *x, size_t n) {
  if (b->n + n > b->cap) {
    b->cap = (b->n + n) * 2;
    b->p = (unsigned char *)realloc(b->p, b->cap);
  }
  memcpy(b->p + b->n, x, n);
  b->n += n;
}

/* The canonical encoding of one run's outcome, built from the C accessors. */
static int encode(bytes *b, int64_t t, liranet_status st, const liranet_result *res) {
  put(b, &t, 8);
  if (st != LIRANET_STATUS_OK) {
    uint8_t zero = 0;
    const char *m = liranet_last_error();
    uint32_t len = (uint32_t)strlen(m);
    put(b, &zero, 1);
    put(b, &len, 4);
    put(b, m, len);
    return 0;
  }
  uint8_t one = 1;
  uint32_t n = (uint32_t)liranet_result_num_objects(res);
  put(b, &one, 1);
  put(b, &n, 4);
  for (uint32_t i = 0; i < n; ++i) {
    liranet_object o;
    CHECK_STATUS(liranet_result_get_object(res, i, &o), LIRANET_STATUS_OK);
    double f[6] = {o.x, o.y, o.yaw, o.length, o.width, o.score};
    put(b, f, sizeof f);
    put(b, &o.class_id, 4);
    put(b, &o.num_modes, 4);
    for (uint32_t m = 0; m < o.num_modes; ++m) {
      liranet_waypoint wp[64];
      double p = 0.0;
      size_t nw = 0;
      CHECK_STATUS(liranet_result_get_mode(res, i, m, &p, wp, 64, &nw), LIRANET_STATUS_OK);
      uint32_t nw32 = (uint32_t)nw;
      put(b, &p, 8);
      put(b, &nw32, 4);
      for (size_t k = 0; k < nw; ++k) {
        double w[5] = {wp[k].t, wp[k].x, wp[k].y, wp[k].sigma_x, wp[k].sigma_y};
        put(b, w, sizeof w);
      }
    }
  }
  return 0;
}

static unsigned char *read_file(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  unsigned char *buf = (unsigned char *)malloc(n > 0 ? (size_t)n : 1);
  if (n > 0 && fread(buf, 1, (size_t)n, f) != (size_t)n) {
    free(buf);
    buf = NULL;
  }
  fclose(f);
  *len = buf ? (size_t)n : 0;
  return buf;
}

/* Runs a shell command; its exit status (or -1). */
static int run_cmd(const char *cmd) {
  int s = system(cmd);
  return s == -1 ? -1 : (WIFEXITED(s) ? WEXITSTATUS(s) : -1);
}

static void pause_briefly(void) {
  struct timespec ts = {0, 100000};
  nanosleep(&ts, NULL);
}

/* ---- replay: several pushing threads, a planner, a bit-exact replay ---------------------- */

static scene_event events[MAX_EVENTS];
static size_t n_events;
static liranet_context *g_ctx;
static _Atomic int64_t pose_done = INT64_MIN, lidar_next = INT64_MIN, radar_next = INT64_MIN, planner_next = INT64_MIN;
static _Atomic int push_failures;
static int64_t run_times[MAX_RUNS];
static size_t n_runs;
static bytes planner_bytes;
static size_t runs_with_objects;

static int64_t min64(int64_t a, int64_t b) { return a < b ? a : b; }

/* LIRANET_TEST_RUN_EVERY=K (scripts/valgrind.sh, where a run costs ~50x more): the planner runs
 * at every K-th 10 Hz tick only; every frame is still pushed and recorded. */
static size_t run_every(void) {
  const char *e = getenv("LIRANET_TEST_RUN_EVERY");
  return e && atoi(e) > 0 ? (size_t)atoi(e) : 1;
}

static void *pose_thread(void *arg) {
  (void)arg;
  for (size_t i = 0; i < n_events; ++i) {
    if (events[i].kind != 1) continue;
    /* Stay at most 0.2 s ahead of the sensor threads (the pose history is bounded). */
    while (min64(atomic_load(&lidar_next), atomic_load(&radar_next)) < events[i].t - 200000) pause_briefly();
    if (scene_push(g_ctx, &events[i]) != LIRANET_STATUS_OK) {
      fprintf(stderr, "pose push failed: %s\n", liranet_last_error());
      atomic_fetch_add(&push_failures, 1);
    }
    atomic_store(&pose_done, events[i].t);
  }
  atomic_store(&pose_done, INT64_MAX);
  return NULL;
}

static void *sensor_thread(void *arg) {
  unsigned char kind = *(const unsigned char *)arg;
  _Atomic int64_t *next = kind == 2 ? &lidar_next : &radar_next;
  for (size_t i = 0; i < n_events; ++i) {
    if (events[i].kind != kind) continue;
    atomic_store(next, events[i].t);
    /* A frame needs the ego pose at its time; and stay within 0.3 s of the planner. */
    while (atomic_load(&pose_done) < events[i].t || events[i].t - 300000 > atomic_load(&planner_next)) pause_briefly();
    if (scene_push(g_ctx, &events[i]) != LIRANET_STATUS_OK) {
      fprintf(stderr, "sensor push failed: %s\n", liranet_last_error());
      atomic_fetch_add(&push_failures, 1);
    }
  }
  atomic_store(next, INT64_MAX);
  return NULL;
}

static void *planner_thread(void *arg) {
  int *rc = (int *)arg;
  for (size_t r = 0; r < n_runs; ++r) {
    int64_t t = run_times[r];
    atomic_store(&planner_next, t);
    while (atomic_load(&lidar_next) <= t || atomic_load(&pose_done) < t) pause_briefly();
    liranet_result *res = NULL;
    liranet_status st = liranet_run(g_ctx, t, &res);
    if (encode(&planner_bytes, t, st, res) != 0) *rc = 1;
    if (st == LIRANET_STATUS_OK && liranet_result_num_objects(res) > 0) ++runs_with_objects;
    liranet_result_destroy(res);
  }
  atomic_store(&planner_next, INT64_MAX);
  return NULL;
}

static int load_events(scene_file *sc, double seconds) {
  scene_event e;
  int r;
  int64_t first = INT64_MIN;
  size_t sweeps = 0;
  n_events = 0;
  n_runs = 0;
  while ((r = scene_next(sc, &e)) == 1) {
    if (first == INT64_MIN) first = e.t;
    if ((double)(e.t - first) > seconds * 1e6) break;
    CHECK(n_events < MAX_EVENTS);
    events[n_events++] = e;
    if (e.kind == 2) {
      static int64_t first_lidar = INT64_MIN;
      if (first_lidar == INT64_MIN) first_lidar = e.t;
      /* 10 Hz runs once 0.5 s of lidar history exist. */
      if (e.t - first_lidar >= 500000 && ++sweeps % (2 * run_every()) == 0 && n_runs < MAX_RUNS) run_times[n_runs++] = e.t;
    }
  }
  CHECK(r >= 0);
  return 0;
}

static int test_replay(const char *scene, const char *weights, const char *cli, const char *scratch) {
  scene_file sc;
  CHECK(scene_open(&sc, scene) == 0);
  CHECK(load_events(&sc, 1e9) == 0);
  CHECK(n_runs * run_every() >= 10);
  CHECK_STATUS(liranet_context_create(NULL, weights, &g_ctx), LIRANET_STATUS_OK);
  char rec[4096], bin[4096], json[4096], cmd[16384];
  snprintf(rec, sizeof rec, "%s/replay.lrec", scratch);
  snprintf(bin, sizeof bin, "%s/replay.bin", scratch);
  snprintf(json, sizeof json, "%s/replay.json", scratch);
  /* The map is set before the recording starts: it reaches the recording through the state
   * snapshot, as anything held when a recording starts does. */
  liranet_map_raster map = scene_map(&sc);
  CHECK_STATUS(liranet_set_map(g_ctx, &map), LIRANET_STATUS_OK);
  CHECK_STATUS(liranet_context_start_recording(g_ctx, rec), LIRANET_STATUS_OK);
  CHECK_STATUS(liranet_context_start_recording(g_ctx, rec), LIRANET_STATUS_RECORDING);
  pthread_t th[4];
  unsigned char lidar_kind = 2, radar_kind = 3;
  int planner_rc = 0;
  CHECK(pthread_create(&th[0], NULL, pose_thread, NULL) == 0);
  CHECK(pthread_create(&th[1], NULL, sensor_thread, &lidar_kind) == 0);
  CHECK(pthread_create(&th[2], NULL, sensor_thread, &radar_kind) == 0);
  CHECK(pthread_create(&th[3], NULL, planner_thread, &planner_rc) == 0);
  for (int i = 0; i < 4; ++i) pthread_join(th[i], NULL);
  CHECK(planner_rc == 0);
  CHECK(atomic_load(&push_failures) == 0);
  CHECK_STATUS(liranet_context_stop_recording(g_ctx), LIRANET_STATUS_OK);
  CHECK_STATUS(liranet_context_stop_recording(g_ctx), LIRANET_STATUS_OK); /* a no-op */
  CHECK_STATUS(liranet_context_destroy(g_ctx), LIRANET_STATUS_OK);
  printf("recorded %zu runs (%zu with objects) from 3 pushing threads and a planner: %zu canonical result bytes\n", n_runs,
         runs_with_objects, planner_bytes.n);
  CHECK(runs_with_objects * 2 >= n_runs);

  snprintf(cmd, sizeof cmd, "\"%s\" replay --recording \"%s\" --model \"%s\" --out \"%s\" --out-bin \"%s\" --verify", cli, rec, weights, json, bin);
  int rc = run_cmd(cmd);
  CHECK(rc == 0);
  size_t len = 0;
  unsigned char *replayed = read_file(bin, &len);
  CHECK(replayed != NULL);
  printf("replayed: %zu bytes; the planner's: %zu bytes\n", len, planner_bytes.n);
  CHECK(len == planner_bytes.n);
  CHECK(memcmp(replayed, planner_bytes.p, len) == 0);
  free(replayed);
  free(planner_bytes.p);
  scene_close(&sc);
  printf("every replayed result is identical, byte for byte, to what the planner read\n");
  return 0;
}

/* ---- truncated: 1000 cuts ------------------------------------------------------------------ */

static uint64_t rng_state = 0x9e3779b97f4a7c15ull;
static uint64_t next_rand(void) {
  rng_state ^= rng_state << 13;
  rng_state ^= rng_state >> 7;
  rng_state ^= rng_state << 17;
  return rng_state;
}

static int cmp_desc(const void *a, const void *b) {
  uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
  return (x < y) - (x > y);
}

static int test_truncated(const char *scene, const char *weights, const char *cli, const char *scratch) {
  scene_file sc;
  CHECK(scene_open(&sc, scene) == 0);
  CHECK(load_events(&sc, 1.5) == 0);
  liranet_context *ctx = NULL;
  CHECK_STATUS(liranet_context_create(NULL, weights, &ctx), LIRANET_STATUS_OK);
  char rec[4096], cut[4096], json[4096], cmd[16384];
  snprintf(rec, sizeof rec, "%s/truncated.lrec", scratch);
  snprintf(cut, sizeof cut, "%s/cut.lrec", scratch);
  snprintf(json, sizeof json, "%s/cut.json", scratch);
  CHECK_STATUS(liranet_context_start_recording(ctx, rec), LIRANET_STATUS_OK);
  liranet_map_raster map = scene_map(&sc);
  CHECK_STATUS(liranet_set_map(ctx, &map), LIRANET_STATUS_OK);
  size_t r = 0;
  for (size_t i = 0; i < n_events; ++i) {
    CHECK_STATUS(scene_push(ctx, &events[i]), LIRANET_STATUS_OK);
    if (r < n_runs && events[i].kind == 2 && events[i].t == run_times[r]) {
      liranet_result *res = NULL;
      CHECK_STATUS(liranet_run(ctx, run_times[r++], &res), LIRANET_STATUS_OK);
      liranet_result_destroy(res);
    }
  }
  CHECK(r * run_every() >= 3);
  CHECK_STATUS(liranet_context_destroy(ctx), LIRANET_STATUS_OK); /* stops the recording */
  scene_close(&sc);

  size_t len = 0;
  unsigned char *file = read_file(rec, &len);
  CHECK(file != NULL && len > 12 && memcmp(file, "LIRAREC", 8) == 0);
  /* Record boundaries from the framing alone. */
  static uint64_t ends[MAX_EVENTS * 2];
  size_t n_ends = 0, pos = 12;
  while (pos + 4 <= len) {
    uint32_t n;
    memcpy(&n, file + pos, 4);
    size_t end = pos + 4 + (size_t)n + 4;
    if (end > len) break;
    CHECK(n_ends < sizeof ends / sizeof ends[0]);
    ends[n_ends++] = end;
    pos = end;
  }
  CHECK(pos == len && n_ends > 10);
  printf("recording: %zu bytes, %zu records (header and end included)\n", len, n_ends);

  /* 1000 cuts after the header, in decreasing order so that each is a truncate in place. */
  static uint64_t offsets[1000];
  for (int i = 0; i < 1000; ++i) offsets[i] = ends[0] + next_rand() % (len - ends[0]);
  qsort(offsets, 1000, sizeof offsets[0], cmp_desc);
  FILE *f = fopen(cut, "wb");
  CHECK(f && fwrite(file, 1, len, f) == len);
  fclose(f);
  size_t checked = 0;
  for (int i = 0; i < 1000; ++i) {
    CHECK(truncate(cut, (off_t)offsets[i]) == 0);
    size_t whole = 0;
    while (whole < n_ends && ends[whole] <= offsets[i]) ++whole;
    snprintf(cmd, sizeof cmd, "\"%s\" replay --recording \"%s\" --no-model --out \"%s\" > /dev/null", cli, cut, json);
    int rc = run_cmd(cmd);
    if (rc != 0) {
      fprintf(stderr, "cut at %llu: replay exited with %d\n", (unsigned long long)offsets[i], rc);
      return 1;
    }
    size_t jl = 0;
    unsigned char *j = read_file(json, &jl);
    CHECK(j != NULL);
    j = (unsigned char *)realloc(j, jl + 1);
    j[jl] = 0;
    const char *rp = strstr((const char *)j, "\"records\": ");
    CHECK(rp != NULL);
    unsigned long long got = strtoull(rp + 11, NULL, 10);
    if (got != whole || strstr((const char *)j, "\"kind\": \"truncated\"") == NULL) {
      fprintf(stderr, "cut at %llu: replay read %llu records, %zu are whole\n%s\n", (unsigned long long)offsets[i], got, whole, (const char *)j);
      free(j);
      return 1;
    }
    free(j);
    ++checked;
  }
  /* Cuts inside the preamble or the header: a clean refusal, never a crash. */
  uint64_t inside[3] = {5, 12 + 3, ends[0] - 1};
  for (int i = 0; i < 3; ++i) {
    f = fopen(cut, "wb");
    CHECK(f && fwrite(file, 1, (size_t)inside[i], f) == inside[i]);
    fclose(f);
    snprintf(cmd, sizeof cmd, "\"%s\" replay --recording \"%s\" --no-model 2> /dev/null", cli, cut);
    CHECK(run_cmd(cmd) == 2);
  }
  free(file);
  printf("%zu cuts replayed to their last whole record; 3 cuts inside the header refused cleanly\n", checked);
  return 0;
}

int main(int argc, char **argv) {
  if (argc != 6) {
    fprintf(stderr, "usage: %s replay|truncated SCENE_DIR WEIGHTS LIRANET_CLI SCRATCH_DIR\n", argv[0]);
    return 2;
  }
  if (strcmp(argv[1], "replay") == 0) return test_replay(argv[2], argv[3], argv[4], argv[5]);
  if (strcmp(argv[1], "truncated") == 0) return test_truncated(argv[2], argv[3], argv[4], argv[5]);
  fprintf(stderr, "unknown case %s\n", argv[1]);
  return 2;
}
