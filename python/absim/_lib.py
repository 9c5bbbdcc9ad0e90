"""The C library under the binding: libabsim.so.1 through cffi (ABI mode,
so the package is pure Python and needs no compiler).

Which library: $ABSIM_LIBRARY when set (a path), else the checkout's
build/libabsim.so.1 when this package sits in a checkout (python/absim
beside build/), else the installed one by its SONAME."""

import os

from cffi import FFI

# include/absim/controller.h's records, as the C compiler lays them out
# (python/tests/test_controller.py compares every size and offset with the
# compiler's).
CDEF_CONTROLLER = """
typedef struct {
    double t_s;
    double omega_radps[4];
    int brake_switch;
    double P_mc_Pa;
    double ax_mps2;
    double ay_mps2;
    double Pw_Pa[4];
    double P_line_Pa[4];
} absim_sensors;
typedef struct {
    double slip[4];
    double V_ref_mps[4];
    double mu_road[4];
    double mu_nominal;
    double t_analysis_s;
    double zeta_pair;
    int spin;
    double eig_re[3], eig_im[3];
    double t_brake_s;
} absim_truth;
typedef struct {
    double period_s;
    double rw_m;
    double g_mps2;
    double V_eps_mps;
    double V_min_mps;
    double P_arm_Pa;
    double a_dec_g, a_acc_g;
    double slip_threshold_front;
    double slip_threshold_rear;
    double slip_threshold_rear_min;
    double slip_threshold_rear_max;
    double slip_trigger_margin;
    double lam_hi;
    double kappa5;
    double rec_frac;
    int phase4_hold;
    int reference_true;
    double ref_decel_g;
    double zeta_lo, zeta_hi;
    double tau_zeta_s;
    int ebd;
    double ebd_margin;
    double tau_h_s, R_fast_Paps, R_slow_Paps, R_dump_Paps;
    double Pk_Pa, alpha_p;
    double mass_kg, Iw_kgm2;
    double kT_front, kT_rear;
    double Po_front_Pa, Po_rear_Pa;
    double wheel_teeth;
    double analysis_period_s;
} absim_calibration;
typedef struct {
    int valve[4];
    int phase[4];
    double signal[4][4];
} absim_ctrl_output;
typedef struct absim_controller {
    int abi;
    const char *name;
    int nphases;
    const char *const *phase_names;
    const int *phase_roles;
    int nsignals;
    const char *const *signal_names;
    size_t state_bytes;
    void *(*create)(const absim_calibration *cal, const char *args,
                    char *err, size_t errlen);
    int (*tick)(void *state, const absim_sensors *in, const absim_truth *truth,
                absim_ctrl_output *out, char *err, size_t errlen);
    void (*free)(void *state);
} absim_controller;
int absim_config_set_controller(absim_config *c, const absim_controller *desc,
                                const char *args, int truth, char *err, size_t errlen);
"""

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
ffi.cdef(CDEF_CONTROLLER)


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
