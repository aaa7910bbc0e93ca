// Section III-A of the paper: the scalar Halley method. Law K (eq. 10) with lambda = lambda1 = 1 on a
// one-feature problem whose "interaction matrix" is f'(x) and whose Hessian is f''(x) must be Halley's
// rational formula x+ = x - 2 f f' / (2 f'^2 - f f''), which converges cubically. The paper prints eq. (7)
// with 4 f'^2 in the denominator; that printed formula is only linearly convergent (test below).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include <halleyvs/control_law.h>

namespace {

struct Scalar {
  std::function<double(double)> f, df, d2f;
  double root;
};

// A one-feature ServoState along the first twist component: s = f(x), s* = 0, L = [f'(x) 0 ...],
// H = diag(f''(x), 0, ...). L* and H* are those at the root (K does not use them).
hvs::ServoState scalarState(const Scalar &p, double x)
{
  hvs::ServoState st;
  st.s.resize(1);
  st.s[0] = p.f(x);
  st.s_star.resize(1);
  st.s_star[0] = 0.0;
  st.L.resize(1, 6);
  st.L[0][0] = p.df(x);
  st.L_star.resize(1, 6);
  st.L_star[0][0] = p.df(p.root);
  vpMatrix H(6, 6), Hs(6, 6);
  H[0][0] = p.d2f(x);
  Hs[0][0] = p.d2f(p.root);
  st.H = {H};
  st.H_star = {Hs};
  return st;
}

const std::vector<Scalar> &problems()
{
  static const std::vector<Scalar> all = {
      {[](double x) { return x * x * x - 2.0; }, [](double x) { return 3.0 * x * x; }, [](double x) { return 6.0 * x; },
       std::cbrt(2.0)},
      {[](double x) { return std::exp(x) - 2.0; }, [](double x) { return std::exp(x); },
       [](double x) { return std::exp(x); }, std::log(2.0)},
      {[](double x) { return std::atan(x) - 0.5; }, [](double x) { return 1.0 / (1.0 + x * x); },
       [](double x) { return -2.0 * x / ((1.0 + x * x) * (1.0 + x * x)); }, std::tan(0.5)},
  };
  return all;
}

TEST(HalleyScalar, LawKIsHalleysRationalFormula)
{
  const auto K = hvs::makeLaw("K", {1.0, 1.0, 1e-12});
  for (const Scalar &p : problems())
    for (double x : {p.root - 0.4, p.root - 0.1, p.root + 0.05, p.root + 0.3}) {
      const double f = p.f(x), d = p.df(x), d2 = p.d2f(x);
      const double halley = -2.0 * f * d / (2.0 * d * d - f * d2);
      const hvs::LawResult r = K->compute(scalarState(p, x));
      EXPECT_NEAR(r.v[0], halley, 1e-13 * std::max(1.0, std::fabs(halley))) << "x = " << x;
      for (unsigned int i = 1; i < 6; ++i)
        EXPECT_EQ(r.v[i], 0.0);
    }
}

TEST(HalleyScalar, LawKConvergesCubicallyThePrintedEquation7Linearly)
{
  const auto K = hvs::makeLaw("K", {1.0, 1.0, 1e-12});
  for (const Scalar &p : problems()) {
    // Law K: the error is cubed at each step, e_{n+1} <= C e_n^3, until machine precision.
    double x = p.root + 0.3;
    std::vector<double> err = {std::fabs(x - p.root)};
    for (int n = 0; n < 4 && err.back() > 1e-15; ++n) {
      x += K->compute(scalarState(p, x)).v[0];
      err.push_back(std::fabs(x - p.root));
    }
    EXPECT_LT(err.back(), 1e-14);
    for (size_t n = 0; n + 1 < err.size() && err[n] > 1e-4; ++n) // until rounding dominates
      EXPECT_LT(err[n + 1], 10.0 * std::pow(err[n], 3)) << "step " << n;
    // The printed eq. (7), x+ = x - 2 f f' / (4 f'^2 - f f''): the ratio e_{n+1}/e_n tends to 1/2.
    double y = p.root + 0.3;
    double ratio = 0.0;
    for (int n = 0; n < 30; ++n) {
      const double f = p.f(y), d = p.df(y), d2 = p.d2f(y);
      const double before = std::fabs(y - p.root);
      y -= 2.0 * f * d / (4.0 * d * d - f * d2);
      ratio = std::fabs(y - p.root) / before;
    }
    EXPECT_NEAR(ratio, 0.5, 1e-3);
    EXPECT_GT(std::fabs(y - p.root), 1e-12); // 30 steps later, still far from machine precision
  }
}

} // namespace
