/*
 * sim.c - owns one run: the controller tick grid, the ABS controller, the
 * stability analysis, samples, construction and live changes; the wheel
 * integrator (a row of sim_wheel_types) moves the state between ticks.
 * The stepping API is in sim.h; the state and the other files in
 * sim_impl.h.
 *
 * Time is organised on the controller grid t_j = j Ts (Ts = abs.period_s):
 * at every tick the ABS runs (if fitted); the stability analysis and the
 * variable rear threshold run every stab_dt, where the recorder (the metrics'
 * grid, sim_set_recorder) gets a sample too; a sample is produced every
 * dt_out (doc/model.md 14.1 order of work).  Tick ratios are whole numbers
 * checked before any integer conversion and clamped to the run's length.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sim_impl.h"
#include "monoclock.h"

/* The wheel integrators, indexed by solver.wheel (params.h). */
const sim_wheel_type *const sim_wheel_types[] = {
	[WHEEL_IDA] = &sim_wheel_ida,
	[WHEEL_ANALYTIC] = &sim_wheel_analytic,
	[WHEEL_FIXED_STEP] = &sim_wheel_fixed_step,
};

double sim_now_s(void)
{
	return monoclock_s();
}

void sim_set_err(sim *s, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(s->err, sizeof s->err, fmt, ap);
	va_end(ap);
}

/* ---- stepping ---------------------------------------------------------- */

int sim_finite_state(const sim *s)
{
	for (int i = 0; i < s->n; i++)
		if (!isfinite(s->y[i]))
			return 0;
	return 1;
}

/* The two input records of a tick (include/absim/controller.h): what an
 * ECU measures, and what only the simulation knows. */
static void sense(const sim *s, absim_sensors *in, absim_truth *tr)
{
	/* The inputs in force from this instant on: at a tick that falls on
	 * an input corner (a pedal step at onset) the sensors read the new
	 * value whichever integrator runs; one that holds its modes switches
	 * them only when it restarts, after the tick. */
	input_modes m;
	brake_line bl;

	sim_modes_at(s, s->t, &m);
	model_params tmp;

	in->t_s = s->t;
	sim_line_at(s, &m, sim_pedal_at(s, &m, s->t), &bl);
	double d = sim_steer_at(s, &m, s->t);
	const model_params *mp = sim_model_at(s, s->y, &tmp);
	for (int k = 0; k < 4; k++) {
		in->omega_radps[k] = s->y[IX_W0 + k];
		in->P_line_Pa[k] = circuit_line(&bl, k);
		in->Pw_Pa[k] = s->y[IX_PW0 + k];
		tr->V_ref_mps[k] = vehicle_heading_speed(&s->p.vehicle, k, s->y[IX_VX],
		                                         s->y[IX_VY], s->y[IX_R], d);
		double u = s->p.vehicle.rw_m * s->y[IX_W0 + k];
		tr->slip[k] = (tr->V_ref_mps[k] - u) / fmax(tr->V_ref_mps[k], s->p.solver.V_eps_mps);
		tr->mu_road[k] = vehicle_wheel_mu(mp, k);
	}
	in->P_mc_Pa = bl.Pmc_Pa;
	in->ax_mps2 = s->y[IX_AX];
	in->ay_mps2 = HAS_AY(s) ? s->y[IX_AY] : 0.0;
	in->brake_switch = sim_pedal_at(s, &m, s->t) > 0.0;
	tr->mu_nominal = s->mp.mu_road;
	tr->t_analysis_s = s->t_stab;
	tr->zeta_pair = s->stab.zeta_pair;
	tr->spin = s->stab.spin;
	for (int i = 0; i < 3; i++) {
		tr->eig_re[i] = s->stab.re[i];
		tr->eig_im[i] = s->stab.im[i];
	}
	tr->t_brake_s = s->t_b;
}

static void analyse(sim *s)
{
	inputs io;
	vehicle_motion x;
	vehicle_eval_out o;

	model_params tmp;
	const model_params *mp;

	if (!(sim_wheel_flags(s) & SIM_WT_HELD_MODES))
		sim_modes_at(s, s->t, &s->mode);
	mp = sim_model_at(s, s->y, &tmp);
	sim_inputs_at(s, &s->mode, s->t, s->y, &io);
	motion_of(s->y, &x);
	if (s->fx_valid)
		o = s->fx_o;  /* the integrator's consistent evaluation here */
	else
		vehicle_eval_consistent(mp, &io.in, &x, s->y[IX_AX],
		                        HAS_AY(s) ? s->y[IX_AY] : 0.0, &o);
	s->eval = o;
	s->eval_cached = 1;
	stability_analyze(mp, &io.in, &x, o.Fz_N, o.slip, s->p.solver.jac,
	                  s->p.abs.sigma_spin, &s->stab);
	s->t_stab = s->t;
	s->thr_rear_used = abs_fitted(s) ? sim_ctrl_threshold(s, W_RL) : NAN;
	s->t_thr = s->t;
	const abs_ctrl_type *ct = sim_ctrl_type(s);
	if (ct->analysed && s->t >= s->t_b - T_SAME_S) {
		abs_ctrl c = sim_ctrl(s);
		absim_sensors in;
		absim_truth tr;
		sense(s, &in, &tr);
		ct->analysed(&c, &tr);
	}
}

/* Work at tick j (doc/model.md 14.1 steps 1 and 3); 0, or -1 when the
 * controller failed (its message in s->err). */
static int do_tick(sim *s)
{
	if (!(sim_wheel_flags(s) & SIM_WT_HELD_MODES))
		sim_modes_at(s, s->t, &s->mode);
	absim_sensors in;
	absim_truth tr;
	sense(s, &in, &tr);
	if (s->p.abs.wheel_teeth > 0.0)
		abs_tooth_sample(&s->p.abs, &s->abs.tooth, s->t, in.omega_radps, in.omega_radps);
	const abs_ctrl_type *ct = sim_ctrl_type(s);
	abs_ctrl c = sim_ctrl(s);
	unsigned changed = 0;
	if (ct->tick(&c, &in, ct->truth(&s->p.abs) ? &tr : NULL, &changed) != 0)
		return -1;
	sim_driver_tick(s);
	if (changed && abs_fitted(s)) {
		s->stats.valve_restarts++;
		if (sim_wheel_flags(s) & SIM_WT_HELD_MODES)
			sim_want_restart(s, RESTART_WARM);
	}
	if (!s->no_stability && s->tick % s->n_stab == 0)
		analyse(s);
	return 0;
}

static sim_status finish(sim *s, sim_status st)
{
	s->done = st;
	return st;
}

/* The next tick with work to do: every tick with the ABS fitted (or for the
 * analytic variant, whose macro steps run tick by tick); else the next
 * output or analysis tick, so that IDA is asked for half as many points. */
static long next_tick(const sim *s)
{
	long j = s->tick + 1;

	int driver = s->p.driver.mode == DRIVER_PATH && !s->steer_live;
	if (abs_fitted(s) || !(sim_wheel_flags(s) & SIM_WT_DENSE) ||
	    (driver && (double)j * s->Ts >= s->t_b - T_SAME_S))
		return j;
	/* The next multiple of n_out or (with the analysis) of n_stab, but not
	 * past the end of the run: computed, not searched tick by tick. */
	long jn = (s->tick / s->n_out + 1) * s->n_out;
	if (!s->no_stability) {
		long js = (s->tick / s->n_stab + 1) * s->n_stab;
		if (js < jn)
			jn = js;
	}
	if (jn > s->n_run)
		jn = s->n_run;
	if (driver) {
		/* the path driver starts at the first tick at or after onset */
		double jb = ceil(s->t_b / s->Ts - TICK_ROUND);
		if ((double)jn > jb)
			jn = (long)jb;
	}
	return jn > j ? jn : j;
}

/* Advance to the next tick with work (next_tick).  Returns SIM_RUNNING,
 * SIM_STOPPED, SIM_END or an error. */
static void record(sim *s)
{
	if (!s->rec_fn)
		return;
	sim_current_sample(s, &s->rec);
	s->rec_valid = 1;
	s->rec_fn(s->rec_ctx, &s->rec);
}


sim_status sim_advance_tick(sim *s)
{
	s->eval_cached = 0;
	s->rec_valid = 0;
	long jn = next_tick(s);
	double t1 = (double)jn * s->Ts;
	int stopped = 0, ended = 0;

	if (t1 >= s->p.maneuver.t_end_s - T_END_S) {
		t1 = s->p.maneuver.t_end_s;
		ended = 1;
	}
	int rc = sim_wheel(s)->advance(s, t1);
	if (rc < 0)
		return finish(s, (sim_status)rc);
	sim_line_track(s);
	stopped = rc == 1;
	if (!sim_finite_state(s)) {
		sim_set_err(s, "the state became non-finite at t = %.6f s", s->t);
		return finish(s, SIM_ERR_NONFINITE);
	}
	if (stopped) {
		if (!s->no_stability)
			analyse(s);
		record(s);
		return finish(s, SIM_STOPPED);
	}
	if (s->y[IX_VX] <= 0.0) {
		/* V >= |vx|: with V still above V_stop the car slides sideways
		 * or backwards, a sideslip of 90 deg or more: it spun (else it
		 * came to rest before the stop criterion applied, e.g. rolling
		 * resistance before brake onset) */
		double V = hypot(s->y[IX_VX], s->y[IX_VY]);
		sim_set_err(s, "vx fell to %.4g m/s at t = %.6f s before the stop criterion "
		        "(speed %.3g m/s, sideslip %.0f deg%s)", s->y[IX_VX], s->t, V,
		        atan2(s->y[IX_VY], s->y[IX_VX]) * 180.0 / M_PI,
		        V >= s->p.maneuver.V_stop_mps ? ": the car spun" : "");
		return finish(s, SIM_ERR_REVERSE);
	}
	s->tick = jn;
	if (ended) {
		if (!s->no_stability)
			analyse(s);
		record(s);
		return finish(s, SIM_END);
	}
	if (do_tick(s) != 0)
		return finish(s, SIM_ERR_CONTROLLER);
	if (s->tick % s->n_stab == 0)
		record(s);
	if (s->ring)
		sim_snapring_auto(s);
	return SIM_RUNNING;
}

void sim_current_sample(const sim *s, sim_sample *out)
{
	inputs io;
	vehicle_motion x;
	vehicle_eval_out o;
	input_modes m;
	const double *y = s->y;
	model_params tmp;
	const model_params *mp = sim_model_at(s, y, &tmp);
	abs_ctrl c = sim_ctrl_view(s);
	const absim_controller *desc = abs_ctrl_desc(&c);

	if (sim_wheel_flags(s) & SIM_WT_HELD_MODES)
		m = s->mode;
	else
		sim_modes_at(s, s->t, &m);
	memset(out, 0, sizeof *out);
	sim_inputs_at(s, &m, s->t, y, &io);
	motion_of(y, &x);
	if (s->eval_cached)
		o = s->eval;
	else
		vehicle_eval_consistent(mp, &io.in, &x, y[IX_AX],
		                        HAS_AY(s) ? y[IX_AY] : 0.0, &o);
	out->t_s = s->t;
	out->vx_mps = y[IX_VX];
	out->vy_mps = y[IX_VY];
	out->r_radps = y[IX_R];
	out->rdot_radps2 = o.dr;
	out->ax_mps2 = o.ax_mps2;
	out->ay_mps2 = o.ay_mps2;
	out->X_m = y[IX_X];
	out->Y_m = y[IX_Y];
	out->psi_rad = y[IX_PSI];
	out->delta_rad = io.in.delta_rad;
	out->steer_hw_deg = io.in.delta_rad * (180.0 / M_PI) * s->p.driver.steering_ratio;
	out->pedal_N = io.Fp_N;
	out->V_mps = hypot(y[IX_VX], y[IX_VY]);
	out->FX_N = o.FX_N;
	out->FY_N = o.FY_N;
	out->MZ_Nm = o.MZ_Nm;
	abs_estimates est;
	sim_ctrl_estimates(s, &est);
	for (int k = 0; k < 4; k++) {
		sim_wheel_sample *w = &out->w[k];
		w->omega_radps = y[IX_W0 + k];
		w->slip = o.slip[k];
		w->alpha_rad = o.alpha_rad[k];
		w->Fx_N = o.Fx_N[k];
		w->Fy_N = o.Fy_N[k];
		w->Fz_N = o.Fz_N[k];
		w->FB_N = o.FB_N[k];
		w->FL_N = o.FL_N[k];
		w->V_mps = o.V_mps[k];
		w->p_Pa = io.Pw[k];
		w->p_line_Pa = circuit_line(&io.line, k);
		w->Tb_Nm = sim_wheel_flags(s) & SIM_WT_SMOOTH_BRAKE
		           ? o.Tb_eff_Nm[k] : io.in.Tb_Nm[k];
		w->Td_Nm = io.in.Td_Nm[k];
		w->phase = abs_fitted(s) ? (int)s->abs.phase[k] : 0;
		w->role = abs_ctrl_role(desc, w->phase);
		w->valve = (int)s->abs.valve[k];
		w->abs_cycles = s->abs.cycles[k];
		w->lam_ctrl = s->abs.lam[k];
		w->p_mem_Pa = est.P_mem_Pa[k];
		w->p_est_Pa = est.P_est_Pa[k];
		w->t_lock_s = s->t_lock[k];
		w->lock_passive = s->lock_passive[k];
		w->mu = vehicle_wheel_mu(mp, k);
		w->t_road_s = s->t_road[k];
		w->line_m = s->road.line ? road_line_dist(&s->road, &s->p.vehicle, k, y[IX_Y],
		                                          y[IX_PSI]) : NAN;
		w->t_line_s = s->t_line[k];
	}
	out->line_margin_m[0] = s->line_margin[0];
	out->line_margin_m[1] = s->line_margin[1];
	out->stab = s->stab;
	out->t_stab_s = s->t_stab;
	out->abs_mode = (int)s->p.abs.mode;
	out->slip_thr_front = abs_fitted(s) ? sim_ctrl_threshold(s, W_FL) : NAN;
	/* In force at this instant: at an analysis instant the one the ABS used
	 * there, not the update that acts from the next tick on (doc/model.md 14.1). */
	out->slip_thr_rear = !abs_fitted(s) ? NAN
	                     : s->t_thr == s->t ? s->thr_rear_used
	                     : sim_ctrl_threshold(s, W_RL);
	out->mu_road = s->mp.mu_road;
	out->road_s_m = s->ix_s >= 0 && s->road_live ? y[s->ix_s] - s->s_origin : NAN;
	out->abs_decel_est_mps2 = est.a_est_mps2;
	out->abs_decel_thr_mps2 = est.a_dec_mps2;
	out->kinetic_energy_J = vehicle_kinetic_energy(&s->p.vehicle, &x);
	out->braking = m.braking;
}

sim_status sim_step(sim *s, sim_sample *out)
{
	if (s->done) {
		sim_current_sample(s, out);
		return (sim_status)s->done;
	}
	double w0 = sim_now_s();
	sim_status st;
	do {
		st = sim_advance_tick(s);
	} while (st == SIM_RUNNING && s->tick % s->n_out != 0);
	if (s->rec_valid)
		*out = s->rec;  /* the same instant, already built for the recorder */
	else
		sim_current_sample(s, out);
	s->stats.wall_s += sim_now_s() - w0;
	return st;
}

sim_status sim_advance(sim *s, double t_target_s, sim_sink_fn sink, void *ctx)
{
	sim_sample smp;
	sim_status st = s->done ? (sim_status)s->done : SIM_RUNNING;

	while (!s->done && s->t < t_target_s - T_SAME_S) {
		st = sim_step(s, &smp);
		if (st < 0)
			return st;
		if (sink)
			sink(ctx, &smp);
	}
	return st;
}

/* Restart the integration at s->t (after an input corner, a valve change,
 * a lock, a road boundary, a live change): modes from time, the road's
 * onset, the consistent state, then the integrator's own restart. */
int sim_restart(sim *s, int calc_ic)
{
	int warm = s->need_restart == RESTART_WARM;

	sim_set_ids(s);
	sim_modes_at(s, s->t, &s->mode);
	sim_road_onset(s, &s->mode);
	sim_make_consistent(s);
	s->need_restart = 0;
	if (!sim_wheel(s)->restart)
		return 0;
	return sim_wheel(s)->restart(s, calc_ic, warm);
}

/* ---- construction ------------------------------------------------------ */

/* The largest tick count a run may have: t_end_s / period_s within the
 * preset ranges (3600 s / 1e-4 s), with room; keeps every tick product below
 * LONG_MAX on any platform with a 32-bit long. */
#define SIM_MAX_TICKS 100000000L

/* dt = ratio * Ts for a whole ratio >= 1, to 1e-6 relative.  The ratio is
 * checked before any conversion to an integer (an out-of-range double to
 * long conversion is undefined behaviour). */
int sim_check_grid(double dt, double Ts, long *ratio)
{
	double q = dt / Ts;

	if (!isfinite(q) || !(q >= 0.5))
		return 0;
	if (q > (double)SIM_MAX_TICKS) {
		/* longer than any run: the multiple test is moot */
		*ratio = SIM_MAX_TICKS;
		return 1;
	}
	double n = floor(q + 0.5);
	if (!(fabs(q - n) < 1e-6 * q))
		return 0;
	/* Intervals longer than the run are equivalent to one of the run's
	 * length (no tick past the end is reached): clamp, never wrap. */
	*ratio = (long)n;
	return 1;
}

/* The tick grid of the run: Ts, the run's ticks and the output and
 * analysis ratios.  0, or -1 with the message in err. */
static int set_grid(sim *s, const absim_params *p, char *err, size_t errlen)
{
	s->Ts = p->abs.period_s;
	double run_ticks = p->maneuver.t_end_s / s->Ts;
	if (!(s->Ts > 0) || !(run_ticks >= 0) || run_ticks > (double)SIM_MAX_TICKS) {
		snprintf(err, errlen, "maneuver.t_end_s / abs.period_s = %g ticks; at most %ld "
		         "are allowed", run_ticks, SIM_MAX_TICKS);
		return -1;
	}
	s->n_run = (long)ceil(run_ticks - TICK_ROUND);
	if (s->n_run < 1)
		s->n_run = 1;
	if (!sim_check_grid(p->solver.dt_out_s, s->Ts, &s->n_out) ||
	    !sim_check_grid(p->solver.stab_dt_s, s->Ts, &s->n_stab)) {
		snprintf(err, errlen, "solver.dt_out_s and solver.stab_dt_s must be positive "
		         "multiples of abs.period_s (%g s)", s->Ts);
		return -1;
	}
	if (s->n_out > s->n_run)
		s->n_out = s->n_run;
	if (s->n_stab > s->n_run)
		s->n_stab = s->n_run;
	return 0;
}

/* The model parameters, the road, the inputs and the controller of a run. */
static void init_model(sim *s, const absim_params *p, double delta_rad)
{
	s->mp.veh = p->vehicle;
	s->mp.tire_model = tire_model_at(p->tire_model);
	s->mp.tire = p->tire;
	s->mp.mu_road = p->mu;
	s->mp.V_eps_mps = p->solver.V_eps_mps;
	s->p.abs.V_eps_mps = p->solver.V_eps_mps;   /* one V_eps for model and ABS */
	s->mp.omega_eps_radps = sim_wheel_flags(s) & SIM_WT_SMOOTH_BRAKE
	                        ? p->solver.omega_eps_radps : 0.0;
	s->n = p->vehicle.lat_load_transfer ? IX_AY + 1 : IX_AX + 1;
	road_init(&s->road, p);
	s->mp.mu_per_wheel = road_has_boundaries(&s->road) || s->road.line ||
	                     s->road.side[ROAD_LEFT].base != p->mu ||
	                     s->road.side[ROAD_RIGHT].base != p->mu;
	s->ix_s = road_has_boundaries(&s->road) ? s->n++ : -1;
	s->nroots = s->road.line ? NROOTS : s->ix_s >= 0 ? ROOT_LINE0 : NROOTS_BASE;
	s->road_live = p->road.from == ROAD_FROM_START;
	s->s_origin = 0.0;
	s->V0 = p->maneuver.speed_kph / 3.6;
	s->delta_max_rad = delta_rad;
	s->t_b = p->maneuver.brake_start_s;
	s->pedal.t_change_s = s->t_b;
	s->pedal.F_start_N = 0.0;
	s->pedal.F_target_N = p->maneuver.pedal_kgf * ABSIM_G;
	s->pedal.tau_s = p->maneuver.pedal_tau_s;
	for (int k = 0; k < 4; k++) {
		s->t_lock[k] = NAN;
		s->t_road[k] = NAN;
		s->slip[k] = 0.0;
	}
	s->t_thr = NAN;
	s->y[IX_VX] = s->V0;
	for (int k = 0; k < 4; k++)
		s->y[IX_W0 + k] = s->V0 / p->vehicle.rw_m;
	abs_params_of_run(&s->p.abs, p);
	abs_tooth_init(&s->p.abs, &s->abs.tooth, 0.0, s->y + IX_W0);
	sim_road_locate(s);  /* s = 0: the wheels at their offsets (from the start) */
	sim_line_start(s);
}

/* The controller's start (its calibration is in s->p.abs by now); with
 * abs.plugin given, the plugin's instance, whatever the mode (the
 * dashboard's `a` may switch to it).  0, or -1 with the message in err. */
static int init_controller(sim *s, char *err, size_t errlen)
{
	if (s->p.abs.mode == ABS_PLUGIN && !s->p.abs.plugin[0]) {
		snprintf(err, errlen, "abs.mode = plugin needs abs.plugin = PATH");
		return -1;
	}
	if (s->p.abs.plugin[0]) {
		s->plug = plugin_new(&s->p.abs, err, errlen);
		if (!s->plug)
			return -1;
	}
	abs_ctrl c = sim_ctrl(s);
	sim_ctrl_type(s)->init(&c, s->y + IX_W0, s->V0);
	return 0;
}

sim *sim_create(const absim_params *p, double delta_rad, int no_stability,
                char *err, size_t errlen)
{
	sim *s = calloc(1, sizeof *s);

	if (!s) {
		snprintf(err, errlen, "out of memory");
		return NULL;
	}
	s->p = *p;
	s->no_stability = no_stability;
	if (!tire_model_at(p->tire_model)) {
		snprintf(err, errlen, "tire.model: %d is not a row of the tire-model table",
		         p->tire_model);
		free(s);
		return NULL;
	}
	if (set_grid(s, p, err, errlen) != 0) {
		free(s);
		return NULL;
	}
	init_model(s, p, delta_rad);
	if (init_controller(s, err, errlen) != 0) {
		free(s);
		return NULL;
	}
	/* Absolute tolerances: atol on SI states; pressures in MPa. */
	for (int i = 0; i < s->n; i++)
		s->atol[i] = p->solver.atol;
	for (int k = 0; k < 4; k++)
		s->atol[IX_PW0 + k] = p->solver.atol * 1e6;
	s->t = 0.0;
	sim_set_ids(s);
	sim_modes_at(s, 0.0, &s->mode);
	sim_make_consistent(s);
	s->n_sub = 1;
	if (sim_wheel(s)->create(s, err, errlen) != 0) {
		sim_free(s);
		return NULL;
	}
	/* Tick 0 (doc/model.md 14.1: ABS tick and analysis on the state at t = 0). */
	s->tick = 0;
	if (do_tick(s) != 0 || (s->need_restart && sim_restart(s, 0) != 0)) {
		snprintf(err, errlen, "%s", s->err);
		sim_free(s);
		return NULL;
	}
	return s;
}

void sim_free(sim *s)
{
	if (!s)
		return;
	if (sim_wheel(s)->free)
		sim_wheel(s)->free(s);
	plugin_free(s->plug);
	free(s);
}

void sim_set_recorder(sim *s, sim_sink_fn fn, void *ctx)
{
	s->rec_fn = fn;
	s->rec_ctx = ctx;
	s->rec_valid = 0;
}

int sim_done(const sim *s)
{
	return s->done != 0;
}

double sim_time(const sim *s)
{
	return s->t;
}

const absim_params *sim_params(const sim *s)
{
	return &s->p;
}

double sim_steer_trimmed_deg(const sim *s)
{
	return s->steer_trim_deg;
}

void sim_get_stats(const sim *s, sim_stats *out)
{
	*out = s->stats;
	sim_wheel(s)->stats(s, out);
}

const char *sim_wheel_name(int wheel)
{
	if (wheel < 0 || wheel >= (int)(sizeof sim_wheel_types / sizeof sim_wheel_types[0]))
		return NULL;
	return sim_wheel_types[wheel]->name;
}

const char *sim_wheel_label(int wheel)
{
	return sim_wheel_types[wheel]->label;
}

const char *sim_error(const sim *s)
{
	return s->err;
}

const char *sim_strerror(sim_status st)
{
	switch (st) {
	case SIM_RUNNING: return "running";
	case SIM_STOPPED: return "stopped";
	case SIM_END: return "reached t_end";
	case SIM_ERR_SOLVER: return "solver failure";
	case SIM_ERR_NONFINITE: return "non-finite state";
	case SIM_ERR_REVERSE: return "vehicle reversed before stopping";
	case SIM_ERR_CONTROLLER: return "the ABS controller failed";
	}
	return "unknown status";
}

/* ---- live changes ------------------------------------------------------ */

void sim_set_pedal_kgf(sim *s, double kgf)
{
	s->eval_cached = 0;
	if (s->done)
		return;
	double F = fmax(kgf, 0.0) * ABSIM_G;
	s->p.maneuver.pedal_kgf = fmax(kgf, 0.0);
	if (s->t < s->t_b - T_SAME_S) {
		s->pedal.F_target_N = F;  /* takes effect at brake onset */
		return;
	}
	s->pedal.F_start_N = sim_pedal_at(s, &s->mode, s->t);
	s->pedal.t_change_s = s->t;
	s->pedal.F_target_N = F;
	sim_want_restart(s, RESTART_COLD);
}

void sim_set_steer_deg(sim *s, double deg)
{
	s->eval_cached = 0;
	if (s->done)
		return;
	s->steer_live = 1;
	s->steer_live_rad = deg * M_PI / 180.0;
	s->p.maneuver.steer_deg = deg;
	sim_want_restart(s, RESTART_COLD);
}

void sim_set_mu(sim *s, double mu)
{
	s->eval_cached = 0;
	if (s->done || !(mu > 0.0))
		return;
	s->mp.mu_road = mu;
	s->p.mu = mu;
	/* a uniform road from now on (the arc length state, if any, stays) */
	s->p.road.mu_left = s->p.road.mu_right = NAN;
	s->p.road.both.n = s->p.road.left.n = s->p.road.right.n = 0;
	road_init(&s->road, &s->p);
	s->mp.mu_per_wheel = 0;
	for (int k = 0; k < 4; k++)
		s->zone[k] = 0;
	sim_road_hold(s);
	sim_want_restart(s, RESTART_COLD);
}

int sim_set_abs_mode(sim *s, abs_mode m)
{
	s->eval_cached = 0;
	const abs_ctrl_type *to = abs_ctrl_of(m);
	if (s->done || m == s->p.abs.mode || !to || (to->needs_plugin && !s->plug))
		return 0;
	abs_mode from = s->p.abs.mode;
	abs_switch w;
	input_modes md = s->mode;
	brake_line bl;
	sim_line_at(s, &md, sim_pedal_at(s, &md, s->t), &bl);
	for (int k = 0; k < 4; k++) {
		w.omega_radps[k] = s->y[IX_W0 + k];
		w.P_line_Pa[k] = circuit_line(&bl, k);
		w.Pw_Pa[k] = s->y[IX_PW0 + k];
	}
	w.V0_mps = hypot(s->y[IX_VX], s->y[IX_VY]);
	s->p.abs.mode = m;
	abs_ctrl c = sim_ctrl(s);
	/* the row carries over what the controllers share, or starts over */
	int rc = to->switch_in(&c, from, &w);
	sim_want_restart(s, RESTART_COLD);
	if (rc != 0) {
		s->p.abs.mode = from;
		return -1;
	}
	return 0;
}

const absim_controller *sim_controller(const sim *s)
{
	abs_ctrl c = sim_ctrl_view(s);
	return abs_ctrl_desc(&c);
}

const char *sim_abs_label(const sim *s)
{
	if (s->p.abs.mode == ABS_PLUGIN)
		return sim_controller(s)->name;
	return abs_mode_name(s->p.abs.mode);
}

const char *sim_phase_name(const sim *s, int ph)
{
	const absim_controller *d = sim_controller(s);

	if (ph == 0)
		return "none";
	return ph > 0 && ph < d->nphases ? d->phase_names[ph] : "?";
}

int sim_ctrl_signals(const sim *s, int k, double v[ABSIM_CTRL_MAX_SIGNALS])
{
	const absim_controller *d = sim_controller(s);

	for (int i = 0; i < d->nsignals; i++)
		v[i] = strcmp(d->signal_names[i], "threshold") == 0 ? sim_ctrl_threshold(s, k)
		     : s->p.abs.mode == ABS_PLUGIN ? s->abs.sig[k][i] : NAN;
	return d->nsignals;
}

/* ---- branches (sim.h) ------------------------------------------------- */

sim *sim_branch(const sim_snapshot *snap, char *err, size_t errlen)
{
	/* A run of the snapshot's own parameters (no trim: its steer angle
	 * is the snapshot's), its state then replaced by the snapshot's. */
	sim *s = sim_create(&snap->s.p, snap->s.delta_max_rad, snap->s.no_stability,
	                    err, errlen);

	if (!s)
		return NULL;
	if (sim_snapshot_restore(s, snap, err, errlen) != 0) {
		sim_free(s);
		return NULL;
	}
	return s;
}
