/**
 * @file ellipse_fit.h
 * @brief The measurement of an ellipse feature: the ellipse fitted to points of its image contour, as the
 *        features (xc, yc, n20, n11, n02) of ViSP 3.5's vpFeatureEllipse.
 *
 * The fit is the algebraic least-squares conic a x^2 + b xy + c y^2 + d x + e y + f = 0: the right singular
 * vector of the smallest singular value of the design matrix [x^2, xy, y^2, x, y, 1], on points first centred
 * and scaled to unit RMS radius (Hartley's normalization, without which the columns differ by orders of
 * magnitude in normalized image coordinates). With M = [a, b/2; b/2, c], the centre is c0 = -M^-1 (d, e)/2 and
 * the ellipse (p - c0)^T Q^-1 (p - c0) = 1 has Q = -F(c0) M^-1, F the conic's polynomial. The normalized
 * centred moments of a uniform ellipse are [n20, n11; n11, n02] = Q / 4 (n_ij = mu_ij / area), the values
 * vpFeatureBuilder::create(vpFeatureEllipse, vpCircle) gives (test_ellipse_fit.cpp).
 */
#pragma once

#include <array>
#include <vector>

#include <visp3/core/vpColVector.h>

namespace hvs {

/**
 * @brief (xc, yc, n20, n11, n02) of the ellipse a x^2 + b xy + c y^2 + d x + e y + f = 0, conic = (a, b, c, d, e, f)
 *        (any non-zero scale, either sign), in closed form (see the file comment): no angle, no square root.
 *
 * Throws hvs::Exception naming the discriminant when the conic is not a real ellipse (`who` starts the message).
 */
vpColVector ellipseFeaturesFromConic(const std::array<double, 6> &conic,
                                     const char *who = "hvs::ellipseFeaturesFromConic");

/**
 * @brief (xc, yc, n20, n11, n02) of the ellipse fitted to `points` (normalized image coordinates x, y).
 *
 * Precondition: >= 5 finite points, not all on one line. Throws hvs::Exception naming the bad value when a
 * precondition fails or when the best conic is not an ellipse (a hyperbola, a parabola or a line pair: the
 * discriminant b^2 - 4ac is given).
 */
vpColVector fitEllipseFeatures(const std::vector<std::array<double, 2>> &points);

} // namespace hvs
