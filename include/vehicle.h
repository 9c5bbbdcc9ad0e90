/*
 * vehicle.h - the 7-DOF body and wheel model (doc/model.md sections 1-4, 10).
 *
 * Body axes at the CG: x forward, y right, z down; yaw rate r > 0 turns
 * right.  Wheels in the order FL, FR, RL, RR (doc/model.md 0.4).  All SI.
 * Pure functions over plain structs: no globals, no I/O.
 */
#ifndef ABSIM_VEHICLE_H
#define ABSIM_VEHICLE_H

#include "absim.h"
#include "tire.h"

enum { W_FL = 0, W_FR = 1, W_RL = 2, W_RR = 3, NWHEELS = ABSIM_NWHEELS };

#define ABSIM_G ABSIM_G_MPS2     /* m/s^2, also 1 kgf = 9.80665 N */

typedef struct {
	double mass_kg;          /* m, whole car                              */
	double Iz_kgm2;          /* yaw inertia about the CG                  */
	double a_m;              /* CG to front axle                          */
	double b_m;              /* CG to rear axle                           */
	double track_front_m;    /* Tf                                        */
	double track_rear_m;     /* Tr                                        */
	double cg_height_m;      /* h                                         */
	double Iw_kgm2;          /* spin inertia of one wheel                 */
	double rw_m;             /* rolling radius                            */
	double Fz_min_N;         /* floor of each normal load (4.1)           */
	int lat_load_transfer;   /* [X] (4.3), 0 = off                        */
	double roll_share_front; /* chi_f of (4.3)                            */
	double c_rr;             /* [X] rolling resistance coefficient        */
	double CdA_m2;           /* [X] drag area                             */
	double rho_air_kgm3;     /* [X] air density                           */
	/* Procedure data (absim test), never read by the model: */
	double mass_unladen_kg;  /* unladen mass; NaN = not given            */
	double cg_height_unladen_m; /* its CG height; NaN = cg_height_m      */
	double v_max_kph;        /* maximum design speed                      */
} vehicle_params;

/* Everything the model function needs (parameters, not state). */
typedef struct {
	vehicle_params veh;
	const tire_model *tire_model; /* the row whose forces the model calls */
	tire_params tire;
	double mu_road;          /* road friction level                       */
	/* A non-uniform road (road.h): when mu_per_wheel, the tire of wheel k
	 * sees mu_wheel[k] instead of mu_road (held by the caller's mode
	 * flags, like the other inputs of one evaluation). */
	int mu_per_wheel;
	double mu_wheel[NWHEELS];
	double V_eps_mps;        /* low-speed regularisation speed (3.3, 3.5) */
	double omega_eps_radps;  /* lock regularisation (2.1); 0 = none       */
} model_params;

/* Inputs held during one evaluation. */
typedef struct {
	double delta_rad;        /* front road-wheel steer angle              */
	double Tb_Nm[NWHEELS];   /* brake torque, >= 0                        */
	double Td_Nm[NWHEELS];   /* drive torque, >= 0                        */
} vehicle_input;

/* Velocity state of the car: body (vx, vy, r) and wheel spins. */
typedef struct {
	double vx_mps, vy_mps, r_radps;
	double omega_radps[NWHEELS];
} vehicle_motion;

/* Everything one evaluation computes, for derivatives and output. */
typedef struct {
	double u_mps[NWHEELS], v_mps[NWHEELS];  /* contact-point velocity (3.1) */
	double V_mps[NWHEELS];                  /* along the wheel heading (3.2) */
	double alpha_rad[NWHEELS];              /* tire slip angle (3.4)        */
	double slip[NWHEELS];                   /* slip ratio (3.5)             */
	double Fz_N[NWHEELS];                   /* normal loads (4.1)           */
	double FB_N[NWHEELS], FL_N[NWHEELS];    /* tire-model outputs           */
	double Fx_N[NWHEELS], Fy_N[NWHEELS];    /* body axes (1.4), (1.5)       */
	double Tb_eff_Nm[NWHEELS];              /* brake torque after (2.1) reg. */
	double FX_N, FY_N, MZ_Nm;               /* sums (1.6), (1.7)            */
	double dvx, dvy, dr;                    /* body derivatives (1.1)-(1.3) */
	double domega[NWHEELS];                 /* wheel derivatives (2.1)      */
	double ax_mps2, ay_mps2;                /* FX/m, FY/m (1.8)             */
	double cos_delta, sin_delta;            /* of the front steer angle     */
} vehicle_eval_out;

/* The friction under wheel k: mu_wheel[k] or mu_road. */
double vehicle_wheel_mu(const model_params *p, int k);

/* Geometry: contact point of wheel k in body axes (doc/model.md 0.4). */
void vehicle_wheel_position(const vehicle_params *p, int k, double *x_m, double *y_m);

/* Normal loads (4.1) (and (4.3) when lat_load_transfer), floored at Fz_min. */
void vehicle_loads(const vehicle_params *p, double ax_mps2, double ay_mps2,
                   double Fz_N[NWHEELS]);

/* One evaluation with the loads taken at the given CG accelerations (the
 * algebraic variables of the DAE).  ay_mps2 is used only with lateral load
 * transfer.  If omega_eps > 0 the brake torque is regularised (2.1). */
void vehicle_eval(const model_params *p, const vehicle_input *in,
                  const vehicle_motion *x, double ax_mps2, double ay_mps2,
                  vehicle_eval_out *out);

/* vehicle_eval at other (ax, ay) for the same inputs and motion as out's
 * last evaluation: only the loads and what follows from them are computed
 * again (the kinematics (3.1)-(3.5) in out are kept), with the same
 * result as vehicle_eval to the bit.  For the load-transfer fixed point. */
void vehicle_eval_reload(const model_params *p, const vehicle_input *in,
                         const vehicle_motion *x, double ax_mps2, double ay_mps2,
                         vehicle_eval_out *out);

/* The same with the load-transfer loop (4.2) solved by fixed-point
 * iteration from ax0 (|change| < 1e-10 m/s^2 or 30 iterations).  Returns the
 * number of iterations used. */
int vehicle_eval_consistent(const model_params *p, const vehicle_input *in,
                            const vehicle_motion *x, double ax0_mps2,
                            double ay0_mps2, vehicle_eval_out *out);

/* Body rates f(vx, vy, r) = (dvx, dvy, dr) with the slip ratios (when
 * slip != NULL) or else the wheel speeds omega, and the loads Fz, frozen:
 * the function linearised by the stability analysis (doc/model.md 9.1). */
void vehicle_body_rates_frozen(const model_params *p, const vehicle_input *in,
                               const double xb[3], const double *slip,
                               const double *omega, const double Fz_N[NWHEELS],
                               double f[3]);

/* Jacobian of vehicle_body_rates_frozen with the slips and loads frozen,
 * row-major J[3 i + j] = d f_i / d x_j, x = (vx, vy, r): the kinematic chain
 * x -> alpha_k (3.1)-(3.4) analytically, the tire's dF/dalpha by a central
 * difference in alpha alone (step 1e-6 rad), so that each tire is evaluated
 * twice instead of six times.  doc/model.md 9.1 accepts it when it agrees with
 * (9.1) to 1e-4 of max|J| (tested). */
void vehicle_body_jacobian_slip_frozen(const model_params *p, const vehicle_input *in,
                                       const double xb[3], const double slip[NWHEELS],
                                       const double Fz_N[NWHEELS], double J[9]);

/* vehicle_eval_consistent with the slip ratios given instead of computed
 * from the wheel speeds: the analytic wheel variant (doc/model.md 14.2) holds
 * the slips over a macro step.  x->omega_radps then only enters the lock
 * regularisation (unused there: omega_eps = 0). */
int vehicle_eval_slip_consistent(const model_params *p, const vehicle_input *in,
                                 const vehicle_motion *x, const double slip[NWHEELS],
                                 double ax0_mps2, double ay0_mps2,
                                 vehicle_eval_out *out);

/* Tire forces of wheel k alone at the kinematics and loads of an earlier
 * evaluation (base), with its wheel speed replaced by omega_radps: body-axis
 * Fx, Fy and the tire-model F_B.  Used for the solver Jacobian: a wheel
 * speed enters the model only through its own slip. */
void vehicle_wheel_forces_at(const model_params *p, double delta_rad,
                             const vehicle_eval_out *base, int k, double omega_radps,
                             double *Fx_N, double *Fy_N, double *FB_N);

/* Speed of wheel k's contact point along its heading (3.2). */
double vehicle_heading_speed(const vehicle_params *p, int k, double vx,
                             double vy, double r, double delta_rad);

/* Linearised closed-form slip update over dt_s (doc/model.md 2.2, (2.4)-(2.6)):
 * from slip s0 with load Fz_N, slip angle alpha_rad, brake and drive torque,
 * heading speed V_mps and its rate dVdt (pass 0 to hold V constant).
 * Returns the new slip, clamped to [-1, 1]. */
double vehicle_slip_update(const model_params *p, double s0, double Fz_N,
                           double alpha_rad, double Tb_Nm, double Td_Nm,
                           double V_mps, double dVdt, double dt_s);

/* Kinetic energy: translation, yaw and wheel spin (J). */
double vehicle_kinetic_energy(const vehicle_params *p, const vehicle_motion *x);

/* Ground-frame position rates (10.1)-(10.3). */
void vehicle_position_rates(double vx, double vy, double r, double psi,
                            double *dX, double *dY, double *dpsi);

#endif
