/* Soak test (issue 11, point 7): a long stream pushed through the C ABI in real time.
 *
 *   soak --model WEIGHTS [--minutes M] [--config JSON] [--record-dir DIR] [--latency-gate PCT|off] [--rss-gate PCT|off]
 *        [--csv PREFIX] [--rotate-every S] [--malloc realtime|default]
 *
 * --malloc realtime (the default) sets glibc's allocator as a real-time host does before it
 * starts (no mmap'd blocks, no heap trimming, two arenas per core); default leaves glibc's
 * defaults (docs/SOAK.md compares the two).
 *
 * Wall-clock paced, one thread per sensor, as sensor driver callbacks do:
 *   poses   100 Hz, pushed at their timestamp (the ego drives laps of a 250 m ring road, speed
 *           12 ± 2 m/s);
 *   lidar   20 Hz, 28 k points per sweep in the pcl::PointXYZI layout (sensor frame, roof
 *           mount): 16 ground rings plus the visible sides of five box-shaped vehicles (four in
 *           the ego's direction, drifting ahead and behind in two lanes, one oncoming), delivered
 *           50 ms after their timestamp (a sweep's duration: drivers hand over a finished sweep);
 *   radar   five radars (front, front corners, rear corners) at 13 Hz with different phases,
 *           tens of packed detections per frame (vehicle returns whose raw radial velocities
 *           follow the vehicles' and the ego's motion, plus static guard-rail clutter), delivered
 *           30 ms after their timestamp;
 *   map     a 200 m x 200 m tile around the ego set every 5 s (the road moves out of the tile);
 *   planner liranet_run at 10 Hz for the newest lidar sweep pushed (the newest time the buffers
 *           cover), reading every object and every mode's waypoints, then destroying the result.
 * A sensor thread holds a frame until the pose stream covers its timestamp (what the library's
 * POSE_NOT_COVERED message asks of an integrator: on a loaded machine the pose thread can wake
 * up late); how often and how long is reported. Resident memory (/proc/self/statm) is sampled
 * every second by the planner between runs and reported every 10 s (the median of those 10).
 * Built with SOAK_WITH_RECORDING (scripts/soak.sh defines it when the installed header has the
 * recording API), a recording runs all the time in --record-dir, rotated every 5 minutes of
 * stream time (--rotate-every; stop, start the next file, delete the previous one) so an hour
 * does not fill the disk, plus one warm-up rotation at 30 s (before the first RSS point).
 *
 * Report: RSS after the first minute — at 60 s, and at the first point >= 60 s of the recording's
 * rotation cycle that the end has (half the run when it is shorter than 2 minutes); the larger
 * growth of the two is gated — and at the end, errors (any status other than OK,
 * from any call; LIRANET_STATUS_NO_DATA counts only after the first successful run), p50/p99 of the liranet_run wall time in the first and last
 * window (10 minutes, or 20 % of a run shorter than 50 minutes). Exit status 1 when RSS grew by
 * the --rss-gate percentage or more (default 1; "off" reports it without gating it), when
 * malloc's live bytes (mallinfo2's in-use total, the leak signal) grew by 1 % or more, on any
 * error, or when a p50/p99 differs by more than PCT % between the windows (default 5; "off"
 * reports latency without gating it); 2 on bad usage or setup failure. */
#define _GNU_SOURCE
#include <liranet.h>

#include <errno.h>
#include <malloc.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#define PI 3.14159265358979323846
#define N_RADARS 5
#define POSE_PERIOD_US 10000
#define LIDAR_PERIOD_US 50000
#define LIDAR_PHASE_US 3000
#define LIDAR_LATENCY_US 50000
#define RADAR_PERIOD_US 76923
#define RADAR_LATENCY_US 30000
#define RUN_PERIOD_US 100000
#define RUN_PHASE_US 40000
#define MAP_PERIOD_US 5000000
#define RSS_SUB_US 1000000LL     /* RSS sampled every second ... */
#define RSS_PERIOD_US 10000000LL /* ... and reported as the median of each 10 s */
#define WARMUP_ROTATE_US 30000000LL /* the warm-up rotation (see main) */
#define ROTATE_OFFSET_US 5000000LL /* rotations 5 s after the RSS report times (see main) */
#define ROTATE_US (300LL * 1000000LL) /* default; --rotate-every S (whole minutes) */
#define LIDAR_POINTS 28000 /* returns per sweep */
#define RADAR_MAX_DETS 128
#define MAX_ERROR_LINES 20

/* ---------------------------------------------------------------- the world */

#define ROAD_R 250.0 /* ring road centre line radius, m; the ego drives counter-clockwise */
#define LANE_W 3.5
#define EGO_RHO (ROAD_R - 0.5 * LANE_W)

typedef struct {
  double x, y, yaw;   /* pose (vehicle -> world) */
  double vx, vy, w;   /* world velocity, yaw rate */
} state;

/* Ego speed 12 + 2 sin(2 pi t / 60) m/s along its lane. */
static double ego_arc(double t) { return 12.0 * t - 2.0 * 60.0 / (2.0 * PI) * (cos(2.0 * PI * t / 60.0) - 1.0); }
static double ego_speed(double t) { return 12.0 + 2.0 * sin(2.0 * PI * t / 60.0); }

static state on_ring(double rho, double theta, double theta_rate, int oncoming) {
  state s;
  s.x = rho * cos(theta);
  s.y = rho * sin(theta);
  s.yaw = theta + (oncoming ? -0.5 * PI : 0.5 * PI);
  s.vx = -rho * sin(theta) * theta_rate;
  s.vy = rho * cos(theta) * theta_rate;
  s.w = theta_rate;
  return s;
}

static state ego_state(double t) { return on_ring(EGO_RHO, ego_arc(t) / EGO_RHO, ego_speed(t) / EGO_RHO, 0); }

typedef struct {
  double rho;            /* lane radius */
  double d0, amp, period, phase; /* arc offset to the ego: d0 + amp sin(2 pi t / period + phase) */
  double speed;          /* oncoming only: its own speed, m/s */
  int oncoming;
  double len, wid, rcs;
} vehicle;

static const vehicle VEHICLES[5] = {
    {ROAD_R - 0.5 * LANE_W, 25.0, 10.0, 47.0, 0.0, 0.0, 0, 4.6, 1.9, 10.0},  /* ahead, same lane */
    {ROAD_R + 0.5 * LANE_W, -5.0, 30.0, 71.0, 1.0, 0.0, 0, 4.4, 1.8, 10.0},  /* next lane, overtaking to and fro */
    {ROAD_R + 0.5 * LANE_W, 45.0, 15.0, 90.0, 2.0, 0.0, 0, 12.0, 2.5, 20.0}, /* a truck in the next lane */
    {ROAD_R - 0.5 * LANE_W, -20.0, 6.0, 33.0, 0.5, 0.0, 0, 4.5, 1.8, 10.0},  /* behind, same lane */
    {ROAD_R + 1.5 * LANE_W, 0.0, 0.0, 1.0, 0.0, 14.0, 1, 4.7, 1.9, 10.0},    /* oncoming, 14 m/s */
};

static state vehicle_state(const vehicle *v, double t) {
  state e = ego_state(t);
  double te = ego_arc(t) / EGO_RHO, we = e.w;
  if (v->oncoming) {
    double th = 1.0 - v->speed * t / v->rho; /* clockwise */
    return on_ring(v->rho, th, -v->speed / v->rho, 1);
  }
  double d = v->d0 + v->amp * sin(2.0 * PI * t / v->period + v->phase);
  double dd = v->amp * 2.0 * PI / v->period * cos(2.0 * PI * t / v->period + v->phase);
  return on_ring(v->rho, te + d / EGO_RHO, we + dd / EGO_RHO, 0);
}

static void pose_matrix(double x, double y, double z, double yaw, double m[16]) {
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

/* A planar sensor mount on the vehicle: x, y, z, yaw. */
typedef struct {
  double x, y, z, yaw;
} mount;

static const mount LIDAR_MOUNT = {1.0, 0.0, 1.8, 0.0};
static const mount RADAR_MOUNTS[N_RADARS] = {
    {3.6, 0.0, 0.5, 0.0}, {3.4, 0.8, 0.5, 0.8}, {3.4, -0.8, 0.5, -0.8}, {-0.9, 0.8, 0.5, 2.3}, {-0.9, -0.8, 0.5, -2.3}};
static const int64_t RADAR_PHASE_US[N_RADARS] = {0, 11000, 23000, 37000, 52000};

/* World point -> sensor frame, for the ego state e and mount mo. */
static void world_to_sensor(const state *e, const mount *mo, double wx, double wy, double wz, double out[3]) {
  double dx = wx - e->x, dy = wy - e->y;
  double vx = cos(e->yaw) * dx + sin(e->yaw) * dy - mo->x;
  double vy = -sin(e->yaw) * dx + cos(e->yaw) * dy - mo->y;
  out[0] = cos(mo->yaw) * vx + sin(mo->yaw) * vy;
  out[1] = -sin(mo->yaw) * vx + cos(mo->yaw) * vy;
  out[2] = wz - mo->z;
}

typedef struct {
  uint64_t s;
} rng;
static double frand(rng *r) { /* uniform [0, 1) */
  r->s ^= r->s << 13;
  r->s ^= r->s >> 7;
  r->s ^= r->s << 17;
  return (double)(r->s >> 11) * (1.0 / 9007199254740992.0);
}

/* A point on the side of vehicle v (state s) that faces the sensor at world (px, py), at height
 * z; 0 when the chosen side faces away. */
static int box_point(const vehicle *v, const state *s, double px, double py, rng *r, double *wx, double *wy) {
  double c = cos(s->yaw), sn = sin(s->yaw);
  double u, w, nx, ny;
  int side = (int)(frand(r) * 4.0);
  double a = frand(r) - 0.5;
  switch (side) {
    case 0: u = 0.5 * v->len; w = a * v->wid; nx = 1; ny = 0; break;
    case 1: u = -0.5 * v->len; w = a * v->wid; nx = -1; ny = 0; break;
    case 2: u = a * v->len; w = 0.5 * v->wid; nx = 0; ny = 1; break;
    default: u = a * v->len; w = -0.5 * v->wid; nx = 0; ny = -1; break;
  }
  *wx = s->x + c * u - sn * w;
  *wy = s->y + sn * u + c * w;
  double gnx = c * nx - sn * ny, gny = sn * nx + c * ny;
  return gnx * (px - *wx) + gny * (py - *wy) > 0.0;
}

/* pcl::PointXYZI: x, y, z, padding, intensity, padding (32 bytes). */
typedef struct {
  float x, y, z, pad0;
  float intensity, pad1, pad2, pad3;
} pcl_point;

/* A sweep of exactly LIDAR_POINTS returns, as a spinning lidar's fixed ray budget gives: the
 * vehicles' visible sides first (more points the nearer they are), the rest on 16 ground rings
 * (beam elevations -25 ... -3 degrees from the 1.8 m mount). The constant size matters to the
 * memory figure: with sweeps whose size follows the scene, every new largest sweep (a rare
 * constellation of near vehicles) raises the buffers' high-water mark by a few hundred KB, a
 * step that is not a leak but reads as growth in a short run. */
static size_t make_lidar(double t, rng *r, pcl_point *pts) {
  state e = ego_state(t);
  size_t n = 0;
  double sx = e.x + cos(e.yaw) * LIDAR_MOUNT.x, sy = e.y + sin(e.yaw) * LIDAR_MOUNT.x;
  for (int i = 0; i < 5; ++i) {
    const vehicle *v = &VEHICLES[i];
    state s = vehicle_state(v, t);
    double range = hypot(s.x - sx, s.y - sy);
    if (range > 80.0) continue;
    int want = (int)fmin(1200.0, fmax(50.0, 20000.0 / fmax(range, 1.0)));
    for (int k = 0, tries = 0; k < want && tries < 8 * want && n < LIDAR_POINTS; ++tries) {
      double wx, wy;
      if (!box_point(v, &s, sx, sy, r, &wx, &wy)) continue;
      double q[3];
      world_to_sensor(&e, &LIDAR_MOUNT, wx, wy, 0.2 + 1.4 * frand(r), q);
      pcl_point *p = &pts[n++];
      memset(p, 0, sizeof *p);
      p->x = (float)q[0];
      p->y = (float)q[1];
      p->z = (float)q[2];
      p->intensity = (float)(0.4 + 0.4 * frand(r));
      ++k;
    }
  }
  size_t ground = LIDAR_POINTS - n;
  for (int b = 0; b < 16; ++b) {
    double elev = (-25.0 + 22.0 * b / 15.0) * PI / 180.0;
    double range = 1.8 / tan(-elev);
    size_t m = b < 15 ? ground / 16 : ground - 15 * (ground / 16);
    for (size_t k = 0; k < m; ++k) {
      double az = ((double)k + frand(r)) * (2.0 * PI / (double)m);
      pcl_point *p = &pts[n++];
      memset(p, 0, sizeof *p);
      p->x = (float)(range * cos(az));
      p->y = (float)(range * sin(az));
      p->z = (float)(-1.8 + 0.02 * (frand(r) - 0.5));
      p->intensity = (float)(0.05 + 0.1 * frand(r));
    }
  }
  return n;
}

/* One detection: sensor-frame position, raw radial velocity (target minus sensor velocity, along
 * the line of sight), packed float[5] x, y, z, rcs, radial velocity. 0 when outside the field of
 * view (+-60 degrees, 150 m). */
static int radar_detection(const state *e, const mount *mo, double wx, double wy, double wz, double tvx, double tvy,
                           double rcs, rng *r, float *out) {
  double q[3];
  world_to_sensor(e, mo, wx, wy, wz, q);
  double range = hypot(q[0], q[1]);
  if (q[0] <= 0.5 || fabs(atan2(q[1], q[0])) > PI / 3.0 || range > 150.0) return 0;
  /* Sensor velocity in the world: ego velocity plus yaw rate x lever arm. */
  double lx = cos(e->yaw) * mo->x - sin(e->yaw) * mo->y, ly = sin(e->yaw) * mo->x + cos(e->yaw) * mo->y;
  double svx = e->vx - e->w * ly, svy = e->vy + e->w * lx;
  double sx = e->x + lx, sy = e->y + ly;
  double ux = wx - sx, uy = wy - sy, un = hypot(ux, uy);
  out[0] = (float)q[0];
  out[1] = (float)q[1];
  out[2] = (float)q[2];
  out[3] = (float)(rcs + 2.0 * (frand(r) - 0.5));
  out[4] = (float)(((tvx - svx) * ux + (tvy - svy) * uy) / un + 0.1 * (frand(r) - 0.5));
  return 1;
}

static size_t make_radar(double t, int k, rng *r, float *det) {
  state e = ego_state(t);
  const mount *mo = &RADAR_MOUNTS[k];
  double sx = e.x + cos(e.yaw) * mo->x - sin(e.yaw) * mo->y, sy = e.y + sin(e.yaw) * mo->x + cos(e.yaw) * mo->y;
  size_t n = 0;
  for (int i = 0; i < 5; ++i) {
    const vehicle *v = &VEHICLES[i];
    state s = vehicle_state(v, t);
    for (int d = 0, tries = 0; d < 6 && tries < 40 && n < RADAR_MAX_DETS; ++tries) {
      double wx, wy;
      if (!box_point(v, &s, sx, sy, r, &wx, &wy)) continue;
      /* A point of a rigid body moving with velocity (vx, vy) and yaw rate w. */
      double tvx = s.vx - s.w * (wy - s.y), tvy = s.vy + s.w * (wx - s.x);
      if (radar_detection(&e, mo, wx, wy, 0.5 + frand(r), tvx, tvy, v->rcs, r, det + 5 * n)) ++n;
      ++d;
    }
  }
  /* Static guard rails at rho = R -+ (2 lanes + 2 m), within 120 m of arc around the ego. */
  double te = ego_arc(t) / EGO_RHO;
  for (int c = 0, tries = 0; c < 20 && tries < 200 && n < RADAR_MAX_DETS; ++tries) {
    double rho = ROAD_R + (frand(r) < 0.5 ? -1.0 : 1.0) * (2.0 * LANE_W + 2.0);
    double th = te + (frand(r) - 0.5) * 240.0 / EGO_RHO;
    if (radar_detection(&e, mo, rho * cos(th), rho * sin(th), 0.5, 0.0, 0.0, 2.0, r, det + 5 * n)) {
      ++n;
      ++c;
    }
  }
  return n;
}

/* A 400 x 400 tile at 0.5 m/px centred on the ego, 3 channels: drivable, centre line, boundary. */
#define MAP_W 400
#define MAP_C 3
static void make_map(double t, unsigned char *px, liranet_map_raster *m) {
  state e = ego_state(t);
  double ox = floor(e.x) - 100.0, oy = floor(e.y) - 100.0;
  for (int i = 0; i < MAP_W; ++i) {
    for (int j = 0; j < MAP_W; ++j) {
      double rho = hypot(ox + 0.5 * j, oy + 0.5 * i) - ROAD_R;
      unsigned char *p = px + ((size_t)i * MAP_W + j) * MAP_C;
      p[0] = fabs(rho) < 2.0 * LANE_W ? 255 : 0;
      p[1] = fabs(rho) < 0.3 ? 255 : 0;
      p[2] = fabs(fabs(rho) - 2.0 * LANE_W) < 0.3 ? 255 : 0;
    }
  }
  memset(m, 0, sizeof *m);
  m->width = MAP_W;
  m->height = MAP_W;
  m->channels = MAP_C;
  m->dtype = LIRANET_MAP_U8;
  m->layout = LIRANET_MAP_HWC;
  m->meters_per_pixel = 0.5;
  pose_matrix(ox, oy, 0.0, 0.0, m->pose);
  m->data = px;
  m->data_bytes = (size_t)MAP_W * MAP_W * MAP_C;
}

/* ---------------------------------------------------------------- run state */

static liranet_context *ctx;
static struct timespec t0;          /* wall clock of stream time 0 */
static int64_t end_us;              /* end of the measured stream; the threads go on until the last RSS sample */
static atomic_int stop;
static atomic_llong newest_lidar = -1;
static atomic_llong newest_pose = -1;
static atomic_llong n_held, held_max_us; /* sensor frames held back until a pose covered them */
static atomic_int first_run_ok;     /* a run has succeeded */

static atomic_llong errors, no_data_before_first;
static pthread_mutex_t err_mu = PTHREAD_MUTEX_INITIALIZER;
static int err_lines;

static atomic_llong n_pose, n_lidar, n_lidar_points, n_radar, n_radar_dets, n_map;
static atomic_llong late_max_us[3]; /* pose, lidar, radar: worst wake-up lateness */

static int64_t now_us(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)(ts.tv_sec - t0.tv_sec) * 1000000 + (ts.tv_nsec - t0.tv_nsec) / 1000;
}

static void sleep_until_us(int64_t t) {
  struct timespec ts = t0;
  ts.tv_sec += (time_t)(t / 1000000);
  ts.tv_nsec += (long)(t % 1000000) * 1000;
  while (ts.tv_nsec >= 1000000000L) {
    ts.tv_nsec -= 1000000000L;
    ts.tv_sec += 1;
  }
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR) {
  }
}

/* Waits until the pose stream covers t (or the run stops). */
static void wait_pose(int64_t t) {
  if (atomic_load(&newest_pose) >= t) return;
  int64_t from = now_us();
  atomic_fetch_add(&n_held, 1);
  while (atomic_load(&newest_pose) < t && !atomic_load(&stop)) {
    struct timespec ts = {0, 500000};
    nanosleep(&ts, NULL);
  }
  int64_t held = now_us() - from, cur = atomic_load(&held_max_us);
  while (held > cur && !atomic_compare_exchange_weak(&held_max_us, &cur, held)) {
  }
}

static void note_late(int which, int64_t due) {
  int64_t late = now_us() - due;
  int64_t cur = atomic_load(&late_max_us[which]);
  while (late > cur && !atomic_compare_exchange_weak(&late_max_us[which], &cur, late)) {
  }
}

static void failed(const char *what, int64_t t, liranet_status s) {
  if (s == LIRANET_STATUS_NO_DATA && !atomic_load(&first_run_ok)) {
    atomic_fetch_add(&no_data_before_first, 1);
    return;
  }
  atomic_fetch_add(&errors, 1);
  pthread_mutex_lock(&err_mu);
  if (err_lines++ < MAX_ERROR_LINES)
    fprintf(stderr, "soak: t=%.3f s %s: %s: %s\n", (double)t * 1e-6, what, liranet_status_str(s), liranet_last_error());
  pthread_mutex_unlock(&err_mu);
}

static atomic_llong log_count[5];
static void on_log(void *user, uint32_t level, const char *msg) {
  (void)user;
  if (level < 5) atomic_fetch_add(&log_count[level], 1);
  if (level <= LIRANET_LOG_WARN) {
    pthread_mutex_lock(&err_mu);
    if (err_lines++ < MAX_ERROR_LINES) fprintf(stderr, "soak: log %s: %s\n", level == LIRANET_LOG_ERROR ? "error" : "warn", msg);
    pthread_mutex_unlock(&err_mu);
  }
}

static void *pose_thread(void *arg) {
  (void)arg;
  for (int64_t t = POSE_PERIOD_US; !atomic_load(&stop); t += POSE_PERIOD_US) {
    sleep_until_us(t);
    note_late(0, t);
    state e = ego_state((double)t * 1e-6);
    double m[16];
    pose_matrix(e.x, e.y, 0.0, e.yaw, m);
    liranet_status s = liranet_push_pose(ctx, t, m);
    if (s != LIRANET_STATUS_OK) failed("push_pose", t, s);
    atomic_store(&newest_pose, t);
    atomic_fetch_add(&n_pose, 1);
  }
  return NULL;
}

static void *lidar_thread(void *arg) {
  (void)arg;
  rng r = {0x9E3779B97F4A7C15ull};
  pcl_point *pts = (pcl_point *)calloc(LIDAR_POINTS, sizeof *pts);
  for (int64_t t = LIDAR_PERIOD_US + LIDAR_PHASE_US; !atomic_load(&stop); t += LIDAR_PERIOD_US) {
    size_t n = make_lidar((double)t * 1e-6, &r, pts);
    sleep_until_us(t + LIDAR_LATENCY_US);
    note_late(1, t + LIDAR_LATENCY_US);
    wait_pose(t);
    liranet_lidar_sweep sw;
    memset(&sw, 0, sizeof sw);
    sw.timestamp_us = t;
    pose_matrix(LIDAR_MOUNT.x, LIDAR_MOUNT.y, LIDAR_MOUNT.z, LIDAR_MOUNT.yaw, sw.extrinsic);
    sw.points = pts;
    sw.num_points = n;
    sw.layout = liranet_lidar_layout_pcl_xyzi();
    liranet_status s = liranet_push_lidar(ctx, &sw);
    if (s == LIRANET_STATUS_OK) {
      atomic_store(&newest_lidar, t);
    } else {
      failed("push_lidar", t, s);
    }
    atomic_fetch_add(&n_lidar, 1);
    atomic_fetch_add(&n_lidar_points, (long long)n);
  }
  free(pts);
  return NULL;
}

static void *radar_thread(void *arg) {
  int k = (int)(intptr_t)arg;
  rng r = {0xD1B54A32D192ED03ull ^ (uint64_t)(k + 1) * 0x9E3779B97F4A7C15ull};
  float det[RADAR_MAX_DETS * 5];
  for (int64_t t = RADAR_PERIOD_US + RADAR_PHASE_US[k]; !atomic_load(&stop); t += RADAR_PERIOD_US) {
    size_t n = make_radar((double)t * 1e-6, k, &r, det);
    sleep_until_us(t + RADAR_LATENCY_US);
    note_late(2, t + RADAR_LATENCY_US);
    wait_pose(t);
    liranet_radar_frame f;
    memset(&f, 0, sizeof f);
    f.timestamp_us = t;
    f.sensor_id = (uint32_t)k;
    pose_matrix(RADAR_MOUNTS[k].x, RADAR_MOUNTS[k].y, RADAR_MOUNTS[k].z, RADAR_MOUNTS[k].yaw, f.extrinsic);
    f.points = n ? det : NULL;
    f.num_points = n;
    f.layout = liranet_radar_layout_packed();
    liranet_status s = liranet_push_radar(ctx, &f);
    if (s != LIRANET_STATUS_OK) failed("push_radar", t, s);
    atomic_fetch_add(&n_radar, 1);
    atomic_fetch_add(&n_radar_dets, (long long)n);
  }
  return NULL;
}

static void *map_thread(void *arg) {
  (void)arg;
  unsigned char *px = (unsigned char *)malloc((size_t)MAP_W * MAP_W * MAP_C);
  for (int64_t t = MAP_PERIOD_US; !atomic_load(&stop); t += MAP_PERIOD_US) {
    liranet_map_raster m;
    make_map((double)t * 1e-6, px, &m);
    sleep_until_us(t);
    liranet_status s = liranet_set_map(ctx, &m);
    if (s != LIRANET_STATUS_OK) failed("set_map", t, s);
    atomic_fetch_add(&n_map, 1);
  }
  free(px);
  return NULL;
}

typedef struct {
  int64_t t_us;      /* stream time of the call */
  double wall_ms;    /* liranet_run wall time */
  double network_ms; /* the library's own network timing */
} run_sample;

/* Resident memory, sampled every second by the planner thread at its first quiescent point
 * (after a result is destroyed, before the next run): a run in flight holds ~5-10 MB of
 * temporaries, so samples taken at random moments scatter by about +-6 % (measured). Reported
 * every 10 s as the median of that window's samples: with a recording on, RSS also follows the
 * recording's write queue by ~1-2 MB from one second to the next. */
static double *rss;
/* glibc's own account at the same moments (mallinfo2): bytes in use by live allocations, and
 * bytes the heaps hold from the system (in use + free inside them). Growth of the first is
 * memory someone keeps; growth of the second alone is fragmentation. */
static double *heap_used, *heap_held;
/* When the heaps' held bytes step up by more than 0.5 MB between two samples, glibc's per-arena
 * account (malloc_info: each arena's size, free chunks by size) is appended to this file, with
 * the stream time, so that the step can be traced to its arena and its block sizes. */
static char malloc_steps_path[4096];
static int n_malloc_steps;
static size_t n_rss, max_rss;
static const int64_t rss_period_us = RSS_SUB_US;
static atomic_int rss_final; /* the sample at end_us is taken */
static double rss_mb(void);
static void heap_sample(double *used_mb, double *held_mb);

static run_sample *runs;
static size_t n_runs, max_runs; /* written by the planner only; read after it is joined */
static atomic_llong runs_done;  /* for the progress lines */
static atomic_llong n_ticks_skipped, n_objects, n_modes, n_waypoints;
static atomic_llong degraded_count[5];
static double checksum;

/* Writes one byte (a zero, which the memory already holds) in every page of [p, p + n). */
static void touch_pages(void *p, size_t n) {
  volatile unsigned char *b = (volatile unsigned char *)p;
  long page = sysconf(_SC_PAGESIZE);
  size_t step = page > 0 ? (size_t)page : 4096;
  for (size_t i = 0; i < n; i += step) b[i] = 0;
  if (n > 0) b[n - 1] = 0;
}

static double ms_between(const struct timespec *a, const struct timespec *b) {
  return (double)(b->tv_sec - a->tv_sec) * 1e3 + (double)(b->tv_nsec - a->tv_nsec) * 1e-6;
}

static void *planner_thread(void *arg) {
  (void)arg;
  liranet_waypoint wp[64];
  int64_t rss_due = rss_period_us;
  for (int64_t tick = RUN_PHASE_US; !atomic_load(&stop); tick += RUN_PERIOD_US) {
    sleep_until_us(tick);
    int64_t late = now_us() - tick;
    if (late > RUN_PERIOD_US) { /* the previous run overran a whole period: skip to the next tick */
      int64_t skip = late / RUN_PERIOD_US;
      atomic_fetch_add(&n_ticks_skipped, skip);
      tick += skip * RUN_PERIOD_US;
    }
    int64_t now = now_us();
    while (now >= rss_due && !atomic_load(&rss_final)) { /* quiescent: no result of ours alive */
      if (n_rss < max_rss) {
        heap_sample(&heap_used[n_rss], &heap_held[n_rss]);
        if (n_rss > 0 && heap_held[n_rss] - heap_held[n_rss - 1] > 0.5 && malloc_steps_path[0] && n_malloc_steps < 20) {
          FILE *f = fopen(malloc_steps_path, "a");
          if (f) {
            fprintf(f, "<!-- stream time %.1f s: held %.2f -> %.2f MB, in use %.2f -> %.2f MB -->\n", (double)rss_due / 1e6, heap_held[n_rss - 1],
                    heap_held[n_rss], heap_used[n_rss - 1], heap_used[n_rss]);
#if defined(__GLIBC__)
            malloc_info(0, f);
#endif
            fclose(f);
            ++n_malloc_steps;
          }
        }
        rss[n_rss++] = rss_mb();
      }
      if (rss_due >= end_us) atomic_store(&rss_final, 1);
      rss_due = rss_due + rss_period_us > end_us && rss_due < end_us ? end_us : rss_due + rss_period_us;
    }
    int64_t t_ref = atomic_load(&newest_lidar);
    if (t_ref < 0) continue;
    liranet_result *res = NULL;
    struct timespec a, b;
    clock_gettime(CLOCK_MONOTONIC, &a);
    liranet_status s = liranet_run(ctx, t_ref, &res);
    clock_gettime(CLOCK_MONOTONIC, &b);
    if (s != LIRANET_STATUS_OK) {
      failed("run", t_ref, s);
      continue;
    }
    atomic_store(&first_run_ok, 1);
    liranet_timings tm;
    memset(&tm, 0, sizeof tm);
    if ((s = liranet_result_get_timings(res, &tm, NULL)) != LIRANET_STATUS_OK) failed("result_get_timings", t_ref, s);
    liranet_inputs_info info;
    if ((s = liranet_result_get_info(res, &info)) != LIRANET_STATUS_OK) {
      failed("result_get_info", t_ref, s);
    } else {
      for (int f = 0; f < 5; ++f)
        if (info.degraded & (1u << f)) atomic_fetch_add(&degraded_count[f], 1);
    }
    size_t no = liranet_result_num_objects(res);
    atomic_fetch_add(&n_objects, (long long)no);
    for (size_t i = 0; i < no; ++i) {
      liranet_object o;
      if ((s = liranet_result_get_object(res, i, &o)) != LIRANET_STATUS_OK) {
        failed("result_get_object", t_ref, s);
        continue;
      }
      checksum += o.x + o.y + o.score;
      for (uint32_t m = 0; m < o.num_modes; ++m) {
        double prob = 0.0;
        size_t nw = 0;
        if ((s = liranet_result_get_mode(res, i, m, &prob, wp, 64, &nw)) != LIRANET_STATUS_OK) {
          failed("result_get_mode", t_ref, s);
          continue;
        }
        atomic_fetch_add(&n_modes, 1);
        atomic_fetch_add(&n_waypoints, (long long)nw);
        checksum += prob;
        for (size_t w = 0; w < nw; ++w) checksum += wp[w].x + wp[w].y + wp[w].sigma_x + wp[w].sigma_y;
      }
    }
    liranet_result_destroy(res);
    if (n_runs < max_runs && tick <= end_us) {
      runs[n_runs].t_us = tick;
      runs[n_runs].wall_ms = ms_between(&a, &b);
      runs[n_runs].network_ms = tm.network_ms;
      ++n_runs;
    }
    atomic_fetch_add(&runs_done, 1);
  }
  return NULL;
}

/* ---------------------------------------------------------------- report helpers */

/* Time the i-th RSS sample was due. */
static int64_t rss_due_at(size_t i) {
  int64_t t = (int64_t)(i + 1) * rss_period_us;
  return t < end_us ? t : end_us;
}

static int cmp_double(const void *a, const void *b);

/* Median of the samples of `a` due in (from, to]; -1 when there are none. */
static double sample_median(const double *a, int64_t from, int64_t to) {
  double v[64];
  size_t n = 0;
  for (size_t i = 0; i < n_rss && n < 64; ++i) {
    int64_t t = rss_due_at(i);
    if (t > from && t <= to) v[n++] = a[i];
  }
  if (n == 0) return -1.0;
  qsort(v, n, sizeof v[0], cmp_double);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static double rss_median(int64_t from, int64_t to) { return sample_median(rss, from, to); }

static void heap_sample(double *used_mb, double *held_mb) {
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
  struct mallinfo2 m = mallinfo2();
  *used_mb = (double)(m.uordblks + m.hblkhd) / (1024.0 * 1024.0);
  *held_mb = (double)(m.arena + m.hblkhd) / (1024.0 * 1024.0);
#else
  *used_mb = -1.0;
  *held_mb = -1.0;
#endif
}

static double rss_mb(void) {
  FILE *f = fopen("/proc/self/statm", "r");
  if (!f) return -1.0;
  unsigned long size = 0, resident = 0;
  int ok = fscanf(f, "%lu %lu", &size, &resident) == 2;
  fclose(f);
  return ok ? (double)resident * (double)sysconf(_SC_PAGESIZE) / (1024.0 * 1024.0) : -1.0;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

typedef struct {
  size_t n;
  double p50, p99, net_p50;
} window_stats;

/* Nearest-rank percentiles of the runs whose tick lies in [from, to). */
static window_stats window(int64_t from, int64_t to) {
  window_stats w = {0, NAN, NAN, NAN};
  double *v = (double *)malloc((n_runs + 1) * sizeof(double));
  double *net = (double *)malloc((n_runs + 1) * sizeof(double));
  for (size_t i = 0; i < n_runs; ++i) {
    if (runs[i].t_us >= from && runs[i].t_us < to) {
      net[w.n] = runs[i].network_ms;
      v[w.n++] = runs[i].wall_ms;
    }
  }
  if (w.n > 0) {
    qsort(v, w.n, sizeof *v, cmp_double);
    qsort(net, w.n, sizeof *net, cmp_double);
    w.p50 = v[(size_t)ceil(0.50 * (double)w.n) - 1];
    w.p99 = v[(size_t)ceil(0.99 * (double)w.n) - 1];
    w.net_p50 = net[(size_t)ceil(0.50 * (double)w.n) - 1];
  }
  free(v);
  free(net);
  return w;
}

static int config_map_channels(void) {
  char buf[16384];
  size_t len = 0;
  if (liranet_context_get_config(ctx, buf, sizeof buf, &len) != LIRANET_STATUS_OK) return -1;
  const char *m = strstr(buf, "\"map\"");
  const char *c = m ? strstr(m, "\"channels\"") : NULL;
  return c ? atoi(strchr(c, ':') + 1) : -1;
}

#ifdef SOAK_WITH_RECORDING
static long long file_bytes(const char *path) {
  struct stat st;
  return stat(path, &st) == 0 ? (long long)st.st_size : -1;
}
#endif

int main(int argc, char **argv) {
  double minutes = 60.0, gate_pct = 5.0, rss_gate_pct = 1.0;
  int malloc_realtime = 1;
  int64_t rotate_us = ROTATE_US;
  const char *model = NULL, *config = NULL, *record_dir = NULL, *csv = NULL;
  for (int i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "--minutes") == 0 && i + 1 < argc) {
      minutes = atof(argv[++i]);
    } else if (strcmp(argv[i], "--model") == 0 && i + 1 < argc) {
      model = argv[++i];
    } else if (strcmp(argv[i], "--config") == 0 && i + 1 < argc) {
      config = argv[++i];
    } else if (strcmp(argv[i], "--record-dir") == 0 && i + 1 < argc) {
      record_dir = argv[++i];
    } else if (strcmp(argv[i], "--rss-gate") == 0 && i + 1 < argc) {
      ++i;
      rss_gate_pct = strcmp(argv[i], "off") == 0 ? -1.0 : atof(argv[i]);
    } else if (strcmp(argv[i], "--latency-gate") == 0 && i + 1 < argc) {
      ++i;
      gate_pct = strcmp(argv[i], "off") == 0 ? -1.0 : atof(argv[i]);
    } else if (strcmp(argv[i], "--rotate-every") == 0 && i + 1 < argc) { /* seconds, rounded to minutes */
      rotate_us = (int64_t)(atof(argv[++i]) / 60.0 + 0.5) * 60000000LL;
      if (rotate_us < 60000000LL) rotate_us = 60000000LL;
    } else if (strcmp(argv[i], "--csv") == 0 && i + 1 < argc) {
      csv = argv[++i];
    } else if (strcmp(argv[i], "--malloc") == 0 && i + 1 < argc) {
      ++i;
      if (strcmp(argv[i], "realtime") == 0) malloc_realtime = 1;
      else if (strcmp(argv[i], "default") == 0) malloc_realtime = 0;
      else {
        fprintf(stderr, "soak: --malloc takes realtime or default\n");
        return 2;
      }
    } else {
      fprintf(stderr, "usage: %s --model WEIGHTS [--minutes M] [--config JSON] [--record-dir DIR] [--latency-gate PCT|off] [--rss-gate PCT|off] [--csv PREFIX] [--rotate-every S] [--malloc realtime|default]\n",
              argv[0]);
      return 2;
    }
  }
  if (!model || !(minutes > 0.0)) {
    fprintf(stderr, "soak: --model is required and --minutes must be > 0\n");
    return 2;
  }
  if (malloc_realtime) {
    /* What a real-time Linux host sets before it starts (the RT-Preempt / ROS 2 real-time
     * recipe): glibc never serves a block by mmap and never trims its heaps, so buffers freed by
     * one run are reused by the next — no page faults and no mmap/munmap in steady state, and
     * resident memory is the heap's high-water mark, reached while warming up. Two arenas per
     * core bound how many heaps keep such a mark. glibc's defaults instead move the mmap and trim
     * thresholds with the sizes freed, and resident memory wanders with the machine's load
     * (docs/SOAK.md). */
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    if (!mallopt(M_MMAP_MAX, 0) || !mallopt(M_TRIM_THRESHOLD, -1) || !mallopt(M_ARENA_MAX, (int)(cores > 0 ? 2 * cores : 2))) {
      fprintf(stderr, "soak: mallopt refused the real-time settings\n");
      return 2;
    }
  }
  end_us = (int64_t)(minutes * 60e6);
  max_runs = (size_t)(minutes * 600.0) + 16;
  runs = (run_sample *)calloc(max_runs, sizeof *runs);
  max_rss = (size_t)(minutes * 60e6 / (double)rss_period_us) + 4;
  rss = (double *)calloc(max_rss, sizeof *rss);
  heap_used = (double *)calloc(max_rss, sizeof *heap_used);
  heap_held = (double *)calloc(max_rss, sizeof *heap_held);
  if (!runs || !rss || !heap_used || !heap_held) {
    fprintf(stderr, "soak: out of memory for the sample arrays\n");
    return 2;
  }
  /* Touch the sample arrays' pages now, so that they do not show up as growth later: calloc
   * hands out fresh heap pages unwritten, and the planner then fills ~24 bytes a run (14 kB a
   * minute, the whole "first-touch creep" of runs 3 and 8: docs/SOAK.md). A memset to zero here
   * does not do it — the compiler knows calloc's memory is zero and drops it (it did, at -O3) —
   * so every page is written through a volatile pointer. */
  touch_pages(runs, max_runs * sizeof *runs);
  touch_pages(rss, max_rss * sizeof *rss);
  touch_pages(heap_used, max_rss * sizeof *heap_used);
  touch_pages(heap_held, max_rss * sizeof *heap_held);

  if (csv) {
    snprintf(malloc_steps_path, sizeof malloc_steps_path, "%s_malloc_steps.xml", csv);
    remove(malloc_steps_path);
  }
  liranet_set_log_level(LIRANET_LOG_WARN);
  liranet_set_log_callback(on_log, NULL);
  liranet_status s = liranet_context_create(config, model, &ctx);
  if (s != LIRANET_STATUS_OK) {
    fprintf(stderr, "soak: liranet_context_create: %s: %s\n", liranet_status_str(s), liranet_last_error());
    return 2;
  }
  int channels = config_map_channels();
  int with_map = channels == MAP_C;
  if (!with_map) fprintf(stderr, "soak: the config's map has %d channels, not %d: no map tiles\n", channels, MAP_C);

  clock_gettime(CLOCK_MONOTONIC, &t0);
  {
    double m[16];
    state e = ego_state(0.0);
    pose_matrix(e.x, e.y, 0.0, e.yaw, m);
    if ((s = liranet_push_pose(ctx, 0, m)) != LIRANET_STATUS_OK) failed("push_pose", 0, s);
    atomic_store(&newest_pose, 0);
  }
  if (with_map) {
    unsigned char *px = (unsigned char *)malloc((size_t)MAP_W * MAP_W * MAP_C);
    liranet_map_raster m;
    make_map(0.0, px, &m);
    if ((s = liranet_set_map(ctx, &m)) != LIRANET_STATUS_OK) failed("set_map", 0, s);
    free(px);
  }

#ifdef SOAK_WITH_RECORDING
  char rec_path[2][4096];
  int rec_cur = 0, rec_files = 0;
  long long rec_bytes_max = 0, rec_bytes_total = 0;
  if (record_dir) {
    snprintf(rec_path[0], sizeof rec_path[0], "%s/soak-%03d.lrec", record_dir, rec_files);
    if ((s = liranet_context_start_recording(ctx, rec_path[0])) != LIRANET_STATUS_OK) failed("start_recording", 0, s);
    ++rec_files;
  }
  int64_t next_rotate = rotate_us + ROTATE_OFFSET_US;
  /* One warm-up rotation at 30 s, before the first-minute RSS point: starting a recording
   * queues a snapshot of everything the context holds (five lidar sweeps, the radar frames, the
   * map tile, the pose history: ~3 MB at once), which at t = 0 is empty; the first rotation with
   * full buffers sets the heap's high-water mark (+2.8 MB, measured: docs/SOAK.md), and a
   * memory check must start after every code path has run once. */
  int64_t warmup_rotate = WARMUP_ROTATE_US;
#else
  if (record_dir) fprintf(stderr, "soak: built without SOAK_WITH_RECORDING: --record-dir ignored, no recording\n");
#endif

  pthread_t th[5 + N_RADARS];
  int nth = 0;
  pthread_create(&th[nth++], NULL, pose_thread, NULL);
  pthread_create(&th[nth++], NULL, lidar_thread, NULL);
  for (int k = 0; k < N_RADARS; ++k) pthread_create(&th[nth++], NULL, radar_thread, (void *)(intptr_t)k);
  if (with_map) pthread_create(&th[nth++], NULL, map_thread, NULL);
  pthread_create(&th[nth++], NULL, planner_thread, NULL);

  /* Main thread: a progress line every minute, the recording's rotation every 5 minutes; at the
   * end it waits for the planner's last RSS sample, then stops the threads. */
#ifdef SOAK_WITH_RECORDING
  const char *rec_note = record_dir ? record_dir : "off";
#else
  const char *rec_note = "not built in";
#endif
  printf("soak: %.1f min of stream time in real time; model %s; config %s; recording %s; malloc %s\n", minutes, model,
         config ? config : "(default)", rec_note, malloc_realtime ? "realtime (no mmap, no trim)" : "glibc defaults");
  fflush(stdout);
  int64_t next_progress = 60000000LL;
  for (;;) {
    int64_t t = next_progress < end_us ? next_progress : end_us;
#ifdef SOAK_WITH_RECORDING
    if (record_dir && next_rotate < t) t = next_rotate;
    if (record_dir && warmup_rotate > 0 && warmup_rotate < t) t = warmup_rotate;
#endif
    sleep_until_us(t);
#ifdef SOAK_WITH_RECORDING
    if (record_dir && (t == next_rotate || t == warmup_rotate)) {
      int next = 1 - rec_cur;
      snprintf(rec_path[next], sizeof rec_path[next], "%s/soak-%03d.lrec", record_dir, rec_files);
      if ((s = liranet_context_stop_recording(ctx)) != LIRANET_STATUS_OK) failed("stop_recording", t, s);
      if ((s = liranet_context_start_recording(ctx, rec_path[next])) != LIRANET_STATUS_OK) failed("start_recording", t, s);
      long long b = file_bytes(rec_path[rec_cur]);
      if (b > rec_bytes_max) rec_bytes_max = b;
      if (b > 0) rec_bytes_total += b;
      unlink(rec_path[rec_cur]);
      rec_cur = next;
      ++rec_files;
      if (t == warmup_rotate) warmup_rotate = 0;
      else next_rotate += rotate_us;
    }
#endif
    if (t == next_progress || t == end_us) {
      printf("soak: %5.1f min  RSS now %.1f MB  runs %lld  errors %lld\n", (double)t / 60e6, rss_mb(), (long long)atomic_load(&runs_done),
             (long long)atomic_load(&errors));
      fflush(stdout);
      if (t == next_progress) next_progress += 60000000LL;
    }
    if (t >= end_us) break;
  }
  for (int i = 0; i < 200 && !atomic_load(&rss_final); ++i) {
    struct timespec ts = {0, 50000000L};
    nanosleep(&ts, NULL);
  }
  if (!atomic_load(&rss_final)) {
    fprintf(stderr, "soak: the planner took no RSS sample within 10 s of the end\n");
    atomic_fetch_add(&errors, 1);
  }
  /* "After the first minute" is the report time base_at >= 60 s that lies a whole number of
   * rotation periods before the end (a whole number of 10 s without a recording): RSS is compared
   * at the same point of the recording's rotation cycle, 5-15 s before a rotation (the file being
   * closed frees its buffers, and they grow back over the next ~40 s). Runs under 2 minutes use
   * half their length. */
  int64_t cycle = RSS_PERIOD_US;
#ifdef SOAK_WITH_RECORDING
  if (record_dir) cycle = rotate_us;
#endif
  int64_t base_at = end_us >= 120000000LL ? end_us - (end_us - 60000000LL) / cycle * cycle : end_us / 2 - (end_us / 2) % RSS_PERIOD_US;
  if (base_at < RSS_PERIOD_US) base_at = RSS_PERIOD_US;
  double rss_base = rss_median(base_at - RSS_PERIOD_US, base_at), rss_end = rss_median(end_us - RSS_PERIOD_US, end_us);
  /* The issue's own reading, "after the first minute", is gated too when the run is long enough
   * for the two to differ: the 10 s ending at 60 s, whatever the rotation phase. */
  int64_t minute_at = end_us >= 120000000LL ? 60000000LL : base_at;
  double rss_minute = rss_median(minute_at - RSS_PERIOD_US, minute_at);
  double used_base = sample_median(heap_used, base_at - RSS_PERIOD_US, base_at), used_end = sample_median(heap_used, end_us - RSS_PERIOD_US, end_us);
  double held_base = sample_median(heap_held, base_at - RSS_PERIOD_US, base_at), held_end = sample_median(heap_held, end_us - RSS_PERIOD_US, end_us);
  atomic_store(&stop, 1);
  for (int i = 0; i < nth; ++i) pthread_join(th[i], NULL);
  int64_t wall_us = now_us();
#ifdef SOAK_WITH_RECORDING
  if (record_dir) {
    if ((s = liranet_context_stop_recording(ctx)) != LIRANET_STATUS_OK) failed("stop_recording", end_us, s);
    long long b = file_bytes(rec_path[rec_cur]);
    if (b > rec_bytes_max) rec_bytes_max = b;
    if (b > 0) rec_bytes_total += b;
    unlink(rec_path[rec_cur]);
  }
#endif
  if ((s = liranet_context_destroy(ctx)) != LIRANET_STATUS_OK) failed("context_destroy", end_us, s);
  liranet_set_log_callback(NULL, NULL);

  /* Report. */
  int64_t win = end_us / 5 < 600000000 ? end_us / 5 : 600000000;
  window_stats first = window(0, win), last = window(end_us - win, end_us + 1);
  double growth_aligned = rss_base > 0 ? (rss_end - rss_base) / rss_base * 100.0 : NAN;
  double growth_minute = rss_minute > 0 ? (rss_end - rss_minute) / rss_minute * 100.0 : NAN;
  double growth = growth_minute > growth_aligned || isnan(growth_minute) ? growth_minute : growth_aligned; /* the larger, NaN if either is */
  double rss_max = 0.0;
  for (size_t i = 0; i < n_rss; ++i) rss_max = fmax(rss_max, rss[i]);
  double d50 = (last.p50 - first.p50) / first.p50 * 100.0, d99 = (last.p99 - first.p99) / first.p99 * 100.0;
  long long ticks = (long long)(end_us - RUN_PHASE_US) / RUN_PERIOD_US + 1;
  printf("soak: stream %.1f min, wall %.1f min\n", (double)end_us / 60e6, (double)wall_us / 60e6);
  printf("pushed: %lld poses, %lld lidar sweeps (%.1f k points each), %lld radar frames from %d radars (%.1f detections each), %lld map tiles\n",
         (long long)n_pose, (long long)n_lidar, n_lidar ? (double)n_lidar_points / (double)n_lidar / 1e3 : 0.0, (long long)n_radar, N_RADARS,
         n_radar ? (double)n_radar_dets / (double)n_radar : 0.0, (long long)n_map);
  printf("worst wake-up lateness: poses %.1f ms, lidar %.1f ms, radar %.1f ms\n", (double)late_max_us[0] / 1e3, (double)late_max_us[1] / 1e3,
         (double)late_max_us[2] / 1e3);
  printf("frames held for a pose: %lld (longest %.1f ms)\n", (long long)n_held, (double)held_max_us / 1e3);
  printf("runs: %zu of %lld planner ticks (%lld skipped after an overrun); %.2f objects per run, %lld modes and %lld waypoints read\n",
         n_runs, ticks, (long long)n_ticks_skipped, n_runs ? (double)n_objects / (double)n_runs : 0.0, (long long)n_modes,
         (long long)n_waypoints);
  printf("degraded runs: no_radar %lld, radar_stale %lld, lidar_slots_missing %lld, no_map %lld, pose_extrapolated %lld\n",
         (long long)degraded_count[0], (long long)degraded_count[1], (long long)degraded_count[2], (long long)degraded_count[3],
         (long long)degraded_count[4]);
  printf("log messages: %lld error, %lld warn\n", (long long)log_count[1], (long long)log_count[2]);
  printf("errors: %lld (NO_DATA before the first successful run, not counted: %lld)\n", (long long)errors,
         (long long)no_data_before_first);
  printf("RSS (median of the 1 s samples of 10 s): %.1f MB at %.0f s, %.1f MB at the end (%+.2f %%); largest sample %.1f MB\n", rss_base,
         (double)base_at / 1e6, rss_end, growth_aligned, rss_max);
  if (minute_at != base_at)
    printf("RSS from the first minute: %.1f MB at %.0f s, %.1f MB at the end (%+.2f %%)\n", rss_minute, (double)minute_at / 1e6, rss_end,
           growth_minute);
  if (used_base >= 0)
    printf("malloc (mallinfo2, same samples): in use %.1f -> %.1f MB (%+.2f MB), held from the system %.1f -> %.1f MB (%+.2f MB)\n", used_base, used_end,
           used_end - used_base, held_base, held_end, held_end - held_base);
  printf("liranet_run wall time, first %.1f min: p50 %.1f ms, p99 %.1f ms (n %zu; network p50 %.1f ms)\n", (double)win / 60e6, first.p50,
         first.p99, first.n, first.net_p50);
  printf("liranet_run wall time, last  %.1f min: p50 %.1f ms, p99 %.1f ms (n %zu; network p50 %.1f ms)\n", (double)win / 60e6, last.p50,
         last.p99, last.n, last.net_p50);
  printf("latency change last vs first: p50 %+.1f %%, p99 %+.1f %%\n", d50, d99);
#ifdef SOAK_WITH_RECORDING
  if (record_dir)
    printf("recording: %d files (rotated every %lld min of stream time), %.1f MB in all, largest %.1f MB\n", rec_files,
           (long long)(rotate_us / 60000000), (double)rec_bytes_total / 1048576.0, (double)rec_bytes_max / 1048576.0);
#endif
  if (csv) {
    char path[4096];
    snprintf(path, sizeof path, "%s_rss.csv", csv);
    FILE *f = fopen(path, "w");
    if (f) {
      fprintf(f, "t_s,rss_mb_median_10s,malloc_in_use_mb,malloc_held_mb\n");
      for (int64_t t = RSS_PERIOD_US;; t += RSS_PERIOD_US) {
        if (t > end_us) t = end_us;
        fprintf(f, "%.1f,%.2f,%.2f,%.2f\n", (double)t * 1e-6, rss_median(t - RSS_PERIOD_US, t), sample_median(heap_used, t - RSS_PERIOD_US, t),
                sample_median(heap_held, t - RSS_PERIOD_US, t));
        if (t >= end_us) break;
      }
      fclose(f);
    }
    snprintf(path, sizeof path, "%s_runs.csv", csv);
    f = fopen(path, "w");
    if (f) {
      fprintf(f, "t_s,wall_ms,network_ms\n");
      for (size_t i = 0; i < n_runs; ++i) fprintf(f, "%.2f,%.3f,%.3f\n", (double)runs[i].t_us * 1e-6, runs[i].wall_ms, runs[i].network_ms);
      fclose(f);
    }
  }
  (void)checksum;

  int fail = 0;
  if (rss_gate_pct >= 0.0) {
    if (!(growth < rss_gate_pct)) {
      printf("FAIL: RSS grew by %.2f %% (limit %.1f %%; the larger of the two growths above)\n", growth, rss_gate_pct);
      fail = 1;
    }
  } else {
    printf("RSS: reported, not gated (--rss-gate off)\n");
  }
  if (used_base > 0.0) {
    double live_growth = 100.0 * (used_end - used_base) / used_base;
    if (!(live_growth < 1.0)) {
      printf("FAIL: malloc's live bytes grew by %.2f %% (limit 1 %%)\n", live_growth);
      fail = 1;
    }
  }
  if (errors != 0 || n_runs == 0) {
    printf("FAIL: %lld errors, %zu runs\n", (long long)errors, n_runs);
    fail = 1;
  }
  if (gate_pct >= 0.0) {
    if (!(fabs(d50) <= gate_pct && fabs(d99) <= gate_pct)) {
      printf("FAIL: run latency changed by more than %.1f %% (p50 %+.1f %%, p99 %+.1f %%)\n", gate_pct, d50, d99);
      fail = 1;
    }
  } else {
    printf("latency: reported, not gated (--latency-gate off)\n");
  }
  printf("SOAK %s\n", fail ? "FAIL" : "PASS");
  free(runs);
  free(rss);
  free(heap_used);
  free(heap_held);
  return fail;
}
