// What hvs::DotTracker saw in one frame, drawn on that frame for the user to look at (hvs-lab-simulator
// --save-frames and --display). Header-only; it draws with ViSP's core (vpImageDraw, vpFont) into a vpImage<vpRGBa>,
// so it needs no display and works headless; a vpDisplay shows the result (vpDisplay::display(vpImage<vpRGBa>)).
//
// On the camera's gray frame, for each dot i, in the colour of its state (dotState(); the legend at the top left
// names them):
//   - its centroid, the one track() returned (getDot(i).getCog()): a cross of 11 px whose centre pixel is the
//     centroid rounded to the nearest pixel;
//   - its gray-level window, as step 5 of dot_tracker.h forms it (approximately): vpDot2's bounding box of the
//     binarised blob grown by centroid_margin_px, a rectangle;
//   - vpDot2's border of the binarised blob (getDot(i).getEdges()), in cyan;
//   - its number (i + 1), beside the window;
// and below the frame, a strip with each dot's window magnified (each pixel a square), the same marks at their
// sub-pixel places, its state and, where it fell back, the guard's reason.
// The states, each with its colour: tracked (green), re-detected by step 4 (orange), fell back to vpDot2's centroid
// by step 5's guard (red); a dot both re-detected and fallen back is drawn re-detected and its label says both.
// Where hvs::DotStatus has a `visible` field (a tracker that reports the dots it did not see), a dot not seen is
// drawn hidden (gray): its last centroid, no window.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <visp3/core/vpColor.h>
#include <visp3/core/vpFont.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImageConvert.h>
#include <visp3/core/vpImageDraw.h>
#include <visp3/core/vpRect.h>

#include <halleyvs/dot_tracker.h>

namespace hvs_apps {

/// What the tracker did with one dot in the last frame, as drawn.
enum class DotState { Tracked, Redetected, FellBack, Hidden };

/// The state drawn for a dot's status: hidden (not seen) before re-detected before fell back before tracked.
inline DotState dotState(const hvs::DotStatus &s)
{
  if (!s.visible)
    return DotState::Hidden;
  if (s.redetected)
    return DotState::Redetected;
  return s.centroid_fallback ? DotState::FellBack : DotState::Tracked;
}

/// The state's name, as the legend and the apps' CSV write it: tracked, re-detected, fell-back, hidden.
inline const char *toString(DotState s)
{
  switch (s) {
  case DotState::Tracked:
    return "tracked";
  case DotState::Redetected:
    return "re-detected";
  case DotState::FellBack:
    return "fell-back";
  case DotState::Hidden:
    break;
  }
  return "hidden";
}

/// The state's colour (RGB): tracked (0, 255, 0), re-detected (255, 165, 0), fell-back (255, 0, 0), hidden (128, 128,
/// 128): ViSP's vpColor::green, orange, red and gray.
inline vpColor stateColor(DotState s)
{
  switch (s) {
  case DotState::Tracked:
    return vpColor::green;
  case DotState::Redetected:
    return vpColor::orange;
  case DotState::FellBack:
    return vpColor::red;
  case DotState::Hidden:
    break;
  }
  return vpColor::gray;
}

/// Dot i's gray-level window (px): vpDot2's bounding box grown by the tracker's centroid_margin_px, clipped to the
/// w x h frame. Precondition: i < tracker.getDotCount().
inline vpRect dotWindow(const hvs::DotTracker &tracker, std::size_t i, unsigned int w, unsigned int h)
{
  const vpDot2 &d = tracker.getDot(i);
  const double m = tracker.getParams().centroid_margin_px;
  const double left = std::max(0.0, std::floor(d.getBBox().getLeft() - m)),
               top = std::max(0.0, std::floor(d.getBBox().getTop() - m));
  const double right = std::min(w - 1.0, std::ceil(d.getBBox().getRight() + m)),
               bottom = std::min(h - 1.0, std::ceil(d.getBBox().getBottom() + m));
  return vpRect(vpImagePoint(top, left), vpImagePoint(bottom, right));
}

namespace detail {
// Dot i's inset in the strip below the frame: the window grown by 2 px, each pixel a k x k square, in the cell of
// `out` whose top left is (top, left) and whose side is `cell`; the border, the window and the centroid drawn at their
// sub-pixel places; its label and the fallback's reason (wrapped) below.
inline void drawInset(const vpImage<unsigned char> &I, const hvs::DotTracker &tracker, std::size_t i,
                      const hvs::DotStatus &s, const vpFont &font, unsigned int top, unsigned int left,
                      unsigned int cell, vpImage<vpRGBa> &out)
{
  const unsigned int w = I.getWidth(), h = I.getHeight();
  const DotState state = dotState(s);
  const vpColor c = stateColor(state);
  const vpRect win = dotWindow(tracker, i, w, h);
  const int j0 = std::max(0, static_cast<int>(win.getLeft()) - 2), i0 = std::max(0, static_cast<int>(win.getTop()) - 2);
  const int j1 = std::min(static_cast<int>(w) - 1, static_cast<int>(win.getRight()) + 2),
            i1 = std::min(static_cast<int>(h) - 1, static_cast<int>(win.getBottom()) + 2);
  const int side = std::max(j1 - j0 + 1, i1 - i0 + 1);
  const int k = std::max(1, static_cast<int>(cell) - 8) / side; // pixels per frame pixel
  if (k < 1 || state == DotState::Hidden)
    return;
  // Frame coordinate (u, v) to the inset's pixel (pixel centres at integers: pixel j covers [j - 0.5, j + 0.5)).
  const auto at = [&](double v, double u) { return vpImagePoint(top + k * (v - i0 + 0.5), left + k * (u - j0 + 0.5)); };
  for (int r = i0; r <= i1; ++r)
    for (int q = j0; q <= j1; ++q) {
      const unsigned char g = I[r][q];
      for (int a = 0; a < k; ++a)
        for (int b = 0; b < k; ++b) {
          const unsigned int y = top + k * (r - i0) + a, x = left + k * (q - j0) + b;
          if (y < out.getHeight() && x < out.getWidth())
            out[y][x] = vpRGBa(g, g, g);
        }
    }
  for (const vpImagePoint &e : tracker.getDot(i).getEdges())
    vpImageDraw::drawRectangle(out, vpRect(at(e.get_i(), e.get_j()) - vpImagePoint(1, 1), 3, 3), vpColor::cyan, true);
  vpImageDraw::drawRectangle(
      out, vpRect(at(win.getTop() - 0.5, win.getLeft() - 0.5), at(win.getBottom() + 0.5, win.getRight() + 0.5)), c,
      false, 2);
  vpImageDraw::drawCross(out, at(tracker.getDot(i).getCog().get_i(), tracker.getDot(i).getCog().get_j()),
                         std::max(9, k * 2), c, 2);
  // The label and the reason, wrapped to the cell.
  const unsigned int below = top + k * side + 4;
  std::string text = std::to_string(i + 1) + " " + toString(state);
  if (s.centroid_fallback)
    text += (state == DotState::Redetected ? ", fell-back: " : ": ") + s.fallback_reason;
  const std::size_t per_line =
      std::max<std::size_t>(8, static_cast<std::size_t>(cell / std::max(1.0, font.getMeasure("m").get_j())) - 1);
  for (unsigned int line = 0; line < 5 && !text.empty(); ++line) {
    std::size_t n = std::min(per_line, text.size());
    if (n < text.size() && text.rfind(' ', n) != std::string::npos && text.rfind(' ', n) > per_line / 2)
      n = text.rfind(' ', n);
    font.drawText(out, text.substr(0, n), vpImagePoint(below + line * (font.getHeight() + 2.0), left), c);
    text = text.substr(std::min(text.size(), n + 1));
  }
}
} // namespace detail

/// Height of the strip of insets below the frame in drawTrackerView()'s image, for a frame `width` px wide with `dots`
/// dots (px): a square cell per dot, at most 200 px, and 4 lines of text.
inline unsigned int insetStripHeight(unsigned int width, std::size_t dots)
{
  return dots == 0 ? 0 : std::min(200u, width / static_cast<unsigned int>(dots)) + 5 * 14 + 8;
}

/**
 * @brief The gray frame I with what `tracker` did in it drawn on it (see the file comment), into out (resized): the
 *        frame itself, its pixels at their place in the first I.getHeight() rows, then a strip of
 *        insetStripHeight() rows with each dot's window magnified. `title` is written at the top left above the
 *        legend (e.g. "frame 25"). Precondition: the tracker tracked I (initTracking() or track() on it was the last
 *        call).
 */
inline void drawTrackerView(const vpImage<unsigned char> &I, const hvs::DotTracker &tracker, const std::string &title,
                            vpImage<vpRGBa> &out)
{
  const unsigned int w = I.getWidth(), h = I.getHeight();
  const std::size_t n = tracker.getDotCount();
  out.resize(h + insetStripHeight(w, n), w);
  out = vpRGBa(0, 0, 0);
  for (unsigned int r = 0; r < h; ++r)
    for (unsigned int q = 0; q < w; ++q)
      out[r][q] = vpRGBa(I[r][q], I[r][q], I[r][q]);
  static const vpFont font(12, vpFont::GENERIC_MONOSPACE); // built in: no font file to find at run time
  const std::vector<hvs::DotStatus> &status = tracker.getStatus();
  const unsigned int cell = n == 0 ? 0 : std::min(200u, w / static_cast<unsigned int>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const hvs::DotStatus s = i < status.size() ? status[i] : hvs::DotStatus();
    const DotState state = dotState(s);
    const vpColor c = stateColor(state);
    const vpDot2 &d = tracker.getDot(i);
    const vpImagePoint cog = d.getCog();
    const vpRect win = dotWindow(tracker, i, w, h);
    if (state != DotState::Hidden) {
      for (const vpImagePoint &e : d.getEdges())
        if (e.get_i() >= 0 && e.get_j() >= 0 && e.get_i() < h && e.get_j() < w)
          out[static_cast<unsigned int>(e.get_i())][static_cast<unsigned int>(e.get_j())] = vpColor::cyan;
      vpImageDraw::drawRectangle(out, win, c, false, 1);
    }
    // The cross last, so that its centre pixel is the centroid's colour.
    const vpImagePoint centre(std::round(cog.get_i()), std::round(cog.get_j()));
    vpImageDraw::drawCross(out, centre, 11, c, 1);
    if (centre.get_i() >= 0 && centre.get_j() >= 0 && centre.get_i() < h && centre.get_j() < w)
      out[static_cast<unsigned int>(centre.get_i())][static_cast<unsigned int>(centre.get_j())] = c;
    const std::string label = std::to_string(i + 1);
    font.drawText(out, label, vpImagePoint(std::max(0.0, win.getTop() - font.getHeight() - 2.0), win.getRight() + 2.0),
                  c, vpColor::black);
    detail::drawInset(I, tracker, i, s, font, h + 4, static_cast<unsigned int>(i) * cell + 4, cell - 8, out);
  }
  // The title and the legend, top left.
  const double line = font.getHeight() + 3.0;
  font.drawText(out, title, vpImagePoint(4, 4), vpColor::white, vpColor::black);
  const DotState states[] = {DotState::Tracked, DotState::Redetected, DotState::FellBack, DotState::Hidden};
  double top = 4 + line;
  for (DotState s : states) {
    vpImageDraw::drawRectangle(out, vpRect(4, top + 2, 9, 9), stateColor(s), true);
    font.drawText(out, toString(s), vpImagePoint(top, 18), stateColor(s), vpColor::black);
    top += line;
  }
  font.drawText(out, "+ centroid, [] window (box + margin): the state's colour", vpImagePoint(top, 4), vpColor::white,
                vpColor::black);
  top += line;
  vpImageDraw::drawRectangle(out, vpRect(4, top + 2, 9, 9), vpColor::cyan, false);
  font.drawText(out, "vpDot2's border", vpImagePoint(top, 18), vpColor::cyan, vpColor::black);
}

} // namespace hvs_apps
