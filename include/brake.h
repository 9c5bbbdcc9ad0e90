/*
 * brake.h - the hydraulic brake chain (doc/model.md section 6): pedal first-order
 * rise, pedal linkage, vacuum booster, master cylinder, proportioning valve,
 * wheel-cylinder torque.  Pure functions, SI units.
 */
#ifndef ABSIM_BRAKE_H
#define ABSIM_BRAKE_H

typedef struct {
	double lp;          /* pedal lever ratio, -                          */
	double eta_p;       /* pedal linkage efficiency, -                   */
	double Fbd_N;       /* booster drag (pre-load) input force, N        */
	double Fbj_N;       /* booster jump-in output force, N               */
	double alpha_b;     /* boost ratio, -                                */
	double Fbr_N;       /* booster input force at run-out, N             */
	double Amc_m2;      /* master-cylinder bore area, m^2                */
	double eta_m;       /* master-cylinder efficiency, -                 */
	double Pk_Pa;       /* proportioning valve knee pressure, Pa         */
	double alpha_p;     /* proportioning ratio above the knee, -         */
	double Awf_m2;      /* front caliper piston area, m^2                */
	double BFf;         /* front brake factor, -                         */
	double rdf_m;       /* front effective disc radius, m                */
	double Pof_Pa;      /* front push-out pressure, Pa                   */
	double Awr_m2;      /* rear wheel-cylinder area, m^2                 */
	double BFr;         /* rear brake factor, -                          */
	double rdr_m;       /* rear drum radius, m                           */
	double Por_Pa;      /* rear push-out pressure, Pa                    */
	double tau_line_s;  /* [X] lag of the wheel pressure behind the line
	                       pressure without ABS (6.4), s; 0 = none      */
	int proportioning;  /* brake_proportioning: with BRAKE_PROP_EBD and an
	                       ABS fitted the rear line carries Pmc and the
	                       ABS valves govern it (abs.h); brake_chain
	                       always gives the valve law (no ABS: no change) */
	int axles;          /* brake_axles: which brakes act (a test rig)    */
} brake_params;

typedef enum { BRAKE_PROP_VALVE = 0, BRAKE_PROP_EBD = 1 } brake_proportioning;

/* brake.axles: the brakes of the other axle give no torque (the pressure
 * chain is unchanged), as on the rig of R13-H Annex 6 Appendix 2. */
typedef enum { BRAKE_AXLES_BOTH = 0, BRAKE_AXLES_FRONT = 1, BRAKE_AXLES_REAR = 2 } brake_axles;

typedef struct {
	double Fbi_N;       /* booster input force (6.2)                     */
	double Fbo_N;       /* booster output force (6.3)                    */
	double Pmc_Pa;      /* master-cylinder pressure (6.5)                */
	double Plf_Pa;      /* front line pressure (6.6)                     */
	double Plr_Pa;      /* rear line pressure (6.6)                      */
} brake_line;

/* The default parameter set of doc/model.md 6.3. */
void brake_params_default(brake_params *p);

/* Booster output at run-out, Fbu (6.4). */
double brake_booster_runout_output(const brake_params *p);

/* Static chain, pedal force Fp_N (N) to line pressures. */
void brake_chain(const brake_params *p, double Fp_N, brake_line *out);

/* Brake torque (N m, >= 0) of a front (front != 0) or rear wheel from its
 * wheel-cylinder pressure (6.7); 0 for an axle that brake.axles leaves out. */
double brake_torque(const brake_params *p, int front, double Pw_Pa);
/* The push-out pressure Po of (6.7), Pa: the torque's corner in Pw. */
double brake_pushout_Pa(const brake_params *p, int front);

/* Pedal force at which the booster input reaches the drag force Fbd: below
 * it the line pressure is zero, at it the pressure jumps (doc/model.md 14.4). */
double brake_pedal_jump_in_N(const brake_params *p);

/*
 * First-order pedal force (6.1), generalised so that a live change of the
 * driver's force starts a new rise from the current force:
 *   Fp(t) = F_target + (F_start - F_target) exp(-(t - t_change)/tau),  t >= t_change
 *   Fp(t) = F_start,                                                   t <  t_change
 * With F_start = 0, t_change = t_b this is (6.1) exactly.
 */
typedef struct {
	double t_change_s;  /* when the current rise began, s                */
	double F_start_N;   /* force at t_change, N                          */
	double F_target_N;  /* force the rise tends to, N                    */
	double tau_s;       /* time constant Tc, s (0 = a step)              */
} pedal_profile;

double pedal_force(const pedal_profile *pp, double t_s);
/* First instant in (t0_s, +inf) at which the pedal force crosses level_N,
 * or INFINITY when it never does. */
double pedal_crossing_time(const pedal_profile *pp, double t0_s, double level_N);

#endif
