"""The C library under the binding: libabsim.so.1 through cffi (ABI mode,
so the package is pure Python and needs no compiler).

Which library: $ABSIM_LIBRARY when set (a path), else the checkout's
build/libabsim.so.1 when this package sits in a checkout (python/absim
beside build/), else the installed one by its SONAME."""

import os

from cffi import FFI

CDEF = """
const char *absim_version(void);
int absim_api_version(void);

typedef struct absim_config absim_config;
absim_config *absim_config_load(const char *preset, const char *const *sets,
                                int nsets, char *err, size_t errlen);
void absim_config_free(absim_config *c);
const char *absim_config_name(const absim_config *c);
int absim_presets(void (*each)(void *ctx, const char *name, const char *description,
                               const char *origin),
                  void *ctx, char *err, size_t errlen);

typedef struct absim_run absim_run;
enum { ABSIM_RUNNING = 0, ABSIM_STOPPED = 1, ABSIM_END = 2, ABSIM_FAILED = -1 };
absim_run *absim_run_new(const absim_config *c, char *err, size_t errlen);
void absim_run_free(absim_run *r);
typedef int (*absim_sample_fn)(void *ctx, const double *values, int ncolumns);
void absim_run_on_sample(absim_run *r, absim_sample_fn fn, void *ctx);
int absim_run_step(absim_run *r);
int absim_run_advance(absim_run *r, double t_s);
int absim_run_to_end(absim_run *r);
int absim_run_done(const absim_run *r);
const char *absim_run_error(const absim_run *r);
double absim_run_time(const absim_run *r);
int absim_run_sample(const absim_run *r, double *values);
int absim_sample_columns(void);
const char *absim_sample_column(int i);
void absim_run_set_pedal_kgf(absim_run *r, double kgf);
void absim_run_set_steer_deg(absim_run *r, double road_wheel_deg);
void absim_run_set_mu(absim_run *r, double mu);
int absim_run_set_abs_mode(absim_run *r, const char *mode, char *err, size_t errlen);
char *absim_run_summary_json(const absim_run *r);
double absim_run_metric(const absim_run *r, const char *name);

typedef struct absim_snapshot absim_snapshot;
absim_snapshot *absim_run_snapshot(const absim_run *r, char *err, size_t errlen);
void absim_snapshot_free(absim_snapshot *s);
double absim_snapshot_time(const absim_snapshot *s);
int absim_run_restore(absim_run *r, const absim_snapshot *s, char *err, size_t errlen);

void free(void *);
"""

ffi = FFI()
ffi.cdef(CDEF)


def _library_path():
    env = os.environ.get("ABSIM_LIBRARY")
    if env:
        return env
    here = os.path.dirname(os.path.abspath(__file__))
    checkout = os.path.join(here, "..", "..", "build", "libabsim.so.1")
    if os.path.exists(checkout):
        return os.path.normpath(checkout)
    return "libabsim.so.1"


lib = ffi.dlopen(_library_path())
