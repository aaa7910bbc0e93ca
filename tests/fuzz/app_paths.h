// What hvs-fig2 and hvs-sweep do with a checked configuration before their first servo run (the scenario echo,
// the exact features, the pixel scales, the rendered camera images, the laws, the sweep's shells, poses and
// metadata), for the fuzz targets: each either works or throws hvs::Exception. Header-only.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <halleyvs/control_law.h>
#include <halleyvs/exception.h>
#include <halleyvs/simulation/scenario.h>
#include <halleyvs/simulation/simulation.h>
#include <halleyvs/simulation/sweep.h>

namespace hvs_fuzz {

[[noreturn]] inline void failed(const std::string &what)
{
  std::fprintf(stderr, "fuzz check failed: %s\n", what.substr(0, 2000).c_str());
  std::abort();
}

/// The longest message a refusal may have: one line that quotes excerpts (hvs::excerpt()), never the input.
constexpr std::size_t kMaxMessage = 1000;

/// Fails unless `message` is one line of at most kMaxMessage characters (a trailing newline allowed).
inline void checkShortLine(const std::string &message)
{
  const std::string line = !message.empty() && message.back() == '\n' ? message.substr(0, message.size() - 1) : message;
  if (line.find('\n') != std::string::npos || line.size() > kMaxMessage)
    failed("a message of " + std::to_string(line.size()) + " characters or several lines: " + line);
}

/// hvs-fig2 before its runs: scenario.json (read back: the same scenario), features.csv, initial.png, desired.png,
/// and every law built from the scenario's gains.
inline void fig2PreRun(const hvs::Scenario &sc)
{
  const std::string json = hvs::scenarioToJson(sc);
  const hvs::Scenario back = hvs::parseScenario(json, "scenario.json");
  if (hvs::scenarioToJson(back) != json)
    failed("scenarioToJson() does not read back to itself:\n" + json);
  for (const auto *pose : {&sc.initial_pose, &sc.desired_pose}) {
    const vpColVector s = hvs::targetFeatures(sc, pose->matrix());
    if (s.getRows() != hvs::featureCount(sc))
      failed("targetFeatures() size");
    const vpImage<unsigned char> image = hvs::renderDots(sc, pose->matrix());
    if (image.getWidth() != sc.camera.width || image.getHeight() != sc.camera.height)
      failed("renderDots() size");
  }
  if (hvs::featurePixelScales(sc).size() != hvs::featureCount(sc))
    failed("featurePixelScales() size");
  (void)hvs::csvHeader(sc);
  for (const auto &name : hvs::lawNames())
    (void)hvs::makeLaw(name, hvs::lawParams(sc));
}

/// hvs-sweep before its runs: the shells, the first and the last run of the shard and their initial poses, the
/// metadata line, and the shard file's header read back.
inline void sweepPreRun(const hvs::Scenario &sc, const hvs::SweepConfig &cfg, const hvs::Shard &shard)
{
  const std::vector<hvs::Shell> shells = hvs::sweepShells(cfg);
  const std::size_t total = hvs::sweepRunCount(cfg);
  if (shells.empty() || total == 0)
    failed("an empty sweep passed validateSweepConfig()");
  for (const std::size_t index : {std::size_t{0}, total - 1}) {
    const hvs::SweepRun r = hvs::sweepRun(cfg, index);
    (void)hvs::sampleInitialPose(sc.desired_pose.matrix(), shells.at(r.shell), cfg.seed, r.shell, r.pose);
  }
  const std::string meta = hvs::sweepMetadata(sc, cfg);
  const hvs::SweepFile f = hvs::parseSweepCsv(hvs::sweepCsv(meta, shard, {}), "part.csv");
  if (f.metadata != meta)
    failed("sweepCsv() metadata does not read back");
}

} // namespace hvs_fuzz
