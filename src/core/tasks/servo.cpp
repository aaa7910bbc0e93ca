#include <halleyvs/servo.h>

#include <cmath>
#include <cstdlib>
#include <cxxabi.h>
#include <limits>
#include <sstream>
#include <typeinfo>

#include <visp3/visual_features/vpFeaturePoint.h>

#include <halleyvs/exception.h>
#include <halleyvs/point_features.h>

namespace hvs {
namespace {

const char *const kWho = "hvs::Servo";

[[noreturn]] void fail(const std::string &what, int code = vpException::badValue)
{
  throw Exception(code, std::string(kWho) + "::" + what);
}

std::string number(double value)
{
  std::ostringstream os;
  os.precision(17);
  os << value;
  return os.str();
}

// The dynamic type of a feature, demangled ("vpFeaturePoint").
std::string typeName(const vpBasicFeature &feature)
{
  const char *mangled = typeid(feature).name();
  int status = 0;
  char *demangled = abi::__cxa_demangle(mangled, nullptr, nullptr, &status);
  std::string name = (status == 0 && demangled != nullptr) ? demangled : mangled;
  std::free(demangled);
  return name;
}

// Rows of a feature of full dimension n kept by `select`, in order (vpBasicFeature::FEATURE_LINE[i] = 1 << i).
std::vector<unsigned int> selectedRows(unsigned int select, unsigned int n)
{
  std::vector<unsigned int> rows;
  for (unsigned int i = 0; i < n && i < 32; ++i)
    if ((vpBasicFeature::FEATURE_LINE[i] & select) != 0)
      rows.push_back(i);
  return rows;
}

// Whether law `name` reads the desired Hessians H* (only K*, "Ks"; see laws.h).
bool readsDesiredHessians(const std::string &name)
{
  return name == "Ks";
}

// The law at unit gain: the servo applies its own gain (vpAdaptiveGain) to the law's twist.
std::unique_ptr<ControlLaw> unitGainLaw(const std::string &name, LawParams params)
{
  params.lambda = 1.0;
  return makeLaw(name, params);
}

} // namespace

Servo::Servo()
{
  params_.svd_threshold = 1e-6; // vpServo's
  law_ = unitGainLaw(law_name_, params_);
}

void Servo::addFeature(vpBasicFeature &s, vpBasicFeature &s_star, unsigned int select)
{
  pairs_.push_back(Pair{&s, &s_star, select, FeatureFunction(), DifferentiationOptions()});
}

void Servo::setServo(const vpServo::vpServoType &servo_type)
{
  if (servo_type != vpServo::EYEINHAND_CAMERA)
    fail("setServo: only vpServo::EYEINHAND_CAMERA (" + std::to_string(static_cast<int>(vpServo::EYEINHAND_CAMERA)) +
             ") is supported, got servo type " + std::to_string(static_cast<int>(servo_type)),
         vpException::notImplementedError);
  servo_set_ = true;
}

void Servo::setLawName(const std::string &name)
{
  std::unique_ptr<ControlLaw> law = unitGainLaw(name, params_); // throws before anything changes
  law_ = std::move(law);
  law_name_ = name;
}

void Servo::setInteractionMatrixType(const vpServo::vpServoIteractionMatrixType &interaction_matrix_type,
                                     const vpServo::vpServoInversionType &inversion)
{
  const char *name = nullptr;
  switch (interaction_matrix_type) {
  case vpServo::CURRENT:
    name = inversion == vpServo::TRANSPOSE ? "G" : "C";
    break;
  case vpServo::DESIRED:
    name = "D";
    break;
  case vpServo::MEAN:
    name = "M";
    break;
  default:
    fail("setInteractionMatrixType: only CURRENT, DESIRED and MEAN are supported, got interaction matrix type " +
             std::to_string(static_cast<int>(interaction_matrix_type)),
         vpException::notImplementedError);
  }
  if (inversion == vpServo::TRANSPOSE && interaction_matrix_type != vpServo::CURRENT)
    fail(std::string("setInteractionMatrixType: TRANSPOSE is supported with CURRENT only (law G), got ") +
             (interaction_matrix_type == vpServo::DESIRED ? "DESIRED" : "MEAN"),
         vpException::notImplementedError);
  if (inversion != vpServo::TRANSPOSE && inversion != vpServo::PSEUDO_INVERSE)
    fail("setInteractionMatrixType: unknown inversion type " + std::to_string(static_cast<int>(inversion)));
  setLawName(name);
}

void Servo::setLaw(const std::string &name, const LawParams &params)
{
  validateLawParams(params, std::string(kWho) + "::setLaw");
  std::unique_ptr<ControlLaw> law = unitGainLaw(name, params); // throws on an unknown name, before any change
  params_ = params;
  law_ = std::move(law);
  law_name_ = name;
  gain_.initFromConstant(params.lambda);
}

void Servo::setLambda(double lambda)
{
  if (!std::isfinite(lambda) || lambda <= 0.0)
    fail("setLambda: lambda must be finite and > 0, got " + number(lambda));
  gain_.initFromConstant(lambda);
}

void Servo::setLambda(double gain_at_zero, double gain_at_infinity, double slope_at_zero)
{
  if (!std::isfinite(gain_at_zero) || !std::isfinite(gain_at_infinity) || !std::isfinite(slope_at_zero) ||
      !(gain_at_infinity > 0.0) || !(gain_at_zero > gain_at_infinity) || !(slope_at_zero > 0.0))
    fail("setLambda: expected finite gains with 0 < gain_at_infinity < gain_at_zero and slope_at_zero > 0, got "
         "gain_at_zero = " +
         number(gain_at_zero) + ", gain_at_infinity = " + number(gain_at_infinity) +
         ", slope_at_zero = " + number(slope_at_zero));
  gain_.initStandard(gain_at_zero, gain_at_infinity, slope_at_zero);
}

void Servo::setLambda(const vpAdaptiveGain &lambda)
{
  gain_ = lambda;
}

void Servo::setMu(double mu)
{
  if (!std::isfinite(mu) || mu < 0.0)
    fail("setMu: mu must be finite and >= 0, got " + number(mu));
  mu_ = mu;
}

void Servo::setPseudoInverseThreshold(double threshold)
{
  if (!std::isfinite(threshold) || threshold <= 0.0 || threshold >= 1.0)
    fail("setPseudoInverseThreshold: the threshold must be finite and in (0, 1), got " + number(threshold));
  LawParams params = params_;
  params.svd_threshold = threshold;
  std::unique_ptr<ControlLaw> law = unitGainLaw(law_name_, params);
  params_ = params;
  law_ = std::move(law);
}

void Servo::setFeatureFunction(const vpBasicFeature &s, const FeatureFunction &f, const DifferentiationOptions &options)
{
  for (Pair &pair : pairs_)
    if (pair.s == &s) {
      if (!f)
        fail("setFeatureFunction: the feature function is empty (feature " + typeName(s) + ")");
      pair.function = f;
      pair.options = options;
      return;
    }
  fail("setFeatureFunction: the feature (" + typeName(s) + ") was not added with addFeature()");
}

void Servo::setCameraPose(const vpHomogeneousMatrix &cMo)
{
  cMo_ = cMo;
  cMo_set_ = true;
}

void Servo::setDesiredCameraPose(const vpHomogeneousMatrix &cdMo)
{
  cdMo_ = cdMo;
  cdMo_set_ = true;
}

unsigned int Servo::getDimension() const
{
  unsigned int k = 0;
  for (const Pair &pair : pairs_)
    k += pair.s->getDimension(pair.select);
  return k;
}

std::vector<vpMatrix> Servo::hessians(bool desired, const std::string &why) const
{
  std::vector<vpMatrix> H;
  for (std::size_t i = 0; i < pairs_.size(); ++i) {
    const Pair &pair = pairs_[i];
    const vpBasicFeature &feature = desired ? *pair.s_star : *pair.s;
    const std::string where = "computeControlLaw: law " + law_name_ + " reads " + why + ", feature " +
                              std::to_string(i) + " (" + typeName(feature) + ")";
    const unsigned int n = feature.getDimension(vpBasicFeature::FEATURE_ALL);
    const std::vector<unsigned int> rows = selectedRows(pair.select, n);
    if (const auto *point = dynamic_cast<const vpFeaturePoint *>(&feature)) {
      const double x = point->get_x(), y = point->get_y(), Z = point->get_Z();
      for (unsigned int r : rows)
        H.push_back(r == 0 ? pointHessianX(x, y, Z) : pointHessianY(x, y, Z));
      continue;
    }
    if (!pair.function)
      fail(where + " has none: attach a FeatureFunction with setFeatureFunction()");
    if (desired ? !cdMo_set_ : !cMo_set_)
      fail(where + " is differentiated at the " + (desired ? "desired" : "current") + " pose, never given: call " +
           (desired ? "setDesiredCameraPose()" : "setCameraPose()"));
    const FeatureDerivatives d = differentiateFeatures(pair.function, desired ? cdMo_ : cMo_, pair.options);
    if (d.s.getRows() != n)
      fail(where + ": its FeatureFunction gives " + std::to_string(d.s.getRows()) + " values, expected " +
               std::to_string(n) + " (the dimension of the feature)",
           vpException::dimensionError);
    for (unsigned int r : rows)
      H.push_back(d.H[r]);
  }
  return H;
}

vpColVector Servo::compute(double t, bool sequencing)
{
  if (!servo_set_)
    fail("computeControlLaw: no servo type: call setServo(vpServo::EYEINHAND_CAMERA) first");
  if (pairs_.empty())
    fail("computeControlLaw: no feature: call addFeature() first", vpException::dimensionError);
  if (sequencing && !std::isfinite(t))
    fail("computeControlLaw: t must be finite, got " + number(t));

  // e and L as vpServo::computeError() and computeInteractionMatrix() build them, feature by feature.
  ServoState state;
  vpColVector error;
  for (Pair &pair : pairs_) {
    error.stack(pair.s->error(*pair.s_star, pair.select));
    state.L.stack(pair.s->interaction(pair.select));
    state.L_star.stack(pair.s_star->interaction(pair.select));
  }
  const unsigned int k = error.getRows();
  // The laws see e = s - s* only: s = e, s* = 0 gives e bit for bit, for features whose error is not s - s*.
  state.s = error;
  state.s_star.resize(k, true);
  const vpMatrix zero(6, 6, 0.0);
  state.H = law_->usesHessians() ? hessians(false, "the current Hessians") : std::vector<vpMatrix>(k, zero);
  state.H_star =
      readsDesiredHessians(law_name_) ? hessians(true, "the desired Hessians") : std::vector<vpMatrix>(k, zero);

  LawResult result = law_->compute(state);
  // vpServo: e1 = J1^+ e; the unit-gain twist is -e1.
  const vpColVector e1 = -result.v;
  const double g = gain_(e1);
  if (!std::isfinite(g) || g <= 0.0)
    fail("computeControlLaw: the gain lambda(|e1|_inf) must be finite and > 0, got " + number(g) +
         " at |e1|_inf = " + number(e1.getRows() > 0 ? e1.infinityNorm() : 0.0));
  vpColVector v;
  const bool refresh = sequencing && (first_call_ || std::fabs(t) < std::numeric_limits<double>::epsilon() ||
                                      e1_initial_.getRows() != e1.getRows());
  if (sequencing) {
    const vpColVector &e1_initial = refresh ? e1 : e1_initial_;
    v = -g * e1 + g * e1_initial * std::exp(-mu_ * t);
  } else {
    v = -g * e1;
  }

  // Nothing changed until here.
  if (refresh)
    e1_initial_ = e1;
  first_call_ = false;
  error_ = error;
  result.v = v;
  last_ = result;
  return v;
}

vpColVector Servo::computeControlLaw()
{
  return compute(0.0, false);
}

vpColVector Servo::computeControlLaw(double t)
{
  return compute(t, true);
}

void Servo::print(vpServo::vpServoPrintType display_level, std::ostream &os) const
{
  const bool all = display_level == vpServo::ALL;
  if (all)
    os << "Visual servoing task: " << std::endl;
  if (all || display_level == vpServo::CONTROLLER) {
    os << "Type of control law " << std::endl;
    if (servo_set_)
      os << "Eye-in-hand configuration " << std::endl << "Control in the camera frame " << std::endl;
    else
      os << "Type of task have not been chosen yet ! " << std::endl;
    os << "hvs law " << law_name_ << " (lambda1 = " << params_.lambda1 << ", damping = " << params_.damping
       << "), pseudo-inverse threshold " << params_.svd_threshold << std::endl;
  }
  if (all || display_level == vpServo::FEATURE_CURRENT) {
    os << "List of visual features : s" << std::endl;
    for (const Pair &pair : pairs_)
      pair.s->print(pair.select);
  }
  if (all || display_level == vpServo::FEATURE_DESIRED) {
    os << "List of desired visual features : s*" << std::endl;
    for (const Pair &pair : pairs_)
      pair.s_star->print(pair.select);
  }
  if (all || display_level == vpServo::INTERACTION_MATRIX) {
    os << "Control matrix of law " << law_name_ << " " << std::endl;
    if (last_.control_matrix.getRows() > 0)
      os << last_.control_matrix << std::endl;
    else
      os << "not yet computed " << std::endl;
  }
  if (all || display_level == vpServo::ERROR_VECTOR || display_level == vpServo::MINIMUM) {
    os << "Error vector (s-s*) " << std::endl;
    if (error_.getRows() > 0)
      os << error_.t() << std::endl;
    else
      os << "not yet computed " << std::endl;
  }
  if (all || display_level == vpServo::GAIN)
    os << "Gain : " << gain_ << std::endl;
}

void Servo::kill()
{
  pairs_.clear();
}

} // namespace hvs
