/* The closed form both consumers use: the field and the forbidden rule over the grid
 * a in [-90, 90] x 7, b in [-60, 60] x 5, c in [0, 45] x 4 (degrees). */
#ifndef CSPZ_CONSUMER_FIELD_H_
#define CSPZ_CONSUMER_FIELD_H_

#include <math.h>

static const double kMin[3] = {-90.0, -60.0, 0.0};
static const double kMax[3] = {90.0, 60.0, 45.0};
static const int kSamples[3] = {7, 5, 4};
static const double kMaxError = 1e-3;

static inline double consumer_angle(int axis, int i) {
  return kMin[axis] + (kMax[axis] - kMin[axis]) * i / (kSamples[axis] - 1);
}
static inline double consumer_field(const double* deg) {
  return sin(deg[0] * 0.0174532925) + 0.5 * cos(deg[1] * 0.0174532925) + deg[2] / 90.0;
}
static inline int consumer_forbidden(const double* deg) { return deg[0] + deg[1] > 60.0; }

#endif
