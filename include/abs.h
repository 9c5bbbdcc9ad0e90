/*
 * abs.h - the per-wheel phase-logic ABS controller (doc/model.md section 7), the
 * hydraulic modulator law (7.5) and the improved, eigenvalue-driven rear
 * slip threshold (section 8).  Pure: the controller is a state machine over
 * a plain state struct that the caller owns; abs_tick() is called once per
 * controller period Ts with the sensed signals at that instant.
 */
#ifndef ABSIM_ABS_H
#define ABSIM_ABS_H

#include "absim.h"
#include "abs_ecu.h"
#include "absim/controller.h"

#define ABS_NWHEELS ABSIM_NWHEELS

/* abs.mode: the rows of the controller table (abs_ctrl.h), in its order. */
typedef enum {
	ABS_OFF = 0, ABS_FIXED = 1, ABS_VARIABLE = 2, ABS_ADAPTIVE = 3, ABS_PLUGIN = 4
} abs_mode;
#define ABS_NMODES 5
#define ABS_PLUGIN_PATH_MAX 512   /* abs.plugin, resolved                  */
#define ABS_PLUGIN_ARGS_MAX 256   /* abs.plugin_args                       */
typedef enum { ABS_REF_TRUE = 0, ABS_REF_ESTIMATED = 1 } abs_reference;

/* Valve commands (doc/model.md 7.5). */
typedef enum {
	VALVE_APPLY = 0, VALVE_FAST = 1, VALVE_SLOW = 2, VALVE_HOLD = 3, VALVE_DUMP = 4
} abs_valve;

/* Phases (doc/model.md 7.4): 0 no ABS, 1 build/passive, 2 slow build,
 * 3 reduction, 4 re-acceleration, 5 fast re-apply. */
typedef enum {
	ABS_PHASE_NONE = 0, ABS_PHASE_BUILD = 1, ABS_PHASE_SLOW = 2,
	ABS_PHASE_DUMP = 3, ABS_PHASE_REACCEL = 4, ABS_PHASE_REAPPLY = 5
} abs_phase;

typedef struct {
	abs_mode mode;
	abs_reference reference;
	double period_s;            /* Ts, controller sample period            */
	double a_dec_g;             /* -a threshold, in g (> 0)                 */
	double a_acc_g;             /* +a threshold, in g                       */
	double slip_threshold_front;     /* lam1_f                             */
	double slip_threshold_rear;      /* lam1_r, fixed mode                 */
	double slip_threshold_rear_min;  /* lam_r,min, variable mode           */
	double slip_threshold_rear_max;  /* lam_r,max, variable mode           */
	double dlam_trigger;        /* dlam_s of 7.3: slip-only trigger margin
	                               above lam1 (key abs.slip_trigger_margin) */
	double lam_hi;              /* absolute slip limit                      */
	double kappa5;              /* fast re-apply target, fraction of P_dump */
	double rec_frac;            /* RECOVERED when lam < rec_frac lam1       */
	double V_min_mps;           /* passive below this reference speed       */
	double P_arm_Pa;            /* passive below this line pressure         */
	int phase4_hold;            /* 1: phase 4 holds instead of dumping      */
	double tau_h_s;             /* modulator lag                            */
	double R_fast_Paps;         /* fast build rate, Pa/s                    */
	double R_slow_Paps;         /* slow build rate, Pa/s                    */
	double R_dump_Paps;         /* dump rate, Pa/s                          */
	double zeta_lo, zeta_hi;    /* damping mapping bounds (8.2)             */
	double sigma_spin;          /* spin margin, 1/s (9.3)                   */
	double tau_zeta_s;          /* damping filter time constant (8.1)       */
	double V_eps_mps;           /* V_eps of (7.2): floor of the slip's
	                               denominator; sim copies solver.v_eps_mps */
	double ref_decel_g;         /* estimated reference: a_ref in g; <= 0 = auto:
	                               mu_road g (abs.c reference_decel)       */
	/* EBD (brake.proportioning = ebd; sim copies it into ebd): the rear line
	 * carries the master-cylinder pressure and the rear valves hold while
	 * the rear slip exceeds the mean front slip by ebd_margin (every mode) */
	int ebd;
	double ebd_margin;          /* abs.ebd_margin                           */
	double Pk_Pa, alpha_p;      /* the proportioning law, for the adaptive
	                               ECU's line model; sim copies brake's     */
	/* sensors */
	double wheel_teeth;         /* 0 = ideal wheel-speed sensor; else teeth
	                               per revolution (doc/model.md 7.2 [X])        */
	int sensor_ax;              /* adaptive: longitudinal accelerometer     */
	int sensor_pmc;             /* adaptive: master-cylinder pressure sensor */
	abs_ecu_params ecu;         /* adaptive calibration (abs_ecu.h); its
	                               period, radius, thresholds shared with
	                               the keys above are filled per tick      */
	double rw_m;                /* rolling radius; sim copies vehicle.rw_m */
	double analysis_dt_s;       /* stability-analysis interval; sim copies
	                               solver.stab_dt_s                         */
	/* abs.mode = plugin (man absim-controller.3): the shared object (a
	 * relative path given in a preset file is resolved against that file's
	 * directory when it is read), its argument string, whether it gets the
	 * truth record, and the file that named it ("" for the command line:
	 * a plugin named by a file needs --allow-plugins) */
	char plugin[ABS_PLUGIN_PATH_MAX];
	char plugin_args[ABS_PLUGIN_ARGS_MAX];
	int plugin_truth;
	char plugin_from[ABS_PLUGIN_PATH_MAX];
} abs_params;

/* A tick's inputs are the two records of include/absim/controller.h:
 * absim_sensors (what an ECU measures) and absim_truth (what only the
 * simulation knows); the built-in controllers read exactly those. */

/* The toothed-wheel speed sensor (doc/model.md 7.2 [X]): N teeth per
 * revolution, the wheel angle integrated trapezoidally between ticks, edge
 * times interpolated within a tick; the speed reported at a tick is
 *   omega = (edges since the last edge of the previous tick) dphi / (time
 *           between those edges),  dphi = 2 pi / N,
 * and without a new edge min(previous value, dphi / (t - t_last_edge)). */
typedef struct {
	double phi_rad[ABS_NWHEELS];      /* integrated wheel angle             */
	double omega_prev[ABS_NWHEELS];   /* true speed at the last tick        */
	double n_edge[ABS_NWHEELS];       /* index of the last edge             */
	double t_edge[ABS_NWHEELS];       /* its time                           */
	double omega_meas[ABS_NWHEELS];   /* last reported speed                */
	double t_prev;
} abs_tooth_sensor;

typedef struct {
	abs_phase phase[ABS_NWHEELS];
	abs_valve valve[ABS_NWHEELS];
	double P_dump_Pa[ABS_NWHEELS];
	double omega_prev[ABS_NWHEELS];
	int have_prev;                    /* 0 before the first tick            */
	int cycles[ABS_NWHEELS];          /* entries into phase 3               */
	int passive[ABS_NWHEELS];         /* 1 while the passive condition holds */
	double aw_mps2[ABS_NWHEELS];      /* last wheel acceleration (7.1)      */
	double lam[ABS_NWHEELS];          /* last controller slip (7.2)         */
	double V_ref_mps[ABS_NWHEELS];    /* last reference speed               */
	double V_ref_est_mps;             /* estimated reference speed state    */
	double lam1_rear;                 /* rear threshold in force            */
	double zeta_f;                    /* filtered damping ratio (8.1)       */
	int zeta_init;                    /* 0 until the first update           */
	abs_ecu_state ecu;                /* adaptive mode: the ECU's memory    */
	abs_tooth_sensor tooth;           /* wheel_teeth > 0: the sensor's state */
	/* abs.mode = plugin: its named signals at the last tick (NaN: none)
	 * and the index of its "threshold" signal (-1: none) */
	double sig[ABS_NWHEELS][ABSIM_CTRL_MAX_SIGNALS];
	int sig_threshold;
} abs_state;

/* Start of a run (doc/model.md 14.5): phase 1, APPLY, previous samples omega0,
 * rear threshold lam_r,min (variable) or lam1_r (fixed); V0 starts the
 * estimated reference. */
void abs_init(const abs_params *p, abs_state *s, const double omega0[ABS_NWHEELS],
              double V0_mps);

/* One controller tick (doc/model.md 7.4, order of work).  Does nothing to the
 * phases when mode is ABS_OFF (phase stays 0).  Returns a bit mask of the
 * wheels whose valve command changed. */
unsigned abs_tick(const abs_params *p, abs_state *s, const absim_sensors *in,
                  const absim_truth *tr);

/* 1 when abs_tick reads the truth record with these keys: the true
 * reference (abs.reference = true), the automatic reference slope from the
 * road's mu (abs.ref_decel_g = 0); the variable threshold's damping ratio
 * comes through abs_update_threshold. */
int abs_thesis_truth(const abs_params *p);

/* Improved ABS (8.1)-(8.3): update the rear threshold from the lateral-yaw
 * damping ratio zeta_pair (NaN is ignored) and the spin flag; dt_s is the
 * update interval (10 ms).  No effect unless mode is ABS_VARIABLE (the
 * variable controller's analysis hook, ctrl_variable.c). */
void abs_update_threshold(const abs_params *p, abs_state *s, double zeta_pair,
                          int spin, double dt_s);

/* The toothed-wheel sensor: start at time t0 with the wheel speeds omega0;
 * sample at t > t0 from the true speeds, writing the sensed ones. */
void abs_tooth_init(const abs_params *p, abs_tooth_sensor *ts, double t0_s,
                    const double omega0[ABS_NWHEELS]);
void abs_tooth_sample(const abs_params *p, abs_tooth_sensor *ts, double t_s,
                      const double omega_true[ABS_NWHEELS], double omega_out[ABS_NWHEELS]);

/* The calibration record of include/absim/controller.h from the run's
 * abs parameters (the sim fills the car's fields into p first:
 * abs_params_of_run): what a plugin's create() gets, and what the adaptive
 * ECU's calibration is taken from. */
void abs_calibration(const abs_params *p, absim_calibration *c);

/* The adaptive ECU's calibration: p->ecu with the shared keys (period,
 * thresholds a_dec/a_acc, dlam, lam_hi, rec_frac, V_min, P_arm, the
 * modulator law, proportioning, EBD) filled in from abs_calibration, and
 * the rolling radius. */
void abs_ecu_calibration(const abs_params *p, double rw_m, abs_ecu_params *out);

/* Modulator law (7.5) of a valve command as a rate-limited lag:
 * dPw/dt = clamp((P - Pw)/tau_h, -dn, up), P the line pressure (to_line)
 * or 0, up and dn >= 0 (Pa/s, INFINITY: no limit). */
typedef struct {
	int to_line;
	double up, dn;
} abs_modulator_law;
void abs_modulator_law_of(const abs_params *p, abs_valve v, abs_modulator_law *law);

/* Modulator law (7.5): dPw/dt for a valve command. */
double abs_modulator_rate(const abs_params *p, abs_valve v, double Pw_Pa,
                          double P_line_Pa);

/* Slip threshold lam1 of wheel k in force. */
double abs_threshold(const abs_params *p, const abs_state *s, int k);

const char *abs_phase_name(abs_phase ph);   /* "build", "slow", "dump", ... */
const char *abs_valve_name(abs_valve v);
/* "off", "fixed", ...: the name of m's row in the controller table
 * (abs_ctrl.c), "?" outside it */
const char *abs_mode_name(abs_mode m);

#endif
