// C++ tests of the DOP853 event location (dop853_events.hpp) on dense outputs whose crossings are
// known in closed form: a straight line, a grazing parabola that crosses twice inside the step,
// watched directions, the screening that spares the dense output, and the earliest of two roots.
#include <cmath>

#include "check.hpp"
#include "gearcore/integrate/dop853_events.hpp"

using namespace gearcore::dop853_events;

namespace {

// Coefficients r0..r7 of the nested form for w(th) = r0 + r1 th + r2 th (1 - th), the other terms 0.
struct Quadratic {
  double rc[8] = {};
  Quadratic(double r0, double r1, double r2) {
    rc[0] = r0;
    rc[1] = r1;
    rc[2] = r2;
  }
  double w(double th) const { return rc[0] + rc[1] * th + rc[2] * th * (1.0 - th); }
  double dw(double th) const { return rc[1] + rc[2] * (1.0 - 2.0 * th); }
  // The step [told, told + h] as the stepper hands it over (slopes per unit tau).
  StepEnds ends(double told, double h) const { return {told, h, w(0.0), w(1.0), dw(0.0) / h, dw(1.0) / h}; }
};

}  // namespace

TEST("dense value is the nested polynomial and its derivative") {
  const Quadratic q(0.3, -0.7, 1.9);
  for (double th : {0.0, 0.25, 0.6, 1.0}) {
    double v, dv;
    dense_value(q.rc, th, v, dv);
    CHECK_CLOSE(v, q.w(th), 1e-15, 1e-15);
    CHECK_CLOSE(dv, q.dw(th), 1e-14, 1e-15);
  }
}

TEST("a straight crossing is located to rounding past the root") {
  const Quadratic q(0.5, 1.0, 0.0);  // w = 0.5 + th crosses 1 at th = 0.5, increasing
  const StepEnds s = q.ends(10.0, 0.01);
  CHECK(may_cross(s, 1.0, 0) && may_cross(s, 1.0, +1));
  CHECK(!may_cross(s, 1.0, -1));
  int dir = 0;
  const double th = locate(s, q.rc, 1.0, 0, dir);
  CHECK(dir == 1);
  // The time axis resolves 2 eps max(1, told / h) in theta at told = 10, h = 0.01.
  CHECK(std::fabs(th - 0.5) <= 4.0 * 2.2e-16 * 1000.0);
  CHECK(q.w(th) >= 1.0);  // on the far side: a restart there starts on the new branch
  CHECK(locate(s, q.rc, 1.0, -1, dir) < 0.0);
}

TEST("a grazing step with two crossings is screened in and both are found") {
  // w = 1.05 - 0.4 th (1 - th): both ends above 1, a minimum of 0.95 at th = 1/2, so w = 1 at
  // th = (1 -+ sqrt(1/2)) / 2, first decreasing, then increasing. The end values alone show none.
  const Quadratic q(1.05, 0.0, -0.4);
  const StepEnds s = q.ends(0.0, 1.0);
  CHECK(may_cross(s, 1.0, 0));
  const double first = 0.5 * (1.0 - std::sqrt(0.5)), second = 0.5 * (1.0 + std::sqrt(0.5));
  int dir = 0;
  CHECK_CLOSE(locate(s, q.rc, 1.0, 0, dir), first, 0.0, 1e-14);
  CHECK(dir == -1);
  CHECK_CLOSE(locate(s, q.rc, 1.0, +1, dir), second, 0.0, 1e-14);
  CHECK(dir == 1);
  // A boundary farther than the excursion is screened out without the dense output.
  CHECK(!may_cross(s, 0.5, 0));
}

TEST("first crossing takes the earliest root and builds the dense output only when needed") {
  const Quadratic q(-1.5, 3.0, 0.0);  // w = -1.5 + 3 th: crosses -1 at th = 1/6 and 1 at th = 5/6
  const StepEnds s = q.ends(0.0, 1.0);
  const double offsets[2] = {1.0, -1.0};
  int calls = 0;
  const auto dense = [&] {
    ++calls;
    return static_cast<const double*>(q.rc);
  };
  const int both[2] = {0, 0};
  Crossing c = first_crossing(s, offsets, both, 2, dense);
  CHECK(c.index == 1 && c.dir == 1);
  CHECK_CLOSE(c.theta, 1.0 / 6.0, 0.0, 1e-14);
  const int down_only[2] = {-1, -1};
  calls = 0;
  c = first_crossing(s, offsets, down_only, 2, dense);
  CHECK(c.index == -1 && calls == 0);
  const Quadratic calm(0.2, 0.1, 0.0);  // well inside the clearance: nothing to look at
  calls = 0;
  c = first_crossing(calm.ends(0.0, 1.0), offsets, both, 2, dense);
  CHECK(c.index == -1 && calls == 0);
}

GEARCORE_TEST_MAIN()
