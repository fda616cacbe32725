/* Corrupt weights files (issue 11, point 9): each fault answers LIRANET_STATUS_WEIGHTS with its
 * own message, no context is made, and a valid create works afterwards.
 *   test_weights <case> [model.safetensors]
 * The synthetic cases build small safetensors files by hand; the cases "missing_tensor" and
 * "extra_tensor" edit the header of a real model file (skipped without one). */
#include "test_common.h"

#include <stdint.h>
#include <unistd.h>

static char path[256];

static int write_file(const void *data, size_t n) {
  snprintf(path, sizeof path, "/tmp/liranet-test-weights-%d.safetensors", (int)getpid());
  FILE *f = fopen(path, "wb");
  if (!f) return 1;
  size_t w = fwrite(data, 1, n, f);
  fclose(f);
  return w != n;
}

/* A safetensors file: 8-byte little-endian header length, the header, `data`. */
static int write_safetensors(const char *header, const void *data, size_t data_bytes, uint64_t claimed_len) {
  size_t h = strlen(header);
  size_t n = 8 + h + data_bytes;
  unsigned char *buf = (unsigned char *)malloc(n);
  uint64_t len = claimed_len ? claimed_len : (uint64_t)h;
  for (int i = 0; i < 8; ++i) buf[i] = (unsigned char)(len >> (8 * i));
  memcpy(buf + 8, header, h);
  if (data_bytes) memcpy(buf + 8 + h, data, data_bytes);
  int rc = write_file(buf, n);
  free(buf);
  return rc;
}

/* Creating a context from the file fails with LIRANET_STATUS_WEIGHTS, saying `needle`. */
static int refused(const char *needle) {
  liranet_context *ctx = (liranet_context *)0x1;
  CHECK_STATUS(liranet_context_create(NULL, path, &ctx), LIRANET_STATUS_WEIGHTS);
  CHECK(ctx == NULL);
  const char *m = liranet_last_error();
  if (strstr(m, needle) == NULL || strstr(m, path) == NULL) {
    fprintf(stderr, "message \"%s\" lacks \"%s\" or the path\n", m, needle);
    return 1;
  }
  unlink(path);
  /* Still usable. */
  CHECK_STATUS(liranet_context_create(NULL, NULL, &ctx), LIRANET_STATUS_OK);
  liranet_context_destroy(ctx);
  return 0;
}

static int test_truncated_length(void) {
  unsigned char five[5] = {1, 2, 3, 4, 5};
  CHECK(write_file(five, sizeof five) == 0);
  return refused("truncated file: 5 bytes");
}

static int test_bad_header_length(void) {
  const char *h = "{\"a\":{\"dtype\":\"F32\",\"shape\":[1],\"data_offsets\":[0,4]}}";
  float v = 1.0f;
  CHECK(write_safetensors(h, &v, 4, (uint64_t)1 << 40) == 0);
  return refused("bad header length 1099511627776");
}

static int test_truncated_header(void) {
  const char *h = "{\"a\":{\"dtype\":\"F32\",\"shape\":[1],\"data_offsets\":[0,4]}}";
  CHECK(write_safetensors(h, NULL, 0, strlen(h) + 100) == 0);
  return refused("truncated file: the header length says");
}

static int test_header_not_json(void) {
  const char *h = "{\"a\":{\"dtype\":\"F32\",\"shape\":[1],\"data_offsets\":[0,4]}";
  float v = 1.0f;
  CHECK(write_safetensors(h, &v, 4, 0) == 0);
  return refused("bad header: the");
}

static int test_truncated_data(void) {
  const char *h = "{\"a\":{\"dtype\":\"F32\",\"shape\":[4],\"data_offsets\":[0,16]}}";
  float v[2] = {1.0f, 2.0f}; /* 8 of the 16 bytes */
  CHECK(write_safetensors(h, v, sizeof v, 0) == 0);
  return refused("truncated file: tensor a needs bytes [0, 16) of the data section, which holds 8 bytes");
}

static int test_wrong_dtype(void) {
  const char *h = "{\"a\":{\"dtype\":\"F16\",\"shape\":[2],\"data_offsets\":[0,4]}}";
  unsigned char d[4] = {0, 60, 0, 60};
  CHECK(write_safetensors(h, d, 4, 0) == 0);
  return refused("wrong dtype: tensor a is F16, liranet weights are F32");
}

static int test_non_finite(void) {
  const char *h = "{\"a\":{\"dtype\":\"F32\",\"shape\":[3],\"data_offsets\":[0,12]}}";
  float v[3] = {1.0f, 2.0f, NAN};
  CHECK(write_safetensors(h, v, sizeof v, 0) == 0);
  if (refused("non-finite value: tensor a element 2 is NaN")) return 1;
  v[2] = 0.0f;
  v[0] = -INFINITY;
  CHECK(write_safetensors(h, v, sizeof v, 0) == 0);
  return refused("non-finite value: tensor a element 0 is -inf");
}

static int test_shape_mismatch(void) {
  const char *h = "{\"a\":{\"dtype\":\"F32\",\"shape\":[2,2],\"data_offsets\":[0,12]}}";
  float v[3] = {1.0f, 2.0f, 3.0f};
  CHECK(write_safetensors(h, v, sizeof v, 0) == 0);
  return refused("do not hold the [2, 2] F32 values of its shape");
}

/* ---- edits of a real model file ------------------------------------------------------------ */

static unsigned char *model;
static size_t model_bytes;

static int read_model(const char *p) {
  FILE *f = fopen(p, "rb");
  if (!f) return 1;
  fseek(f, 0, SEEK_END);
  model_bytes = (size_t)ftell(f);
  fseek(f, 0, SEEK_SET);
  model = (unsigned char *)malloc(model_bytes);
  size_t r = fread(model, 1, model_bytes, f);
  fclose(f);
  return r != model_bytes;
}

static uint64_t header_len(void) {
  uint64_t n = 0;
  for (int i = 0; i < 8; ++i) n |= (uint64_t)model[i] << (8 * i);
  return n;
}

static int test_truncated_model(void) {
  CHECK(write_file(model, model_bytes / 2) == 0);
  return refused("truncated file: tensor");
}

/* Renames one tensor (same length, so every offset stays): the network misses the old name and
 * does not know the new one. */
static int test_missing_tensor(void) {
  uint64_t h = header_len();
  unsigned char *copy = (unsigned char *)malloc(model_bytes);
  memcpy(copy, model, model_bytes);
  char *hdr = (char *)copy + 8;
  char *w = NULL;
  for (uint64_t i = 0; i + 8 < h; ++i) {
    if (memcmp(hdr + i, ".weight\"", 8) == 0) {
      w = hdr + i;
      break;
    }
  }
  CHECK(w != NULL);
  char *start = w;
  while (start > hdr && start[-1] != '"') --start;
  char name[256];
  size_t len = (size_t)(w + 7 - start);
  CHECK(len < sizeof name);
  memcpy(name, start, len);
  name[len] = 0;
  w[6] = 'X'; /* ".weight" -> ".weighX" */
  size_t at = 8 + (size_t)(w - hdr) + 6;
  CHECK(write_file(copy, model_bytes) == 0);
  free(copy);
  char want[300];
  snprintf(want, sizeof want, "missing tensor %s", name);
  if (refused(want)) return 1;
  name[len - 1] = 'X';
  snprintf(want, sizeof want, "unexpected tensor %s", name);
  /* The same file again, for its second message. */
  copy = (unsigned char *)malloc(model_bytes);
  memcpy(copy, model, model_bytes);
  copy[at] = 'X';
  CHECK(write_file(copy, model_bytes) == 0);
  free(copy);
  return refused(want);
}

/* Adds a tensor the network does not have, its 4 bytes appended to the data section. */
static int test_extra_tensor(void) {
  uint64_t h = header_len();
  const char *add = "\"liranet_test_extra\":{\"dtype\":\"F32\",\"shape\":[1],\"data_offsets\":[%llu,%llu]},";
  unsigned long long data = (unsigned long long)(model_bytes - 8 - h);
  char entry[200];
  int e = snprintf(entry, sizeof entry, add, data, data + 4);
  size_t n = model_bytes + (size_t)e + 4;
  unsigned char *buf = (unsigned char *)malloc(n);
  uint64_t nh = h + (uint64_t)e;
  for (int i = 0; i < 8; ++i) buf[i] = (unsigned char)(nh >> (8 * i));
  buf[8] = '{';
  memcpy(buf + 9, entry, (size_t)e);
  memcpy(buf + 9 + e, model + 9, model_bytes - 9); /* the rest of the header and the data */
  float one = 1.0f;
  memcpy(buf + n - 4, &one, 4);
  CHECK(write_file(buf, n) == 0);
  free(buf);
  if (refused("unexpected tensor liranet_test_extra")) return 1;
  return 0;
}

typedef struct {
  const char *name;
  int (*fn)(void);
  int needs_model;
} test_case;

static const test_case TESTS[] = {
    {"truncated_length", test_truncated_length, 0},
    {"bad_header_length", test_bad_header_length, 0},
    {"truncated_header", test_truncated_header, 0},
    {"header_not_json", test_header_not_json, 0},
    {"truncated_data", test_truncated_data, 0},
    {"wrong_dtype", test_wrong_dtype, 0},
    {"non_finite", test_non_finite, 0},
    {"shape_mismatch", test_shape_mismatch, 0},
    {"truncated_model", test_truncated_model, 1},
    {"missing_tensor", test_missing_tensor, 1},
    {"extra_tensor", test_extra_tensor, 1},
};

int main(int argc, char **argv) {
  size_t n = sizeof TESTS / sizeof TESTS[0];
  const char *which = argc > 1 ? argv[1] : "all";
  if (argc > 2 && read_model(argv[2])) {
    fprintf(stderr, "cannot read %s\n", argv[2]);
    return 2;
  }
  int failed = 0, ran = 0;
  for (size_t i = 0; i < n; ++i) {
    if (strcmp(which, "all") != 0 && strcmp(which, TESTS[i].name) != 0) continue;
    if (TESTS[i].needs_model && !model) continue;
    ++ran;
    int rc = TESTS[i].fn();
    printf("%s %s\n", rc ? "FAIL" : "ok  ", TESTS[i].name);
    failed += rc != 0;
  }
  free(model);
  if (ran == 0) {
    fprintf(stderr, "no test named %s (or it needs a model file)\n", which);
    return 2;
  }
  return failed ? 1 : 0;
}
