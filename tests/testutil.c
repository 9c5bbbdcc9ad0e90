#include <math.h>
#include <stdio.h>
#include "testutil.h"

void absim_assert_close(double got, double want, double tol, const char *expr,
                        const char *file, int line)
{
	if (!(fabs(got - want) <= tol)) {
		print_error("%s = %.9g, expected %.9g +/- %.3g\n", expr, got, want, tol);
		_fail(file, line);
	}
}
