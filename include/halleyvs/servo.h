/**
 * @file servo.h
 * @brief hvs::Servo, a drop-in for ViSP 3.5's vpServo (eye-in-hand, camera frame) that runs any law of
 *        lawNames(), the second-order ones included, in a loop written for vpServo.
 *
 * A loop written for vpServo compiles with the type changed: the features are added by reference and updated in
 * place by the user, and every call of computeControlLaw() reads them. With k the number of selected rows,
 *
 *     e = s.error(s*, select)  (k, as vpServo::computeError()),
 *     e1 = x,  v1 = -x = the law's twist at unit gain (for C: x = L^+ e, vpServo's e1 = J1^+ e),
 *     computeControlLaw():  v = -lambda(e1) e1,
 *     computeControlLaw(t): v = -lambda(e1) e1 + lambda(e1) e1(0) exp(-mu t)   (vpServo's continuous sequencing),
 *
 * where lambda(e1) is the vpAdaptiveGain evaluated on |e1|_inf (as vpServo does) and e1(0) is e1 memorized at the
 * first call of either computeControlLaw() or when |t| < machine epsilon. L is s.interaction(select) and
 * L* = s*.interaction(select), as in vpServo, both read at every call (vpServo's DESIRED reads L* at its first call
 * only, unless setForceInteractionMatrixComputation(true): the same twist while s* stays constant). Settings: setLaw(),
 * setInteractionMatrixType(), setLambda(), setMu() and setPseudoInverseThreshold(); whichever is called last decides
 * its setting. The defaults are vpServo's (tests/test_servo.cpp, Servo.DefaultsAreVpServos): interaction matrix DESIRED
 * (law D), pseudo-inverse threshold 1e-6, the default vpAdaptiveGain(), mu = 4.
 *
 * Hessians, for the laws that read them (ControlLaw::usesHessians(); K* reads the desired ones): the analytic
 * H_x, H_y of point_features.h for a vpFeaturePoint (its x, y, Z), honouring select; for any other
 * vpBasicFeature, second differences of a FeatureFunction the user attaches with setFeatureFunction(), evaluated
 * at the poses given by setCameraPose() and setDesiredCameraPose(). D, C, M, G, DLS and LM need none and run on
 * any vpBasicFeature.
 */
#pragma once

#include <iostream>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/visual_features/vpBasicFeature.h>
#include <visp3/vs/vpAdaptiveGain.h>
#include <visp3/vs/vpServo.h>

#include <halleyvs/control_law.h>
#include <halleyvs/numerical_features.h>

namespace hvs {

/**
 * @brief A visual servoing task with vpServo's interface (EYEINHAND_CAMERA) and any law of lawNames().
 *
 * Not thread-safe (one loop owns it, as a vpServo). Broken contracts throw hvs::Exception naming the value: an
 * unsupported servo type or interaction matrix type, a non-finite or non-positive gain, a law that reads Hessians
 * a feature cannot give (the message names the feature and the law), computeControlLaw() before setServo() or
 * without features. A throwing computeControlLaw() changes nothing (the last error, rank and e1(0) stay).
 */
class Servo
{
public:
  /// vpServo's defaults: no servo type yet, DESIRED (law D), threshold 1e-6, vpAdaptiveGain(), mu = 4.
  Servo();

  /// Adds the pair (s, s*) by reference, as vpServo::addFeature(): both must outlive this task (or kill()).
  /// `select` picks rows of s (vpFeaturePoint::selectX(), ...; FEATURE_ALL = all).
  void addFeature(vpBasicFeature &s, vpBasicFeature &s_star, unsigned int select = vpBasicFeature::FEATURE_ALL);

  /// vpServo::EYEINHAND_CAMERA, the only type supported. Throws hvs::Exception naming any other type.
  void setServo(const vpServo::vpServoType &servo_type);

  /// CURRENT, DESIRED, MEAN select law C, D, M (PSEUDO_INVERSE); CURRENT with TRANSPOSE selects G
  /// (v = -lambda L^T e; its rank and singular values are L's at each call, where vpServo's TRANSPOSE stops updating
  /// them once the rank is full). Throws hvs::Exception for USER_DEFINED and for DESIRED or MEAN with TRANSPOSE.
  void setInteractionMatrixType(const vpServo::vpServoIteractionMatrixType &interaction_matrix_type,
                                const vpServo::vpServoInversionType &inversion = vpServo::PSEUDO_INVERSE);

  /// Any law of lawNames(); params.lambda becomes a constant gain, params.svd_threshold the pseudo-inverse
  /// threshold, params.lambda1 and params.damping are the law's. Throws hvs::Exception on an unknown name or
  /// invalid params (validateLawParams()).
  void setLaw(const std::string &name, const LawParams &params = {});

  /// Constant gain lambda (1/s). Precondition: finite and > 0; throws hvs::Exception otherwise.
  void setLambda(double lambda);
  /// Adaptive gain, vpAdaptiveGain(gain_at_zero, gain_at_infinity, slope_at_zero). Precondition: all finite,
  /// 0 < gain_at_infinity < gain_at_zero, slope_at_zero > 0; throws hvs::Exception otherwise.
  void setLambda(double gain_at_zero, double gain_at_infinity, double slope_at_zero);
  /// Any vpAdaptiveGain; a non-finite or non-positive value at some iteration throws there.
  void setLambda(const vpAdaptiveGain &lambda);

  /// mu of computeControlLaw(double) (1/s). Precondition: finite and >= 0; throws hvs::Exception otherwise.
  void setMu(double mu);

  /// Relative threshold: singular values <= threshold * largest count as zero (vpMatrix::pseudoInverse()).
  /// Precondition: finite and in (0, 1); throws hvs::Exception otherwise.
  void setPseudoInverseThreshold(double threshold);
  /// The relative pseudo-inverse threshold in use.
  double getPseudoInverseThreshold() const { return params_.svd_threshold; }

  /// Attaches f to the current feature s (added before): f(cMo) is the full feature vector of s, rows in the order
  /// of s.get_s(), and gives the Hessians of s and of its desired feature by differentiateFeatures() at the poses
  /// of setCameraPose() and setDesiredCameraPose(). Throws hvs::Exception if s was not added.
  void setFeatureFunction(const vpBasicFeature &s, const FeatureFunction &f,
                          const DifferentiationOptions &options = {});
  /// The current pose cMo at which attached feature functions are differentiated.
  void setCameraPose(const vpHomogeneousMatrix &cMo);
  /// The desired pose cdMo at which attached feature functions are differentiated for the desired Hessians.
  void setDesiredCameraPose(const vpHomogeneousMatrix &cdMo);

  /// The twist (vx, vy, vz, wx, wy, wz) in the camera frame (m/s, rad/s): v = -lambda(e1) e1.
  vpColVector computeControlLaw();
  /// Continuous sequencing: v = -lambda(e1) e1 + lambda(e1) e1(0) exp(-mu t). Precondition: t finite.
  vpColVector computeControlLaw(double t);

  /// e = s - s* of the last computeControlLaw() (as vpServo::getError(); empty before).
  vpColVector getError() const { return error_; }
  /// Rank of the law's control matrix under the threshold at the last computeControlLaw() (vpServo: of J1).
  unsigned int getTaskRank() const { return last_.rank; }
  /// Singular values of the law's control matrix at the last computeControlLaw(), largest first.
  vpColVector getTaskSingularValues() const { return last_.singular_values; }
  /// The full result of the last computeControlLaw(): twist, control matrix, rank, singular values.
  const LawResult &getLastResult() const { return last_; }
  /// The name of the law in use (one of lawNames()).
  const std::string &getLaw() const { return law_name_; }
  /// Number of selected feature rows k.
  unsigned int getDimension() const;

  /// Prints the task as vpServo::print() does at the given level: law, gain, threshold, features, L, e.
  void print(vpServo::vpServoPrintType display_level = vpServo::ALL, std::ostream &os = std::cout) const;

  /// Forgets the features (as vpServo::kill()); the settings stay.
  void kill();

private:
  struct Pair {
    vpBasicFeature *s;        ///< current feature, the user's
    vpBasicFeature *s_star;   ///< desired feature, the user's
    unsigned int select;      ///< rows of s used
    FeatureFunction function; ///< optional: full feature vector of s as a function of the pose
    DifferentiationOptions options;
  };

  vpColVector compute(double t, bool sequencing);
  void setLawName(const std::string &name);
  std::vector<vpMatrix> hessians(bool desired, const std::string &why) const;

  std::vector<Pair> pairs_;
  bool servo_set_ = false;
  std::string law_name_ = "D";
  LawParams params_;
  std::unique_ptr<ControlLaw> law_; ///< law_name_ with params_ at unit gain (lambda = 1)
  vpAdaptiveGain gain_;
  double mu_ = 4.0;
  bool first_call_ = true;
  vpColVector e1_initial_;
  vpColVector error_;
  LawResult last_;
  vpHomogeneousMatrix cMo_, cdMo_;
  bool cMo_set_ = false, cdMo_set_ = false;
};

} // namespace hvs
