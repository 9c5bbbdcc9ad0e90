/*
 * record.c - the CSV time history of doc/interface.md: header and rows.
 * RFC 4180, no spaces, SI units (steer_hw_deg, the hand-wheel angle, in
 * degrees: its name says so), NaN as an empty field.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "numfmt.h"
#include "record.h"

#define CSV_EOL "\n"             /* the line ending of doc/interface.md's CSV */

static const char header[] =
	"t_s,vx_mps,vy_mps,r_radps,rdot_radps2,ax_mps2,ay_mps2,"
	"X_m,Y_m,psi_rad,delta_rad,pedal_N,"
	"omega_fl_radps,slip_fl,alpha_fl_rad,Fx_fl_N,Fy_fl_N,Fz_fl_N,p_fl_Pa,Tb_fl_Nm,phase_fl,"
	"omega_fr_radps,slip_fr,alpha_fr_rad,Fx_fr_N,Fy_fr_N,Fz_fr_N,p_fr_Pa,Tb_fr_Nm,phase_fr,"
	"omega_rl_radps,slip_rl,alpha_rl_rad,Fx_rl_N,Fy_rl_N,Fz_rl_N,p_rl_Pa,Tb_rl_Nm,phase_rl,"
	"omega_rr_radps,slip_rr,alpha_rr_rad,Fx_rr_N,Fy_rr_N,Fz_rr_N,p_rr_Pa,Tb_rr_Nm,phase_rr,"
	"eig1_re,eig1_im,eig2_re,eig2_im,eig3_re,eig3_im,zeta_min,zeta_pair,"
	"slip_thr_front,slip_thr_rear,"
	"mu_fl,mu_fr,mu_rl,mu_rr,steer_hw_deg";

const char *record_csv_header(void)
{
	return header;
}

int record_csv_columns(void)
{
	int n = 1;

	for (const char *c = header; *c; c++)
		n += *c == ',';
	return n;
}

typedef struct {
	char *buf;
	size_t len, pos;
	int overflow;
} row;

/* numfmt_g: the bytes of "%.9g" (the C locale), "" for NaN and infinities. */
static void put_num(row *r, double v, int first)
{
	if (r->overflow)
		return;
	size_t room = r->len - r->pos;
	size_t need = NUMFMT_BUFSZ + 1;         /* ',' + number + NUL */

	if (room < need) {                      /* the exact fit, through a scratch buffer */
		char tmp[NUMFMT_BUFSZ + 1];
		size_t n = 0;
		if (!first)
			tmp[n++] = ',';
		n += (size_t)numfmt_g(tmp + n, v, NUMFMT_CSV_SIG);
		if (n >= room) {
			r->overflow = 1;
			return;
		}
		memcpy(r->buf + r->pos, tmp, n + 1);
		r->pos += n;
		return;
	}
	char *p = r->buf + r->pos;
	if (!first)
		*p++ = ',';
	p += numfmt_g(p, v, NUMFMT_CSV_SIG);
	r->pos = (size_t)(p - r->buf);
}

int record_values(const sim_sample *s, double *out)
{
	const stability_result *e = &s->stab;
	int n = 0;

	out[n++] = s->t_s;
	double body[] = { s->vx_mps, s->vy_mps, s->r_radps, s->rdot_radps2, s->ax_mps2,
	                  s->ay_mps2, s->X_m, s->Y_m, s->psi_rad, s->delta_rad, s->pedal_N };
	for (size_t i = 0; i < sizeof body / sizeof body[0]; i++)
		out[n++] = body[i];
	for (int k = 0; k < 4; k++) {
		const sim_wheel_sample *w = &s->w[k];
		double wv[] = { w->omega_radps, w->slip, w->alpha_rad, w->Fx_N, w->Fy_N,
		                w->Fz_N, w->p_Pa, w->Tb_Nm, (double)w->phase };
		for (size_t i = 0; i < sizeof wv / sizeof wv[0]; i++)
			out[n++] = wv[i];
	}
	for (int i = 0; i < 3; i++) {
		out[n++] = e->re[i];
		out[n++] = e->im[i];
	}
	out[n++] = e->zeta_min;
	out[n++] = e->zeta_pair;
	out[n++] = s->slip_thr_front;
	out[n++] = s->slip_thr_rear;
	for (int k = 0; k < 4; k++)
		out[n++] = s->w[k].mu;
	out[n++] = s->steer_hw_deg;
	return n;
}

int record_csv_row(const sim_sample *s, char *buf, size_t len)
{
	row r = { buf, len, 0, 0 };
	double v[RECORD_CSV_COLUMNS];
	int n = record_values(s, v);

	if (len == 0)
		return -1;
	buf[0] = 0;
	for (int i = 0; i < n; i++)
		put_num(&r, v[i], i == 0);
	return r.overflow ? -1 : (int)r.pos;
}

int record_csv_write_header(FILE *f)
{
	fputs(header, f);
	fputs(CSV_EOL, f);
	return 0;
}

int record_csv_write_row(FILE *f, const sim_sample *s)
{
	char line[RECORD_CSV_ROW_BUFSZ];

	if (record_csv_row(s, line, sizeof line) < 0)
		return -1;
	fputs(line, f);
	fputs(CSV_EOL, f);
	return 0;
}
