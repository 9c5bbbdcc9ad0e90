/*
 * abs_ecu.h - the adaptive ABS controller (abs.mode = adaptive, man absim(1)
 * "ADAPTIVE ABS") and its interface to the car.  Self-contained on purpose:
 * this header includes nothing of absim, and src/abs_adaptive.c includes
 * only this header and <math.h>.  What the controller can know is exactly
 * what abs_ecu_input holds - the signals an ECU measures - plus its own
 * calibration (abs_ecu_params) and its own memory (abs_ecu_state).  It
 * never sees the road's mu, the true vehicle speed, the true slip or the
 * simulated wheel pressure; the one exception is the optional ground-speed
 * sensor (an optical sensor of a test car), used only with abs.reference =
 * true so that the bench can compare every mode with a true reference.
 *
 * Wheels in the order FL, FR, RL, RR; SI units.
 */
#ifndef ABSIM_ABS_ECU_H
#define ABSIM_ABS_ECU_H

#define ABS_ECU_NWHEELS 4

/* Valve commands, the same numbers as abs_valve of abs.h (doc/model.md 7.5). */
enum {
	ABS_ECU_APPLY = 0, ABS_ECU_FAST = 1, ABS_ECU_SLOW = 2, ABS_ECU_HOLD = 3,
	ABS_ECU_DUMP = 4
};

/* Phases, the same numbers as abs_phase of abs.h: 1 build / passive,
 * 2 step (pulsed build), 3 dump, 4 hold, 5 fast re-apply. */
enum {
	ABS_ECU_PH_BUILD = 1, ABS_ECU_PH_STEP = 2, ABS_ECU_PH_DUMP = 3,
	ABS_ECU_PH_HOLD = 4, ABS_ECU_PH_REAPPLY = 5
};

/* Rear select-low: never, always, or while split mu is detected. */
enum { ABS_ECU_SL_OFF = 0, ABS_ECU_SL_ON = 1, ABS_ECU_SL_SPLIT = 2 };

/* What the ECU measures at a tick. */
typedef struct {
	double t_s;                                /* ECU clock                      */
	double omega_radps[ABS_ECU_NWHEELS];       /* wheel-speed sensors            */
	int brake_switch;                          /* brake-light switch closed      */
	int have_pmc;                              /* master-cylinder pressure sensor fitted */
	double P_mc_Pa;                            /* its reading (have_pmc)         */
	int have_ax;                               /* longitudinal accelerometer fitted */
	double ax_mps2;                            /* its reading, + forward (have_ax) */
	int have_ground;                           /* ground-speed sensor (reference = true) */
	double V_ground_mps[ABS_ECU_NWHEELS];      /* its reading at each wheel      */
} abs_ecu_input;

/* Calibration: constants an ECU is programmed with. */
typedef struct {
	double period_s;        /* Ts                                           */
	double rw_m;            /* rolling radius (wheel-speed scaling)          */
	double V_eps_mps;       /* floor of the slip's denominator               */
	double V_min_mps;       /* passive below this reference speed            */
	double P_arm_Pa;        /* passive below this master-cylinder pressure   */
	/* the ECU's own hydraulic model (the modulator law it assumes) */
	double tau_h_s, R_fast_Paps, R_slow_Paps, R_dump_Paps;
	double P_line_assumed_Pa;  /* line pressure assumed without a pmc sensor */
	double Pk_Pa, alpha_p;  /* proportioning valve knee and ratio (its model) */
	int ebd;                /* 1: rear line unproportioned, EBD governs it   */
	double ebd_margin;      /* EBD: hold while lam_rear > lam_front + this    */
	/* thresholds: interpolated in the estimated deceleration a_est between
	 * a_lo (-> *_lo) and a_hi (-> *_hi), in g */
	double a_lo_g, a_hi_g;
	double lam_front_lo, lam_front_hi;   /* front slip threshold lam1_f     */
	double lam_rear_lo, lam_rear_hi;     /* rear slip threshold lam1_r      */
	double R_step_lo_Paps, R_step_hi_Paps;  /* step (pulsed) build rate     */
	double a_dec_margin_g;  /* -a threshold = a_est + this                   */
	double a_dec_g;         /* -a threshold without adaptation; its floor    */
	double a_acc_g;         /* +a threshold                                  */
	double dlam_trigger;    /* slip-only trigger margin above lam1           */
	double lam_hi;          /* absolute slip limit                           */
	double rec_frac;        /* RECOVERED when lam < rec_frac lam1            */
	double kappa;           /* fast re-apply to kappa P_mem                  */
	double dump_floor;      /* dump at most to dump_floor P_mem               */
	double a_ref_margin_g;  /* reference slope = a_est + this                */
	double a_ref_min_g, a_ref_max_g;  /* bounds of the reference slope       */
	double tau_a_s;         /* filter time constant of a_est                 */
	double t_step_ramp_s;   /* step phase: the rate grows by R_step every this
	                           long without a lock; 0 = constant rate        */
	double t_unsupported_s; /* estimated reference: no wheel set it for this
	                           long -> a support pulse on the faster rear     */
	double t_pulse_max_s;   /* longest support pulse                          */
	/* the brake-force model a_est comes from without an accelerometer:
	 * torque per pressure above push-out, front and rear (N m/Pa), the
	 * push-out pressures, the wheel inertia and the car's mass */
	double kT_front, kT_rear, Po_front_Pa, Po_rear_Pa, Iw_kgm2, mass_kg;
	int select_low;         /* ABS_ECU_SL_*: rear axle select-low            */
	double split_ratio;     /* split mu: front memories differ by this factor */
	double t_split_s;       /* or one front cycles this long, the other not   */
	int gma;                /* 1: yaw-moment build-up delay on the fronts    */
	double gma_margin_Pa;   /* front pressure difference allowed at once     */
	double R_gma_Paps;      /* and its growth rate from the first cycle      */
	/* ingredients, switchable for the bench (all 1 by default) */
	int use_memory;         /* pressure memory                               */
	int use_adapt;          /* threshold and rate adaptation to a_est        */
} abs_ecu_params;

/* The ECU's memory, plain data (copied with the sim's snapshot). */
typedef struct {
	int phase[ABS_ECU_NWHEELS];
	int valve[ABS_ECU_NWHEELS];             /* command in force since the last tick */
	int cycles[ABS_ECU_NWHEELS];            /* entries into the dump phase from 1, 2, 5 */
	int passive[ABS_ECU_NWHEELS];
	double omega_prev[ABS_ECU_NWHEELS];
	int have_prev;
	double aw_mps2[ABS_ECU_NWHEELS];        /* wheel acceleration (7.1)     */
	double lam[ABS_ECU_NWHEELS];            /* slip seen                    */
	double V_ref_mps[ABS_ECU_NWHEELS];      /* reference speed at the wheel  */
	double V_ref_est_mps;                   /* estimated reference (no ground sensor) */
	double P_est_Pa[ABS_ECU_NWHEELS];       /* estimated wheel pressure      */
	double P_mem_Pa[ABS_ECU_NWHEELS];       /* pressure memory (0 = none yet) */
	double t_mem_s[ABS_ECU_NWHEELS];        /* time of the first memory      */
	double P_goal_Pa[ABS_ECU_NWHEELS];      /* step phase: pressure aimed at */
	int reacc[ABS_ECU_NWHEELS];             /* aw passed +a since the dump    */
	double t_step_s[ABS_ECU_NWHEELS];       /* entry into the step phase      */
	double P_line_Pa[2];                    /* line pressures assumed at the last tick: front, rear */
	double a_est_mps2;                      /* estimated deceleration (> 0 braking) */
	double a_ref_mps2;                      /* reference slope in force      */
	double t_last_sup_s;                    /* last tick a wheel set V_ref   */
	int support;                            /* rear wheel in a support pulse, -1 none */
	int split;                              /* split mu detected             */
	double t_pulse_s;                       /* its start                     */
	int pulse_rose;                         /* its wheel has accelerated     */
	double lam1[ABS_ECU_NWHEELS];           /* slip thresholds in force      */
	double a_dec_mps2;                      /* -a threshold in force         */
	double R_step_Paps;                     /* step rate in force            */
	double t_prev_s;
} abs_ecu_state;

/* The defaults of man absim(1) ADAPTIVE ABS (period, rw, V_eps and the
 * hydraulic model to be copied in by the caller). */
void abs_ecu_params_default(abs_ecu_params *p);

/* Start: phase 1, APPLY, no memory, a_est 0; omega0 the first samples,
 * V0 the start of the estimated reference. */
void abs_ecu_init(const abs_ecu_params *p, abs_ecu_state *s,
                  const double omega0[ABS_ECU_NWHEELS], double V0_mps);

/* One tick: the valve commands from now to the next tick, in s->valve.
 * Returns a bit mask of the wheels whose command changed. */
unsigned abs_ecu_tick(const abs_ecu_params *p, abs_ecu_state *s, const abs_ecu_input *in);

/* The EBD rule shared by every mode: a rear wheel's pressure is held while
 * its slip exceeds the mean front slip by more than margin. */
static inline int abs_ebd_hold(double lam_rear, double lam_fl, double lam_fr, double margin)
{
	return lam_rear > 0.5 * (lam_fl + lam_fr) + margin;
}

#endif
