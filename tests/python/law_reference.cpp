// The C++ side of tests/python/test_laws.py: seeded servo states of image points and, for each, every law's result
// computed by the library itself, as JSON on stdout (doubles in shortest round-trip form, so Python reads the exact
// values). Usage: law_reference [states] (default 20). State 0 is the paper's singular goal seen from p_i.
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpPoint.h>

#include <halleyvs/control_law.h>
#include <halleyvs/feature_stack.h>
#include <halleyvs/point_features.h>
#include <halleyvs/simulation/scenario.h>

namespace {

nlohmann::json toJson(const vpMatrix &m)
{
  nlohmann::json a = nlohmann::json::array();
  for (unsigned int i = 0; i < m.getRows(); ++i) {
    nlohmann::json r = nlohmann::json::array();
    for (unsigned int j = 0; j < m.getCols(); ++j)
      r.push_back(m[i][j]);
    a.push_back(r);
  }
  return a;
}

nlohmann::json toJson(const vpColVector &v)
{
  nlohmann::json a = nlohmann::json::array();
  for (unsigned int i = 0; i < v.size(); ++i)
    a.push_back(v[i]);
  return a;
}

nlohmann::json toJson(const std::vector<vpMatrix> &ms)
{
  nlohmann::json a = nlohmann::json::array();
  for (const vpMatrix &m : ms)
    a.push_back(toJson(m));
  return a;
}

// The points of the scenario's target seen from cMo.
std::vector<hvs::ImagePoint> seen(const hvs::Scenario &sc, const vpHomogeneousMatrix &cMo)
{
  std::vector<hvs::ImagePoint> out;
  for (const auto &p : sc.target_points) {
    vpPoint q(p[0], p[1], p[2]);
    q.track(cMo);
    out.push_back({q.get_x(), q.get_y(), q.get_Z()});
  }
  return out;
}

} // namespace

int main(int argc, char **argv)
{
  const int count = argc > 1 ? std::stoi(argv[1]) : 20;
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> xy(-0.3, 0.3), z(0.4, 0.9), dxy(-0.05, 0.05), dz(-0.1, 0.1);
  const hvs::Scenario sc;
  nlohmann::json states = nlohmann::json::array();
  for (int n = 0; n < count; ++n) {
    std::vector<hvs::ImagePoint> cur, des;
    if (n == 0) {
      cur = seen(sc, sc.initial_pose.matrix());
      des = seen(sc, sc.desired_pose.matrix());
    } else {
      const int points = 3 + n % 3; // 3, 4 or 5 points
      for (int i = 0; i < points; ++i) {
        des.push_back({xy(rng), xy(rng), z(rng)});
        cur.push_back({des.back().x + dxy(rng), des.back().y + dxy(rng), des.back().Z + dz(rng)});
      }
    }
    const hvs::ServoState st = hvs::servoState(hvs::stackPointFeatures(cur), hvs::stackPointFeatures(des));
    nlohmann::json laws = nlohmann::json::object();
    for (const std::string &name : hvs::lawNames()) {
      const hvs::LawResult r = hvs::makeLaw(name)->compute(st);
      laws[name] = {{"v", toJson(r.v)},
                    {"rank", r.rank},
                    {"singular_values", toJson(r.singular_values)},
                    {"control_matrix", toJson(r.control_matrix)}};
    }
    states.push_back({{"s", toJson(st.s)},
                      {"s_star", toJson(st.s_star)},
                      {"L", toJson(st.L)},
                      {"L_star", toJson(st.L_star)},
                      {"H", toJson(st.H)},
                      {"H_star", toJson(st.H_star)},
                      {"laws", laws}});
  }
  std::cout << states.dump() << "\n";
  return 0;
}
