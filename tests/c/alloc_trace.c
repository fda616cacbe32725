/* alloc_trace: an LD_PRELOAD library that counts a process's large heap allocations by call site.
 *
 *   LIRANET_ALLOC_TRACE_OUT=PREFIX [LIRANET_ALLOC_TRACE_MIN=32768] [LIRANET_ALLOC_TRACE_AFTER_S=60] \
 *     LD_PRELOAD=.../liblr_alloc_trace.so program ...
 *
 * Every malloc, calloc, realloc and aligned allocation of at least MIN bytes is counted against
 * its call site (the eight return addresses above it, with the module and offset of each); at
 * exit the table goes to PREFIX.PID, one line per site: the count and bytes over the whole run and
 * over its steady part (after AFTER_S seconds), the smallest and largest size, the frames.
 * scripts/alloc_report.py turns it into rates per site, symbolised against an unstripped copy of
 * the library. The soak (scripts/soak.sh) runs under it to measure and gate the library's heap
 * churn in steady state: blocks allocated and freed at a high rate, of varying sizes, from
 * several threads, are what made a long-running heap grow (docs/SOAK.md, vendor/README.md).
 * Costs a backtrace per large allocation: a few microseconds each.
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <execinfo.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
extern void __libc_free(void *);
extern void *__libc_memalign(size_t, size_t);

#define SITES 4096
#define DEPTH 8

typedef struct {
  void *pc[DEPTH];
  int n;
  unsigned long count, steady_count;
  unsigned long long bytes, steady_bytes;
  size_t min, max;
} site;

static site sites[SITES];
static unsigned long dropped; /* calls that found the table full */
static pthread_mutex_t mu = PTHREAD_MUTEX_INITIALIZER;
static __thread int inside __attribute__((tls_model("initial-exec"))); /* backtrace() may allocate: no recursion */
static double t0, after_s = 60.0;
static size_t min_bytes = 32768;

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* Not inlined: the two frames dropped below are this function and the allocation wrapper. */
__attribute__((noinline)) static void note(size_t size) {
  if (size < min_bytes || inside || t0 == 0.0) return;
  inside = 1;
  void *pc[DEPTH + 2];
  int n = backtrace(pc, DEPTH + 2) - 2; /* drop note() and the wrapper */
  if (n < 0) n = 0;
  void **p = pc + 2;
  uint64_t h = 1469598103934665603ULL;
  for (int i = 0; i < n; i++) h = (h ^ (uint64_t)(uintptr_t)p[i]) * 1099511628211ULL;
  int steady = now() - t0 >= after_s;
  pthread_mutex_lock(&mu);
  int done = 0;
  for (unsigned k = 0; k < SITES && !done; k++) {
    site *s = &sites[(h + k) % SITES];
    if (s->count == 0) {
      memcpy(s->pc, p, (size_t)n * sizeof(void *));
      s->n = n;
      s->min = size;
    } else if (s->n != n || memcmp(s->pc, p, (size_t)n * sizeof(void *)) != 0) {
      continue;
    }
    s->count++;
    s->bytes += size;
    if (steady) {
      s->steady_count++;
      s->steady_bytes += size;
    }
    if (size < s->min) s->min = size;
    if (size > s->max) s->max = size;
    done = 1;
  }
  if (!done) dropped++;
  pthread_mutex_unlock(&mu);
  inside = 0;
}

void *malloc(size_t n) {
  note(n);
  return __libc_malloc(n);
}
void *calloc(size_t a, size_t b) {
  note(b != 0 && a > (size_t)-1 / b ? (size_t)-1 : a * b);
  return __libc_calloc(a, b);
}
void *realloc(void *p, size_t n) {
  note(n);
  return __libc_realloc(p, n);
}
void free(void *p) { __libc_free(p); }
int posix_memalign(void **out, size_t align, size_t n) {
  note(n);
  void *p = __libc_memalign(align, n);
  if (!p) return 12; /* ENOMEM */
  *out = p;
  return 0;
}
void *aligned_alloc(size_t align, size_t n) {
  note(n);
  return __libc_memalign(align, n);
}
void *memalign(size_t align, size_t n) {
  note(n);
  return __libc_memalign(align, n);
}

__attribute__((constructor)) static void start(void) {
  void *warm[2];
  inside = 1;
  backtrace(warm, 2); /* loads libgcc_s now, not inside an allocation */
  inside = 0;
  const char *m = getenv("LIRANET_ALLOC_TRACE_MIN"), *a = getenv("LIRANET_ALLOC_TRACE_AFTER_S");
  if (m) min_bytes = (size_t)strtoull(m, NULL, 10);
  if (a) after_s = atof(a);
  t0 = now();
}

__attribute__((destructor)) static void finish(void) {
  inside = 1;
  const char *o = getenv("LIRANET_ALLOC_TRACE_OUT");
  char path[4096];
  snprintf(path, sizeof path, "%s.%d", o ? o : "alloc_trace", (int)getpid());
  FILE *f = fopen(path, "w");
  if (!f) return;
  pthread_mutex_lock(&mu); /* other threads may still be allocating */
  double el = now() - t0;
  fprintf(f, "# alloc_trace elapsed_s %.3f steady_s %.3f min_bytes %zu dropped %lu\n", el, el > after_s ? el - after_s : 0.0, min_bytes, dropped);
  for (int i = 0; i < SITES; i++) {
    site *s = &sites[i];
    if (!s->count) continue;
    fprintf(f, "site %lu %llu %lu %llu %zu %zu :", s->count, s->bytes, s->steady_count, s->steady_bytes, s->min, s->max);
    for (int k = 0; k < s->n; k++) {
      Dl_info d;
      if (dladdr(s->pc[k], &d) && d.dli_fname) {
        const char *b = strrchr(d.dli_fname, '/');
        fprintf(f, " %s+0x%lx", b ? b + 1 : d.dli_fname, (unsigned long)((char *)s->pc[k] - (char *)d.dli_fbase));
      } else {
        fprintf(f, " ?+%p", s->pc[k]);
      }
    }
    fprintf(f, "\n");
  }
  pthread_mutex_unlock(&mu);
  fclose(f);
}
