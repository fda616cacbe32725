/* Reader of the scene folders `liranet simulate` writes (map.bin, stream.bin), for the C tests
 * that replay a simulated scene through the C ABI. The stream is the sequence of events in the
 * order the simulator pushes them: poses (kind 1), lidar sweeps (2, packed float[4] x y z i in the
 * sensor frame) and radar frames (3, the packed radar layout), each with its sensor id, timestamp,
 * column-major pose / extrinsic and point count. */
#ifndef LIRANET_SCENE_READER_H
#define LIRANET_SCENE_READER_H

#include <liranet.h>

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  unsigned char kind; /* 1 pose, 2 lidar, 3 radar */
  uint32_t sensor;
  int64_t t;
  double m[16];
  uint32_t num_points;
  const void *points;
} scene_event;

typedef struct {
  unsigned char *map, *stream;
  size_t map_len, stream_len, off;
} scene_file;

static inline unsigned char *scene_slurp(const char *dir, const char *name, size_t *len) {
  char path[4096];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  unsigned char *buf = n > 0 ? (unsigned char *)malloc((size_t)n) : NULL;
  if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
    free(buf);
    buf = NULL;
  }
  fclose(f);
  *len = buf ? (size_t)n : 0;
  return buf;
}

/* Reads a scene folder; 0 on success. */
static inline int scene_open(scene_file *s, const char *dir) {
  memset(s, 0, sizeof *s);
  s->map = scene_slurp(dir, "map.bin", &s->map_len);
  s->stream = scene_slurp(dir, "stream.bin", &s->stream_len);
  s->off = 8;
  if (!s->map || !s->stream || s->map_len < 156 || memcmp(s->map, "LRNMAP01", 8) != 0 || s->stream_len < 8 ||
      memcmp(s->stream, "LRNSTRM1", 8) != 0) {
    fprintf(stderr, "%s: not a scene folder (map.bin, stream.bin)\n", dir);
    return 1;
  }
  return 0;
}

/* The scene's map raster (u8, HWC); points into the scene's memory. */
static inline liranet_map_raster scene_map(const scene_file *s) {
  liranet_map_raster r;
  memset(&r, 0, sizeof r);
  memcpy(&r.width, s->map + 8, 4);
  memcpy(&r.height, s->map + 12, 4);
  memcpy(&r.channels, s->map + 16, 4);
  memcpy(&r.meters_per_pixel, s->map + 20, 8);
  memcpy(r.pose, s->map + 28, 128);
  r.dtype = LIRANET_MAP_U8;
  r.layout = LIRANET_MAP_HWC;
  r.data = s->map + 156;
  r.data_bytes = s->map_len - 156;
  return r;
}

/* The next event: 1, or 0 at the end, -1 when the stream is damaged. */
static inline int scene_next(scene_file *s, scene_event *e) {
  if (s->off + 152 > s->stream_len) return 0;
  const unsigned char *p = s->stream + s->off;
  uint32_t k;
  e->kind = p[0];
  memcpy(&e->sensor, p + 4, 4);
  memcpy(&e->t, p + 8, 8);
  memcpy(e->m, p + 16, 128);
  memcpy(&e->num_points, p + 144, 4);
  memcpy(&k, p + 148, 4);
  s->off += 152;
  e->points = s->stream + s->off;
  s->off += (size_t)e->num_points * k * 4;
  return s->off <= s->stream_len ? 1 : -1;
}

/* Pushes one pose, lidar or radar event. */
static inline liranet_status scene_push(liranet_context *ctx, const scene_event *e) {
  if (e->kind == 1) return liranet_push_pose(ctx, e->t, e->m);
  if (e->kind == 2) {
    liranet_lidar_sweep s;
    memset(&s, 0, sizeof s);
    s.timestamp_us = e->t;
    memcpy(s.extrinsic, e->m, sizeof e->m);
    s.points = e->points;
    s.num_points = e->num_points;
    s.layout = liranet_lidar_layout_packed_xyzi();
    return liranet_push_lidar(ctx, &s);
  }
  liranet_radar_frame f;
  memset(&f, 0, sizeof f);
  f.timestamp_us = e->t;
  f.sensor_id = e->sensor;
  memcpy(f.extrinsic, e->m, sizeof e->m);
  f.points = e->points;
  f.num_points = e->num_points;
  f.layout = liranet_radar_layout_packed();
  return liranet_push_radar(ctx, &f);
}

static inline void scene_close(scene_file *s) {
  free(s->map);
  free(s->stream);
  memset(s, 0, sizeof *s);
}

#endif
