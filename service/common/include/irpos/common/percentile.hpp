// The one percentile every irpos figure uses (the service's status, irpos-eval, the latency
// bench, the CAN bridge's latency report), so a p99 from one tool is the same statistic as a
// p99 from another.
//
// Definition: linear interpolation between the closest ranks (Hyndman & Fan type 7, the default
// of R, NumPy and Excel's PERCENTILE.INC). For n sorted values x[0..n-1] and p in percent, the
// rank is h = (n - 1) * p / 100 and the result x[floor h] + (h - floor h) * (x[floor h + 1] -
// x[floor h]). So p = 0 is the minimum, p = 100 the maximum, p = 50 the usual median (the mean
// of the two middle values for even n), and the result moves continuously with p instead of
// jumping from sample to sample.
#pragma once

#include <span>
#include <vector>

namespace irpos::common {

// `p` in percent, clamped to 0..100; 0 for no values.
double percentile(std::vector<double> values, double p);

// The same for values already sorted ascending (several percentiles of one set, no copies).
double percentileOfSorted(std::span<const double> sorted, double p);

}  // namespace irpos::common
