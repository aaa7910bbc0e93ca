// hvs-servo: one closed-loop run of one control law on a scenario; writes one CSV row per iteration.
//   hvs-servo --law Ki --depth true --output ki.csv
// Exit status: 0 done (whatever the servo's outcome, printed as "status ..."), 1 output error, 2 bad option or
// scenario value, 130 / 143 interrupted by SIGINT / SIGTERM (the output file is then left as it was).
#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>

#include <sys/stat.h>

#include <CLI/CLI.hpp>

#include <halleyvs/exception.h>
#include <halleyvs/controllers.h>
#include <halleyvs/simulation.h>

#include "../common/interrupt.h"
#include "../common/scenario_options.h"

int main(int argc, char **argv)
{
  CLI::App app{"hvs-servo: one visual-servoing run of a control law of Marey & Chaumette on a simulated "
               "eye-in-hand camera (vpSimulatorCamera) looking at a three-point target."};
  hvs_apps::ScenarioOptions so;
  so.add(app);
  std::string law_name = "Ki", output;
  bool stop_early = false;
  app.add_option("--law", law_name,
                 "Control law: D, C, M, G, N, K, Ks, Ki, DLS, LM, KDLS, KiDLS, Reach or PBVS (hvs::controllerNames())")
      ->capture_default_str();
  app.add_option("--output", output, "Per-iteration CSV (written to a temporary file, renamed when complete)");
  app.add_flag("--stop-early", stop_early, "Stop as soon as the status is decided (divergence always stops)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp &e) {
    return app.exit(e);
  } catch (const CLI::ParseError &e) {
    std::cerr << "hvs-servo: " << e.what() << std::endl;
    return 2;
  }

  hvs::Scenario sc;
  std::unique_ptr<hvs::Controller> law;
  try {
    sc = so.load();
    if (const std::string bad = hvs_apps::checkLawName(law_name, "--law"); !bad.empty())
      throw hvs::Exception(bad);
    law = hvs::makeController(law_name, sc);
  } catch (const vpException &e) {
    std::cerr << "hvs-servo: " << e.getStringMessage() << std::endl;
    return 2;
  }

  hvs_apps::installInterruptHandler();
  try {
    std::unique_ptr<hvs::AtomicFile> file;
    std::ofstream csv;
    if (!output.empty()) {
      struct stat st {
      }; // a folder under the final name would only fail at the rename, after the whole run
      if (::stat(output.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
        throw hvs::Exception(vpException::ioError, output + ": is a folder, not a file");
      file = std::make_unique<hvs::AtomicFile>(output);
      csv.open(file->tempPath(), std::ios::binary | std::ios::trunc);
      csv << hvs::csvHeader(sc) << '\n';
    }
    const auto t0 = std::chrono::steady_clock::now();
    auto last = t0;
    hvs::RunOptions opt;
    opt.stop_early = stop_early;
    const hvs::RunSummary m = hvs::runServo(sc, *law, opt, [&](const hvs::IterationRow &row) {
      hvs_apps::throwIfInterrupted();
      if (csv.is_open())
        csv << hvs::csvRow(row) << '\n';
      if (row.iter % 50 == 0) {
        const auto now = std::chrono::steady_clock::now();
        if (now - last > std::chrono::seconds(1)) {
          std::cerr << "hvs-servo: iteration " << row.iter << " / " << sc.servo.iterations << std::endl;
          last = now;
        }
      }
    });
    hvs_apps::throwIfInterrupted();
    if (file) {
      csv.close();
      if (!csv)
        throw hvs::Exception(vpException::ioError, output + ": write failed");
      file->commit();
    }
    std::cout << "law " << law_name << ", depth " << hvs::toString(sc.depth) << ", noise " << sc.noise.sigma_px
              << " px (seed " << sc.noise.seed << "), lambda " << sc.servo.lambda << ", lambda1 " << sc.servo.lambda1
              << ", threshold " << sc.servo.svd_threshold << "\n";
    if (sc.measurement == hvs::MeasurementMode::Image)
      std::cout << "measurement image: rendered frames tracked by vpDot2, dot radius " << sc.image.dot_radius
                << " m, intensity noise " << sc.image.intensity_sigma << " gray levels, blur " << sc.image.blur_sigma_px
                << " px, s* "
                << (sc.image.desired == hvs::DesiredSource::Exact
                        ? std::string("exact")
                        : "from " + std::to_string(sc.image.desired_frames) + " frames")
                << " (noise.sigma_px is the filter's and the classification's nominal sigma)\n";
    std::cout << "saturation (vpSimulatorCamera, whole twist scaled): " << sc.saturation.max_translation << " m/s, "
              << sc.saturation.max_rotation_deg << " deg/s per axis; saturated iterations: " << m.saturated_iterations
              << "\n"
              << "status " << hvs::toString(m.status) << (m.reason.empty() ? "" : " (" + m.reason + ")") << " after "
              << m.iterations << " iterations\n"
              << "final: t_err " << m.t_err_mm << " mm, r_err " << m.r_err_deg << " deg, |e| " << m.e_norm << " ("
              << m.e_px << " px RMS); rank 6 at " << m.rank6_iterations << " iterations; peak |v| " << m.peak_v_mps
              << " m/s, |w| " << m.peak_w_dps << " deg/s; max depth error " << m.max_depth_err_mm << " mm\n";
    if (!output.empty())
      std::cout << "wrote " << output << "\n";
  } catch (const hvs_apps::Interrupted &e) {
    std::cerr << "hvs-servo: " << e.getStringMessage() << std::endl;
    return 128 + e.signal();
  } catch (const vpException &e) {
    std::cerr << "hvs-servo: " << e.getStringMessage() << std::endl;
    return 1;
  }
  return 0;
}
