// The picture of docs/image-measurement.md: hvs::DotTracker (linked from halleyvs::core alone) on ViSP's recorded cube
// sequence every STEP frames from the four corner dots, a black cross at each tracked centroid, on
// four frames (0 and three more) cropped about the cube and put side by side; plain vpDot2 on the same frames is
// printed. Writes only OUT.
//   build/apps/studies/cube_tracking VISP_IMAGES_DIR OUT.png [STEP (default 6)]
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <visp3/blob/vpDot2.h>
#include <visp3/core/vpImageDraw.h>
#include <visp3/io/vpImageIo.h>

#include <halleyvs/dot_tracker.h>

namespace {

std::string frameFile(const std::string &dir, int k)
{
  std::ostringstream s;
  s << dir << "/cube/image." << std::setw(4) << std::setfill('0') << k << ".pgm";
  return s.str();
}

} // namespace

int main(int argc, char **argv)
{
  if (argc < 3) {
    std::cerr << "usage: cube_tracking VISP_IMAGES_DIR OUT.png [STEP]\n";
    return 2;
  }
  const std::string dir = argv[1], out = argv[2];
  const int step = argc > 3 ? std::stoi(argv[3]) : 6;
  try {
    const std::vector<vpImagePoint> seeds = {vpImagePoint(87, 193), vpImagePoint(83, 240), vpImagePoint(128, 243),
                                             vpImagePoint(132, 196)};
    vpImage<unsigned char> I;
    vpImageIo::read(I, frameFile(dir, 0));
    hvs::DotTracker tracker;
    tracker.initTracking(I, seeds);
    std::vector<vpDot2> plain(seeds.size());
    for (std::size_t i = 0; i < seeds.size(); ++i)
      plain[i].initTracking(I, seeds[i]);
    bool plain_on = true;
    // The crop: 160 x 140 px about the cube; four panels.
    const unsigned int cw = 160, ch = 140, u0 = 100, v0 = 40;
    vpImage<unsigned char> sheet(ch, 4 * cw, 0);
    int panel = 0;
    const int shown = (80 / step) / 3; // every `shown` tracked frames after frame 0
    int tracked = 0;
    for (int k = 0; k < 80 && panel < 4; k += step) {
      vpImageIo::read(I, frameFile(dir, k));
      std::vector<vpImagePoint> c = k == 0 ? tracker.getCogs() : tracker.track(I);
      if (k > 0 && plain_on)
        try {
          for (vpDot2 &d : plain)
            d.track(I);
        } catch (const vpException &e) {
          std::cout << "plain vpDot2, step " << step << ": lost at frame " << k << ": " << e.getStringMessage() << "\n";
          plain_on = false;
        }
      if (k > 0 && ++tracked % shown != 0)
        continue;
      for (const vpImagePoint &p : c)
        vpImageDraw::drawCross(I, p, 11, 0, 1);
      for (unsigned int r = 0; r < ch; ++r)
        for (unsigned int q = 0; q < cw; ++q)
          sheet[r][panel * cw + q] = I[v0 + r][u0 + q];
      std::cout << "panel " << panel + 1 << ": frame " << k;
      for (const vpImagePoint &p : c)
        std::cout << " (" << p.get_u() << ", " << p.get_v() << ")";
      std::cout << "\n";
      ++panel;
    }
    vpImageIo::write(sheet, out);
    std::cout << "DotTracker, step " << step << ": " << tracker.getRecoveries() << " re-detections; wrote " << out
              << "\n";
  } catch (const vpException &e) {
    std::cerr << "cube_tracking: " << e.getStringMessage() << "\n";
    return 1;
  }
  return 0;
}
