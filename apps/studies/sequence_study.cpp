// "Never worse than vpDot2" (issue 35, item 3), the table and the picture of docs/image-measurement.md: plain vpDot2
// and hvs::DotTracker (its defaults, and gray_level_centroid = false) over ViSP's recorded dot sequences at frame
// steps 1 to 8, against each sequence's geometric reference (tests/sequence_check.h, which the ctests
// SequenceCheck.* share). Prints one markdown row per sequence, step and setting; writes OUT/mire-2-step1.csv (every
// tracker's centroids and reference places on every frame of mire-2 at step 1) and, with /usr/bin/python3 and
// matplotlib, OUT/mire-2-hard-frames.png (apps/studies/sequence_figure.py: frames FROM..TO). Writes only under OUT.
//   build/apps/studies/sequence_study VISP_IMAGES_DIR OUT [FROM TO (default 200 260)]
// Linked with halleyvs::core alone.
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "sequence_check.h"

namespace {

// "yes", or the first frame on which t does not keep every dot, and why.
std::string kept(std::size_t kept_frames, const hvs_seq::Run &r, const hvs_seq::Track &t)
{
  if (kept_frames == r.frames.size())
    return "yes";
  return "no, frame " + std::to_string(r.frames[kept_frames]) +
         (kept_frames == t.cogs.size() ? " (lost)" : " (off its reference)");
}

std::string spread(const hvs_seq::Spread &s)
{
  std::ostringstream o;
  o << std::fixed << std::setprecision(2) << s.worst << " / " << s.rms;
  return o.str();
}

void writeCsv(const std::string &file, const hvs_seq::Run &r, const std::vector<std::string> &names)
{
  std::ofstream out(file);
  out << "frame,tracker,dot,u,v,ref_u,ref_v\n";
  std::vector<const hvs_seq::Track *> tracks = {&r.plain};
  for (const hvs_seq::Track &t : r.trackers)
    tracks.push_back(&t);
  out << std::setprecision(10);
  for (std::size_t t = 0; t < tracks.size(); ++t)
    for (std::size_t f = 0; f < tracks[t]->cogs.size(); ++f)
      for (std::size_t i = 0; i < tracks[t]->cogs[f].size(); ++i)
        out << r.frames[f] << "," << names[t] << "," << i + 1 << "," << tracks[t]->cogs[f][i].get_u() << ","
            << tracks[t]->cogs[f][i].get_v() << "," << tracks[t]->ref[f][i].get_u() << ","
            << tracks[t]->ref[f][i].get_v() << "\n";
}

} // namespace

int main(int argc, char **argv)
{
  if (argc != 3 && argc != 5) {
    std::cerr << "usage: sequence_study VISP_IMAGES_DIR OUT [FROM TO]\n";
    return 2;
  }
  const std::string images = argv[1], out = argv[2];
  const int from = argc == 5 ? std::atoi(argv[3]) : 200, to = argc == 5 ? std::atoi(argv[4]) : 260;
  if (mkdir(out.c_str(), 0755) != 0 && errno != EEXIST) {
    std::cerr << "sequence_study: cannot create " << out << "\n";
    return 1;
  }
  hvs::DotTrackerParams binarised;
  binarised.gray_level_centroid = false;
  const std::vector<hvs::DotTrackerParams> settings = {hvs::DotTrackerParams(), binarised};
  const std::vector<std::string> names = {"vpDot2", "defaults", "binarised"};
  std::cout << "| sequence | step | frames | vpDot2 kept all | DotTracker | DotTracker kept all | to vpDot2, worst / "
               "RMS (px) | vpDot2 to reference, worst / RMS (px) | DotTracker to reference, worst / RMS (px) | "
               "check |\n|---|---|---|---|---|---|---|---|---|---|\n";
  int failed = 0;
  std::ostringstream notes; // printed after the table
  try {
    for (const hvs_seq::Sequence &seq : hvs_seq::sequences(images)) {
      if (!seq.available()) {
        std::cerr << "sequence_study: no " << seq.frame(seq.first) << ", " << seq.name << " skipped\n";
        continue;
      }
      for (int step = 1; step <= 8; ++step) {
        const hvs_seq::Run r = hvs_seq::run(seq, step, settings);
        if (!r.reference_lost.empty())
          notes << "- " << seq.name << ", step " << step << ": the reference's instrument lost at " << r.reference_lost
                << "\n";
        for (std::size_t t = 0; t < settings.size(); ++t) {
          const hvs_seq::Verdict v = hvs_seq::check(seq, r, t);
          std::cout << "| " << seq.name << " | " << step << " | " << v.frames << " | " << kept(v.plain_kept, r, r.plain)
                    << " | " << names[t + 1] << " | " << kept(v.tracker_kept, r, r.trackers[t]) << " | "
                    << spread(v.to_plain) << " | " << spread(v.plain_ref) << " | " << spread(v.tracker_ref) << " | "
                    << (v.violations == 0 ? "pass" : "fails on " + std::to_string(v.violations) + " (frame, dot)")
                    << " |\n";
          failed += v.violations > 0;
          const std::string row = seq.name + ", step " + std::to_string(step) + ", " + names[t + 1] + ": ";
          if (v.violations > 0)
            notes << "- " << row << "first " << v.first_violation << "\n";
          if (!v.tracker_lost.empty())
            notes << "- " << row << "lost at frame " << r.frames[r.trackers[t].cogs.size()] << ": " << v.tracker_lost
                  << "\n";
        }
        if (step == 1 && seq.name.rfind("mire-2", 0) == 0)
          writeCsv(out + "/mire-2-step1.csv", r, names);
      }
    }
  } catch (const vpException &e) {
    std::cerr << "sequence_study: " << e.getStringMessage() << "\n";
    return 1;
  }
  std::cout << "\n" << notes.str() << failed << " rows fail the check\n";
  const std::string cmd = "/usr/bin/python3 " HVS_SEQUENCE_FIGURE " '" + out + "/mire-2-step1.csv' '" + images +
                          "/mire-2' '" + out + "/mire-2-hard-frames.png' " + std::to_string(from) + " " +
                          std::to_string(to);
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "sequence_study: the figure failed: " << cmd << "\n";
    return 1;
  }
  std::cout << "wrote " << out << "/mire-2-step1.csv and " << out << "/mire-2-hard-frames.png\n";
  return 0;
}
