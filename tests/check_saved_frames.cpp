// Checks the frames that hvs-lab-simulator --save-frames DIR --save-every N wrote (apps/common/tracker_view.h),
// read back by libpng (vpImageIo's system backend; they were encoded by OpenCV's):
//   usage: check_saved_frames DIR N ITERATIONS SAVED FALLBACKS
// ITERATIONS the iterations the run printed, SAVED the frames it said it saved, FALLBACKS its tracker's fallbacks.
//   - the PNG files in DIR are frame-init.png and frame-NNNNN.png for exactly the frames of DIR/frames.csv, SAVED of
//     them: the initial frame, every N-th iteration below ITERATIONS, and the others only where a dot was re-detected
//     or fell back;
//   - the rows with a fallback reason add up to FALLBACKS (every frame with a fallback was saved);
//   - each image is 640 px wide, the 640 x 480 frame on top (the insets below it), and at each dot's centroid
//     (frames.csv's u, v rounded) the pixel is the colour of its state (tracked (0, 255, 0), re-detected (255, 165,
//     0), fell-back (255, 0, 0), hidden (128, 128, 128)); the frame's bottom-right corner, where nothing is drawn, is
//     gray (r = g = b).
// Prints what it checked; exits 1 naming the first failure.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <dirent.h>

#include <visp3/core/vpImage.h>
#include <visp3/core/vpRGBa.h>
#include <visp3/io/vpImageIo.h>

namespace {

struct Row {
  unsigned int dot = 0;
  double u = 0, v = 0;
  std::string state, reason;
};

int failure(const std::string &what)
{
  std::cerr << "check_saved_frames: " << what << std::endl;
  return 1;
}

} // namespace

int main(int argc, char **argv)
{
  if (argc != 6)
    return failure("usage: check_saved_frames DIR N ITERATIONS SAVED FALLBACKS");
  const std::string dir = argv[1];
  const unsigned int every = std::stoul(argv[2]), iterations = std::stoul(argv[3]), saved = std::stoul(argv[4]),
                     fallbacks = std::stoul(argv[5]);

  std::ifstream in(dir + "/frames.csv");
  std::string line;
  if (!std::getline(in, line) || line != "frame,dot,u,v,state,reason")
    return failure(dir + "/frames.csv: missing or not the expected header");
  std::map<std::string, std::vector<Row>> rows;
  unsigned int reasons = 0;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string f, d, u, v, state;
    if (!std::getline(s, f, ',') || !std::getline(s, d, ',') || !std::getline(s, u, ',') || !std::getline(s, v, ',') ||
        !std::getline(s, state, ','))
      return failure("frames.csv: bad row '" + line + "'");
    Row r;
    r.dot = std::stoul(d);
    r.u = std::stod(u);
    r.v = std::stod(v);
    r.state = state;
    std::getline(s, r.reason);
    if (r.reason.size() < 2 || r.reason.front() != '"' || r.reason.back() != '"')
      return failure("frames.csv: unquoted reason in '" + line + "'");
    r.reason = r.reason.substr(1, r.reason.size() - 2);
    reasons += r.reason.empty() ? 0 : 1;
    rows[f].push_back(r);
  }

  std::set<std::string> pngs;
  if (DIR *d = opendir(dir.c_str())) {
    while (const dirent *e = readdir(d)) {
      const std::string n = e->d_name;
      if (n.size() > 4 && n.substr(n.size() - 4) == ".png") {
        const std::string label = n.compare(0, 6, "frame-") == 0 ? n.substr(6, n.size() - 10) : "";
        if (label != "init" && (label.size() != 5 || label.find_first_not_of("0123456789") != std::string::npos))
          return failure("unexpected image " + n);
        pngs.insert(label);
      }
    }
    closedir(d);
  } else
    return failure(dir + ": cannot open");

  if (pngs.size() != saved)
    return failure(std::to_string(pngs.size()) + " PNG files, the run said " + std::to_string(saved));
  unsigned int events = 0;
  const auto label = [](unsigned int f) {
    char text[16];
    std::snprintf(text, sizeof text, "%05u", f);
    return std::string(text);
  };
  if (!pngs.count("init"))
    return failure("frame-init.png not saved");
  for (unsigned int f = 0; f < iterations; f += every)
    if (!pngs.count(label(f)))
      return failure("frame " + std::to_string(f) + " (a multiple of " + std::to_string(every) + ") not saved");
  for (const std::string &f : pngs) {
    if (!rows.count(f))
      return failure("frame " + f + " has no row in frames.csv");
    bool event = false;
    for (const Row &r : rows[f])
      event = event || r.state != "tracked";
    if (f != "init" && std::stoul(f) % every != 0 && !event)
      return failure("frame " + f + " saved with every dot tracked");
    if (f != "init" && std::stoul(f) >= iterations)
      return failure("frame " + f + " beyond the run's " + std::to_string(iterations) + " iterations");
    events += event ? 1 : 0;
  }
  if (rows.size() != pngs.size())
    return failure("frames.csv has " + std::to_string(rows.size()) + " frames, DIR " + std::to_string(pngs.size()));
  if (reasons != fallbacks)
    return failure(std::to_string(reasons) + " rows with a fallback, the tracker counted " + std::to_string(fallbacks));

  const std::map<std::string, vpRGBa> colour = {{"tracked", vpRGBa(0, 255, 0)},
                                                {"re-detected", vpRGBa(255, 165, 0)},
                                                {"fell-back", vpRGBa(255, 0, 0)},
                                                {"hidden", vpRGBa(128, 128, 128)}};
  unsigned int marks = 0;
  for (const std::string &f : pngs) {
    const std::string name = "/frame-" + f + ".png";
    vpImage<vpRGBa> I;
    vpImageIo::readPNG(I, dir + name, vpImageIo::IO_SYSTEM_LIB_BACKEND);
    if (I.getWidth() != 640 || I.getHeight() < 480)
      return failure(name + ": not 640 px wide and at least 480 high");
    const vpRGBa corner = I[479][639];
    if (corner.R != corner.G || corner.G != corner.B)
      return failure(name + ": the corner pixel is not gray");
    for (const Row &r : rows[f]) {
      if (!colour.count(r.state))
        return failure("frames.csv: unknown state " + r.state);
      const vpRGBa want = colour.at(r.state);
      const vpRGBa got = I[static_cast<unsigned int>(std::lround(r.v))][static_cast<unsigned int>(std::lround(r.u))];
      if (got.R != want.R || got.G != want.G || got.B != want.B)
        return failure(name + ": dot " + std::to_string(r.dot) + " (" + r.state + ") at u " + std::to_string(r.u) +
                       ", v " + std::to_string(r.v) + ": pixel (" + std::to_string(got.R) + ", " +
                       std::to_string(got.G) + ", " + std::to_string(got.B) + "), not its state's colour");
      ++marks;
    }
  }
  std::cout << "check_saved_frames: " << pngs.size() << " frames (" << events << " with a re-detection or a fallback), "
            << reasons << " fallbacks, " << marks << " centroid marks of their state's colour" << std::endl;
  return 0;
}
